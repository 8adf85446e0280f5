"""A mask's connected components from their outlines, without a label image.

OpenCV's labelling with statistics (``cv2.connectedComponentsWithStats``) writes a label
per pixel and gathers statistics per pixel; on the sparse masks of a tabletop (a few
objects, a hand, and a floor's hundreds of specks) that was most of the per-frame cost.
The outer outline of every 8-connected component is a top-level contour of
``cv2.findContours(RETR_CCOMP)`` (a component inside another's hole is top-level too), and
its bounding box is the outline's extent (``cv2.boundingRect`` of its points): the same
components and boxes, from one scan.
"""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["components"]

#: [contours] from this many on, the boxes come from all outlines' points at once (one
#: numpy pass); below, from ``cv2.boundingRect`` of each (measured: cheaper under ~100)
MANY_CONTOURS = 100


def components(mask: np.ndarray, min_area: float) -> list[tuple[np.ndarray, tuple]]:
    """The 8-connected components of ``mask`` (uint8) whose bounding box (x, y, w, h)
    [grid px] does not touch the image border and holds at least ``min_area`` pixels:
    (outer outline (n, 1, 2), box) each, in OpenCV's contour order. The boxes are
    ``cv2.connectedComponentsWithStats``'s (``tests/perception/test_segment_fast.py``)."""
    contours, hierarchy = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return []
    top = hierarchy[0, :, 3] < 0
    boxes = _boxes_each if len(contours) < MANY_CONTOURS else _boxes_at_once
    return [(contours[k], box) for k, box in boxes(contours, top, mask.shape, min_area)]


def _big(x0, y0, bw, bh, shape: tuple[int, int], min_area: float):
    """Whether a box (x0, y0, w, h) stays off the border of an image of ``shape`` and
    holds ``min_area`` (scalars or arrays)."""
    h, w = shape
    return (x0 > 0) & (y0 > 0) & (x0 + bw < w) & (y0 + bh < h) & (bw * bh >= min_area)


def _boxes_each(contours, top: np.ndarray, shape: tuple[int, int], min_area: float
                ) -> list[tuple[int, tuple]]:
    """(index, box) of each big top-level contour, by ``cv2.boundingRect`` (the test of
    ``_big`` written out: one Python call per contour costs more than the test)."""
    h, w = shape
    out = []
    for k in np.flatnonzero(top).tolist():
        if len(contours[k]) == 1 and min_area > 1:
            continue   # one point: one pixel (a floor speck), 1 x 1
        x, y, bw, bh = cv2.boundingRect(contours[k])
        if x > 0 and y > 0 and x + bw < w and y + bh < h and bw * bh >= min_area:
            out.append((k, (x, y, bw, bh)))
    return out


def _boxes_at_once(contours, top: np.ndarray, shape: tuple[int, int], min_area: float
                   ) -> list[tuple[int, tuple]]:
    """(index, box) of each big top-level contour, from all contours' points at once."""
    pts = np.concatenate(contours)[:, 0]
    lengths = np.fromiter(map(len, contours), np.intp, len(contours))
    starts = np.cumsum(lengths) - lengths
    x0, y0 = np.minimum.reduceat(pts, starts).T
    x1, y1 = np.maximum.reduceat(pts, starts).T + 1
    k = np.flatnonzero(top & _big(x0, y0, x1 - x0, y1 - y0, shape, min_area))
    return list(zip(k.tolist(), zip(x0[k].tolist(), y0[k].tolist(), (x1 - x0)[k].tolist(),
                                    (y1 - y0)[k].tolist(), strict=True), strict=True))
