"""A mask's connected components from their outlines, without a label image.

OpenCV's labelling with statistics (``cv2.connectedComponentsWithStats``) writes a label
per pixel and gathers statistics per pixel; on the sparse masks of a tabletop (a few
objects, a hand, and a floor's hundreds of specks) that was most of the per-frame cost.
The outer outline of every 8-connected component is a top-level contour of
``cv2.findContours(RETR_CCOMP)`` (a component inside another's hole is top-level too), and
its bounding box is the outline's extent: the same components and boxes, from one scan.
"""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["components"]


def components(mask: np.ndarray, min_area: float) -> list[tuple[np.ndarray, tuple]]:
    """The 8-connected components of ``mask`` (uint8) whose bounding box (x, y, w, h)
    [grid px] does not touch the image border and holds at least ``min_area`` pixels:
    (outer outline (n, 1, 2), box) each, in OpenCV's contour order. The boxes are
    ``cv2.connectedComponentsWithStats``'s (``tests/perception/test_segment_fast.py``)."""
    contours, hierarchy = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return []
    h, w = mask.shape
    pts = np.concatenate(contours)[:, 0]
    lengths = np.fromiter(map(len, contours), np.intp, len(contours))
    starts = np.cumsum(lengths) - lengths
    x0, y0 = np.minimum.reduceat(pts, starts).T
    x1, y1 = np.maximum.reduceat(pts, starts).T + 1
    big = (hierarchy[0, :, 3] < 0) & (x0 > 0) & (y0 > 0) & (x1 < w) & (y1 < h) & \
        ((x1 - x0) * (y1 - y0) >= min_area)
    return [(contours[k], (int(x0[k]), int(y0[k]), int(x1[k] - x0[k]), int(y1[k] - y0[k])))
            for k in np.flatnonzero(big)]
