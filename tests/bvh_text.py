"""Small BVH texts built in the tests, so their every number is known."""

from __future__ import annotations

import numpy as np


def chain_bvh(order: str, frames: int, seed: int = 0, frame_time: float = 1 / 30) -> tuple[str, np.ndarray]:
    """A root (6 channels) with a branching chain of 3-channel joints, rotations in ``order``.

    Returns the BVH text and its ``(frames, channels)`` values.
    """
    rng = np.random.default_rng(seed)
    rotations = " ".join(f"{axis}rotation" for axis in order)
    offsets = rng.uniform(-20, 20, size=(5, 3))
    text = [
        "HIERARCHY",
        "ROOT Hips",
        "{",
        "\tOFFSET 0 0 0",
        f"\tCHANNELS 6 Xposition Yposition Zposition {rotations}",
        "\tJOINT A", "\t{", f"\t\tOFFSET {' '.join(map(repr, offsets[0].tolist()))}", f"\t\tCHANNELS 3 {rotations}",
        "\t\tJOINT B", "\t\t{", f"\t\t\tOFFSET {' '.join(map(repr, offsets[1].tolist()))}", f"\t\t\tCHANNELS 3 {rotations}",
        "\t\t\tEnd Site", "\t\t\t{", f"\t\t\t\tOFFSET {' '.join(map(repr, offsets[2].tolist()))}", "\t\t\t}",
        "\t\t}",
        "\t}",
        "\tJOINT C", "\t{", f"\t\tOFFSET {' '.join(map(repr, offsets[3].tolist()))}", f"\t\tCHANNELS 3 {rotations}",
        "\t\tEnd Site", "\t\t{", f"\t\t\tOFFSET {' '.join(map(repr, offsets[4].tolist()))}", "\t\t}",
        "\t}",
        "}",
        "MOTION",
        f"Frames: {frames}",
        f"Frame Time: {frame_time!r}",
    ]
    values = np.column_stack([rng.uniform(-50, 50, size=(frames, 3)), rng.uniform(-180, 180, size=(frames, 12))])
    text += [" ".join(f"{v:.6f}" for v in row) for row in values]
    values = np.array([[float(f"{v:.6f}") for v in row] for row in values])
    return "\n".join(text) + "\n", values
