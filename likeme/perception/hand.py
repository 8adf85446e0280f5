"""The hand in one frame: which skin components are hands, the hand's tip, and the
skin-coloured objects carved back out of it.

- hands: skin components that reach the table edge (leave the projected table disc) or
  the image border are hands, and so are skin components whose foreground component
  reaches there (a hand at the end of a sleeve of any colour);
- the tip: the hand point farthest (in the table plane) from where the arm comes in (the
  mean of the arm's pixels outside the table: the skin's own, or its sleeve's). Whatever
  the grasp, the tip is the part of the hand that touches what it moves, and it moves
  with it;
- keep regions (``Keep``: objects known to look like skin, from the frames before the
  hand arrived: a disc in the table plane and the object's top height) are carved out of
  the hand, so a skin-coloured object stays an object while it touches the hand. A keep
  region *follows the hand*: given the tip's position when the object was last seen
  (``follow``), the disc is moved by the tip's displacement since, since an object the
  hand holds or pushes moves with the hand (otherwise a pushed skin-coloured object
  leaves its disc after a frame or two and is lost inside the hand).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from likeme.base.fast import mean_rows

__all__ = ["Keep", "find_hands", "hand_tip", "kept"]

FOLLOW_SLACK = 0.02  # [m] a following keep disc grows by this (the tip is a sampled point)
FEW_CONTOURS = 6     # [contours] fewer are looked up one by one (cheaper than gathering them)


@dataclass(frozen=True)
class Keep:
    """A skin-coloured object's region: table-plane disc (centre (x, y), radius) [m] and
    its top height [m]; hand pixels inside the disc and not above ``top`` are the object.
    follow: the hand tip (x, y) [m] when ``centre`` was measured (None: a fixed disc)."""

    centre: tuple[float, float]
    radius: float
    top: float
    follow: tuple[float, float] | None = None


def find_hands(skin: np.ndarray, fg: np.ndarray, outside: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, tuple[int, int, int, int] | None]:
    """Skin components with a pixel outside the table disc or on the image border (their
    outlines cross there), or inside a foreground component that does (a sleeve), filled;
    when no hand pixel lies outside the table (a sleeve crosses the edge), the flat grid
    indices of its arm's outline pixels outside (where it comes in); and the box (x0, y0,
    x1, y1) [grid px, end exclusive] that holds every hand pixel (None: no hand).
    Contours, not labels: a few dozen microseconds (the foreground's outer contours only
    when a skin component stays inside the table; a component lies in the one foreground
    component its first outline point lies in)."""
    hand = np.zeros(skin.shape, np.uint8)
    contours, _ = cv2.findContours(skin, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    reach = _crosses(contours, outside)
    arms: list[np.ndarray] = []
    if not all(reach):
        outer, _ = cv2.findContours(fg, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        arms = [c for c, r in zip(outer, _crosses(outer, outside), strict=True) if r]
        for i, c in enumerate(contours):
            if not reach[i]:
                point = (float(c[0, 0, 0]), float(c[0, 0, 1]))
                reach[i] = any(cv2.pointPolygonTest(a, point, False) >= 0 for a in arms)
    hands: list[np.ndarray] = [c for c, r in zip(contours, reach, strict=True) if r]
    if not hands:
        return hand.view(bool), np.zeros(0, np.intp), None
    cv2.drawContours(hand, hands, -1, 1, thickness=cv2.FILLED)
    boxes = [cv2.boundingRect(c) for c in hands]   # (a filled outline stays in its box)
    box = (min(b[0] for b in boxes), min(b[1] for b in boxes),
           max(b[0] + b[2] for b in boxes), max(b[1] + b[3] for b in boxes))
    entry = np.zeros(0, np.intp)   # the hand's own pixels outside are the caller's to find
    if arms and not any(outside[c[:, 0, 1], c[:, 0, 0]].any() for c in hands):
        pts = np.vstack([a[:, 0] for a in arms])
        pts = pts[outside[pts[:, 1], pts[:, 0]] > 0]
        entry = pts[:, 1].astype(np.intp) * skin.shape[1] + pts[:, 0]
    return hand.view(bool), entry, box


def _crosses(contours: Sequence[np.ndarray], outside: np.ndarray) -> list[bool]:
    """Whether each contour ((n, 1, 2) x, y) has a point where ``outside`` is set (all
    contours' points looked up at once)."""
    flat, w = outside.ravel(), outside.shape[1]   # (flat lookups: cheaper than 2-D ones)
    if len(contours) < FEW_CONTOURS:
        return [bool(np.count_nonzero(flat.take(c[:, 0, 1] * w + c[:, 0, 0])))
                for c in contours]
    pts = np.concatenate(contours)[:, 0]
    hit = flat.take(pts[:, 1] * w + pts[:, 0]) > 0
    lengths = np.fromiter(map(len, contours), np.intp, len(contours))
    starts = np.cumsum(lengths) - lengths
    return np.logical_or.reduceat(hit, starts).tolist()


def hand_tip(points: np.ndarray, entry: np.ndarray) -> tuple[float, float] | None:
    """The tip (x, y) [m] of a hand given its table points (n, 3) and those of the arm
    where it comes in (m, 3) (None: no points)."""
    if not len(points) or not len(entry):
        return None
    xy = points[:, :2].astype(np.float64)
    arm = entry[:, :2].astype(np.float64)
    d = xy - mean_rows(arm)
    d *= d   # the squared distances, as einsum("ij,ij->i", d, d) adds them
    tip = xy[np.argmax(np.add(d[:, 0], d[:, 1]))]
    return float(tip[0]), float(tip[1])


def kept(points: np.ndarray, keep: Sequence[Keep], tip: tuple[float, float] | None
         ) -> np.ndarray:
    """Which hand points (n, 3) [m] lie in a keep region (moved with the tip)."""
    inside = np.zeros(len(points), bool)
    for k in keep:
        cx, cy, radius = k.centre[0], k.centre[1], k.radius
        if k.follow is not None and tip is not None:
            cx, cy = cx + tip[0] - k.follow[0], cy + tip[1] - k.follow[1]
            radius += FOLLOW_SLACK
        d2 = (points[:, 0] - cx) ** 2 + (points[:, 1] - cy) ** 2
        inside |= (d2 <= radius ** 2) & (points[:, 2] <= k.top)
    return inside
