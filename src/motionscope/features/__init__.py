"""Features of a motion (METHOD.md section 2 and the bone angles of section 3), each an array
over all frames at once."""
