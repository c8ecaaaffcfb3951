"""Features of a motion (Hirao & Saitoh, sec. 2, and the bone angles of sec. 3), each an array
over all frames at once."""
