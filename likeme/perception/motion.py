"""Place or push: the kind of motion of a moved object, from every cue a camera has.

A carried object is often hidden under the hand (a top grasp: the palm over it) or merged
with it, so its own visible height alone cannot tell a place from a push. The cues, per
object, over the usable frames of a demonstration (all heights above the table [m]):

1. *visible lift*: frames in which the object is seen more than ``lift_threshold`` above
   its resting top (its height in the first frames it was seen);
2. *hidden carry*: a gap -- a run of frames in which the object is not seen while a hand
   is in view -- after which the object is seen again more than ``move_threshold`` from
   where it vanished (with the hand lifted over the path, or farther than GAP_SLACK x its
   fastest frame-to-frame step while seen times the frames missed: a pushed object half
   hidden for a frame or two keeps a continuous path), or never again (unless it was last
   seen at the table edge: it went over it, as a push off the table does). In the gap
   frames the hand's lowest visible part near the path from the vanishing point to the
   reappearance point (its 10th-percentile height within HAND_REACH of that segment) is
   the height of what it holds: more than ``lift_threshold + HAND_THICKNESS`` above the
   resting top is a lifted frame (the palm's own thickness is not a lift), within
   ``lift_threshold`` of it a hand at table level (a hidden push);
3. *continuity*: a pushed object stays on the table in contact with the hand and is seen
   along its way; the share of frames it was seen between leaving its start and reaching
   its end is the path's continuity;
4. *arrival*: an object first seen after the first frame in which any object was seen,
   with a hand in view by then (carried in from off the table, where it could not be
   pushed from), is placed.

Rule, in order: an arrival is ``place``; ``min_lift_frames`` lifted frames (visible or
hidden, cues 1 and 2), and no fewer than the hidden frames with the hand at table level,
make ``place`` (confidence 1.0 if visible lift alone suffices, else 0.9: a carry keeps the
hand up for most of the gap, a push keeps it down, and both lift it while withdrawing); a
hidden jump with a hand at table level in ``min_lift_frames`` frames is a hidden ``push``
(0.7); a hidden jump with no height cue is ``place`` with confidence 0.5 (a carry
hidden in every frame: uncertain); otherwise ``push`` with confidence 0.6 + 0.4 x
continuity. Measured on the seeded corpus of ``benchmarks/perception_accuracy.py``
(docs/results.md, "Perception").
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from likeme.perception.state import Detection

__all__ = ["MotionRead", "read_motion", "HAND_REACH", "HAND_THICKNESS"]

HAND_REACH = 0.08      # [m] hand points this near the object's path are over it
HAND_THICKNESS = 0.03  # [m] a palm over an object shows its top this much above the object
GAP_SLACK = 1.5        # a gap is a jump beyond this x its fastest seen frame-to-frame step
_MIN_NEAR = 5          # hand points near the path for a height reading in a frame
CONF_VISIBLE, CONF_HIDDEN, CONF_HIDDEN_PUSH, CONF_NO_CUE = 1.0, 0.9, 0.7, 0.5


@dataclass(frozen=True)
class MotionRead:
    """lifted: True (a place: the domain's lifted motion), False (a push: its slid one) or
    None (it did not move); confidence in [0, 1] and the cues behind it."""

    lifted: bool | None
    confidence: float
    cues: Mapping[str, float] = field(default_factory=dict)


def read_motion(seen: Mapping[int, Detection], used: Sequence[int],
                hands: Mapping[int, np.ndarray], *, moved: bool, arrived: bool,
                at_edge: bool, lift_threshold: float, move_threshold: float,
                min_lift_frames: int,
                tips: Mapping[int, tuple[float, float] | None] | None = None) -> MotionRead:
    """The motion of one object. seen: frame index -> its Detection; used: the usable frame
    indices in order; hands: frame index -> hand table points (n, 3) [m] (frames with a
    hand); moved: it moved (state change or displacement); arrived: first seen late;
    at_edge: last seen at (or past) the table edge; tips: frame index -> the hand's tip
    (x, y) [m] (None or missing: not known)."""
    if arrived:
        return MotionRead(True, CONF_HIDDEN, {"arrived": 1.0})
    if not moved:
        return MotionRead(None, 1.0, {})
    order = sorted(seen)
    rest = float(np.median([seen[i].height for i in order[:3]]))
    lifted = sum(seen[i].height - rest > lift_threshold for i in order)
    hidden_lift, hidden_low, jump = _hidden(seen, order, used, hands, rest, lift_threshold,
                                            move_threshold, at_edge, tips or {})
    cues = {"visible_lift_frames": float(lifted), "hidden_lift_frames": float(hidden_lift),
            "hidden_low_frames": float(hidden_low),
            "hidden_jump": round(jump, 4) if math.isfinite(jump) else -1.0,  # -1: never back
            "continuity": round(_continuity(seen, order, used, move_threshold), 3)}
    if lifted >= min_lift_frames:
        return MotionRead(True, CONF_VISIBLE, cues)
    if jump > move_threshold and lifted + hidden_lift >= min_lift_frames \
            and lifted + hidden_lift >= hidden_low:
        return MotionRead(True, CONF_HIDDEN, cues)
    if jump > move_threshold and hidden_low >= min_lift_frames:
        return MotionRead(False, CONF_HIDDEN_PUSH, cues)
    if jump > move_threshold:
        return MotionRead(True, CONF_NO_CUE, cues)
    return MotionRead(False, 0.6 + 0.4 * cues["continuity"], cues)


def _hidden(seen, order, used, hands, rest, lift_threshold, move_threshold, at_edge, tips):
    """Over the gaps with a hand in view: lifted and table-level hand frames of the gaps
    across which the object jumped, and the largest jump [m] (inf: never seen again)."""
    lifted = low = 0
    jump = 0.0
    pos = {i: k for k, i in enumerate(used)}
    speed = max((float(np.linalg.norm(np.subtract(seen[b].centroid, seen[a].centroid)))
                 for a, b in zip(order[:-1], order[1:], strict=True)
                 if pos[b] == pos[a] + 1), default=0.0)
    for a, b in zip(order, [*order[1:], None], strict=True):
        stop = pos[b] if b is not None else len(used)
        gap = used[pos[a] + 1:stop]
        with_hand = [i for i in gap if i in hands]
        if not with_hand or (b is None and at_edge):
            continue
        p0 = np.asarray(seen[a].centroid)
        p1 = np.asarray(seen[b].centroid) if b is not None else p0
        d = math.inf if b is None else float(np.linalg.norm(p1 - p0))
        if d <= move_threshold:
            continue
        near = [(p0, p1) if b is not None or tips.get(i) is None
                else (np.asarray(tips[i]), np.asarray(tips[i])) for i in with_hand]
        floors = [f for f in (_hand_floor(hands[i], *ab) for i, ab in
                              zip(with_hand, near, strict=True)) if f is not None]
        up = sum(f - rest > lift_threshold + HAND_THICKNESS for f in floors)
        lifted += up
        if up or d > GAP_SLACK * speed * (len(gap) + 1):   # else a continuous path
            jump = max(jump, d)
            low += sum(abs(f - rest) <= lift_threshold for f in floors)
    return lifted, low, jump


def _hand_floor(points: np.ndarray, p0: np.ndarray, p1: np.ndarray) -> float | None:
    """10th-percentile height of the hand points within HAND_REACH of segment p0-p1."""
    xy = points[:, :2].astype(np.float64)
    ab = p1 - p0
    t = np.clip((xy - p0) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    d = np.linalg.norm(xy - (p0 + t[:, None] * ab), axis=1)
    near = points[d < HAND_REACH, 2]
    return float(np.quantile(near, 0.1)) if len(near) >= _MIN_NEAR else None


def _continuity(seen, order, used, move_threshold) -> float:
    """Share of the frames between leaving the start and reaching the end in which the
    object was seen (1.0 when it never left sight)."""
    start, end = np.asarray(seen[order[0]].centroid), np.asarray(seen[order[-1]].centroid)
    left = next((i for i in order
                 if np.linalg.norm(np.asarray(seen[i].centroid) - start) > move_threshold / 2),
                order[-1])
    arrive = next((i for i in order
                   if np.linalg.norm(np.asarray(seen[i].centroid) - end) <= move_threshold / 2),
                  order[-1])
    span = [i for i in used if left <= i <= arrive]
    if len(span) <= 1:
        return 1.0
    return sum(i in seen for i in span) / len(span)
