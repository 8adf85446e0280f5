"""How near a detection is to a track, and which detections a frame's tracks take.

The distance (``likeme.perception.track``'s module docstring): table-plane distance plus
HEIGHT_WEIGHT x the change of top height, plus CHROMA_WEIGHT x the chroma distance from
the track's colour at rest; a hand reaches an object when a hand point is within
TOUCH_REACH of its rim. ``greedy``: the most pairs within each track's gate, then the least
total distance.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from likeme.perception.assign import best_assignment
from likeme.perception.state import Detection

if TYPE_CHECKING:
    from likeme.perception.track import Track

__all__ = ["greedy", "touches", "touches_each", "HEIGHT_WEIGHT", "TOUCH_REACH",
           "CHROMA_WEIGHT", "CHROMA_GATE"]

HEIGHT_WEIGHT = 1.0  # [m per m] a change of top height costs as much as a move
TOUCH_REACH = 0.1    # [m] hand points this near an object's rim (table plane) reach it
#: [m per chroma unit] a chroma difference costs this much: lemon and pear differ by 0.10
#: (10 cm), one object's views by under 0.01 (a few mm; ray-cast and simulator frames).
CHROMA_WEIGHT = 1.0
#: Largest chroma distance of a re-identified object from its colour at rest: half of
#: lemon-pear's 0.10; a blob that merges two objects sits about halfway between them.
CHROMA_GATE = 0.04


def greedy(tracks: list[Track], dets: list[Detection], free: list[int], gates: list[float],
            recent_first: bool = False, same_colour: bool = False,
            prev: int | None = None) -> list[tuple[int, int]]:
    """Track-detection pairs within each track's gate: the most pairs, then the least total distance
    (not closest pairs first: that swaps identities when two distances nearly tie). With
    ``recent_first``, tracks seen most recently are matched first (one that just vanished
    was carried off; one missing for long is hidden where it was); with ``same_colour``
    only pairs within CHROMA_GATE of the track's colour at rest. A track not seen in
    frame ``prev`` is hidden."""
    if not tracks or not free:
        return []
    hidden = [prev not in t.seen for t in tracks]
    ahead = [None if h else t.ahead for t, h in zip(tracks, hidden, strict=True)]
    groups = ([[ti for ti, t in enumerate(tracks) if max(t.seen) == last]
               for last in sorted({max(t.seen) for t in tracks}, reverse=True)]
              if recent_first else [list(range(len(tracks)))])
    out: list[tuple[int, int]] = []
    left = list(free)
    for group in groups:
        pairs = best_assignment(group, left, lambda ti, d: _cost(tracks[ti], dets[d], hidden[ti],
                                                       same_colour, ahead[ti]), gates)
        out.extend(pairs)
        left = [d for d in left if d not in {d for _, d in pairs}]
    return out


def _cost(t: Track, det: Detection, hidden: bool, same_colour: bool,
          ahead: tuple[float, float] | None = None) -> float:
    """The distance of a detection from a track (module docstring): from its last
    position, or, when ``hidden``, from its place at rest if nearer; inf when
    ``same_colour`` and the colours differ by more than CHROMA_GATE. ahead: the track's
    ``Track.ahead``, if known (the same for every detection of a frame)."""
    colour = _chroma_dist(t.ref, det)
    if same_colour and colour > CHROMA_GATE:
        return math.inf
    move = min(_dist(t.last, det), _dist(t.ref, det)) if hidden else \
        min(_dist(t.last, det), _dist(t.last, det, t.ahead if ahead is None else ahead))
    return move + CHROMA_WEIGHT * colour


def _chroma_dist(a: Detection, b: Detection) -> float:
    if a.chroma is None or b.chroma is None:
        return 0.0
    return math.hypot(a.chroma[0] - b.chroma[0], a.chroma[1] - b.chroma[1])


def _dist(a: Detection, b: Detection, at: tuple[float, float] | None = None) -> float:
    """Distance in the table plane (from ``a``, or from ``at`` for it) plus the change of
    top height [m]: an object carried over another stays the lifted one."""
    x, y = a.centroid if at is None else at
    return math.hypot(x - b.centroid[0], y - b.centroid[1]) \
        + HEIGHT_WEIGHT * abs(a.height - b.height)


def touches_each(hand: np.ndarray, dets: list[Detection]) -> list[bool]:
    """``touches`` of each detection, from one pass over the hand points: the same
    float32 arithmetic (the centroids and reaches rounded to the points' float32, as
    numpy does with a Python float against a float32 array), so the same answers."""
    if not len(hand) or not dets or hand.dtype.kind != "f":
        return [touches(hand, d) for d in dets]
    centre = np.array([d.centroid for d in dets], hand.dtype)
    reach = np.array([r * r for r in (max(d.size) / 2 + TOUCH_REACH for d in dets)],
                     hand.dtype)
    dx = hand[:, 0, None] - centre[:, 0]
    dy = hand[:, 1, None] - centre[:, 1]
    dx **= 2
    dy **= 2
    dx += dy
    return np.any(dx <= reach, axis=0).tolist()


def touches(hand: np.ndarray, det: Detection) -> bool:
    """Some hand point (n, 3) [m] within TOUCH_REACH of the object's rim (table plane)."""
    if not len(hand):
        return False
    reach = max(det.size) / 2 + TOUCH_REACH
    d2 = (hand[:, 0] - det.centroid[0]) ** 2 + (hand[:, 1] - det.centroid[1]) ** 2
    return bool(np.any(d2 <= reach * reach))
