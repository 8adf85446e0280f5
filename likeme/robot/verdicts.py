"""What check_robot concludes from its trials (``likeme.testing.sweep``): each function
returns the problem in words, or None.

- :func:`colour_problem`: frames whose red and blue are swapped (BGR sent as RGB), told
  by the colour the camera sees each kind as against the kind's ``rgba``.
- :func:`reading_problem`: a kind perception never sees; the kind and state whose
  readings disagree with the ground truth most (with the count), and whether two states
  look swapped (mirrored regions or camera pose).
- :func:`demonstration_problem`: a demonstration watched back as something else.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from likeme.robot.sweep import NOTHING, Sweep

__all__ = ["colour_problem", "reading_problem", "demonstration_problem", "MAX_MISREAD",
           "MIN_RB_CONTRAST", "SWAP_RATIO"]

#: Share of the readings of one kind in one state that may disagree with the ground
#: truth: an object resting on the line between two states is read either way.
MAX_MISREAD = 0.1
#: A kind tells RGB from BGR only when its red and blue chromaticities differ by this much.
MIN_RB_CONTRAST = 0.15
#: Frames are BGR when a kind's seen colour is this many times nearer its rgba with red and
#: blue swapped than its rgba as given.
SWAP_RATIO = 2.0


def _chroma(rgb: Any) -> np.ndarray:
    c = np.asarray(rgb, dtype=float)
    return c / max(float(c.sum()), 1e-9)


def colour_problem(sweep: Sweep, spec: Any) -> str | None:
    """BGR frames: a kind seen nearer its colour with red and blue swapped."""
    for kind, colors in sweep.colors.items():
        want = _chroma(spec.kinds[kind].rgba[:3]) if kind in spec.kinds else None
        if want is None or abs(want[0] - want[2]) < MIN_RB_CONTRAST or not colors:
            continue
        seen = _chroma(np.mean(colors, axis=0))
        direct = float(np.linalg.norm(seen - want))
        swapped = float(np.linalg.norm(seen[::-1] - want))
        if swapped * SWAP_RATIO < direct:
            rgb = ", ".join(f"{v:.0f}" for v in np.mean(colors, axis=0))
            return (f"a {kind} looks ({rgb}) in robot.observe(), its domain colour with red "
                    "and blue swapped: the frames are BGR (OpenCV's order); send color as "
                    "RGB (frame[..., ::-1])")
    return None


def _swapped(sweep: Sweep, kind: str, truth: str, seen: str) -> bool:
    back = sweep.readings.get((kind, seen))
    return back is not None and bool(back) and back.most_common(1)[0][0] == truth \
        and truth != seen


def reading_problem(sweep: Sweep, *, outside: str | None) -> str | None:
    """A kind never seen, or the worst-read kind and state beyond MAX_MISREAD. Seeing
    nothing reads as the state ``outside`` the table (as the loops read it) where the
    domain has one."""
    kinds = list(dict.fromkeys(k for k, _ in sweep.readings))
    for kind in kinds:
        cells = [c for (k, truth), c in sweep.readings.items() if k == kind and truth != outside]
        total = sum(sum(c.values()) for c in cells)
        if total and sum(c[NOTHING] for c in cells) == total:
            return (f"perception never sees a {kind}: no object in robot.observe() in any of "
                    f"its {total} readings on the table (is the {kind} rendered, in view, "
                    "and nearer the camera than the empty table of observe_background()?)")
    worst: tuple[float, str, str, Any, int, int] | None = None
    for (kind, truth), seen in sweep.readings.items():
        total = sum(seen.values())
        wrong = [(n, s) for s, n in seen.items() if (outside if s is NOTHING else s) != truth]
        if not wrong:
            continue
        n, state = max(wrong, key=lambda w: w[0])
        share = sum(w[0] for w in wrong) / total
        if share > MAX_MISREAD and (worst is None or share > worst[0]):
            worst = (share, kind, truth, state, sum(w[0] for w in wrong), total)
    if worst is None:
        return None
    _, kind, truth, state, count, total = worst
    read = "nothing" if state is NOTHING else state
    why = (f"{truth} and {state} look swapped: regions mirrored, or the camera pose is"
           if state is not NOTHING and _swapped(sweep, kind, truth, state)
           else "camera pose or regions disagree with the robot")
    first = sweep.examples[(kind, truth, state)]
    return (f"the camera disagrees with the ground truth for a {kind} in {truth} in "
            f"{count} of {total} readings (it saw {read}; first: {first}): {why}")


def demonstration_problem(seen: Any, *, kind: str, start: str, target: str,
                          motion: str) -> str | None:
    """The demonstration of ``motion`` moving a ``kind`` from ``start`` to ``target``,
    watched back as something else."""
    if (seen.initial, seen.final, seen.motion) == (start, target, motion):
        return None
    return (f"demonstrate({motion!r}) of a {kind} from {start} to {target} was watched as "
            f"{seen.motion} from {seen.initial} to {seen.final}"
            + (f" ({'; '.join(seen.doubts)})" if seen.doubts else "")
            + ": perception must read the person's motion and the object's states from "
            "the frames")
