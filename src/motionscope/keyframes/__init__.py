"""Keyframes (Hirao & Saitoh, sec. 3; Xiao et al. 2006): static and action states from bone angles, the paper's
rule and ours, and Xiao et al.'s layered curve simplification.

``extract_keyframes(motion, method)`` runs one of ``METHODS``; each returns a ``Keyframes``.
"""

from __future__ import annotations

from motionscope.errors import OptionError
from motionscope.keyframes.result import Keyframes
from motionscope.motion import Motion

METHODS = ("paper", "robust", "simplify")


def extract_keyframes(
    motion: Motion,
    method: str = "robust",
    *,
    rate: float | None = None,
    count: int | None = None,
    refine: bool = False,
) -> Keyframes:
    """Keyframes of ``motion`` by ``method``; ``rate`` (share of frames) or ``count`` set how
    many ``simplify`` keeps (default 10 %), and ``refine`` finds them nearer the least
    reconstruction error (slower; ``simplify_keyframes``); the other methods decide for
    themselves. In a motion with missing frames (a body from markers with gaps too long to
    fill) they are found in each stretch without them (``stretches``), and the notes say so."""
    if method not in METHODS:
        raise OptionError(f"keyframe method '{method}': expected one of {', '.join(METHODS)}")
    if method != "simplify" and (rate is not None or count is not None or refine):
        raise OptionError(f"--rate, --count and --refine go with method simplify, not {method}")
    if motion.missing_frames.any():
        from motionscope.keyframes.stretches import over_stretches

        return over_stretches(
            motion, lambda stretch, share: extract_keyframes(stretch, method, rate=rate, count=share, refine=refine), count
        )
    if method == "paper":
        from motionscope.keyframes.paper import paper_keyframes

        return paper_keyframes(motion)
    if method == "robust":
        from motionscope.keyframes.robust import robust_keyframes

        return robust_keyframes(motion)
    from motionscope.keyframes.simplify import simplify_keyframes

    return simplify_keyframes(motion, rate=rate, count=count, refine=refine)


__all__ = ["METHODS", "Keyframes", "extract_keyframes"]
