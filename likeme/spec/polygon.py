"""A simple polygon's signed depth and the check that a vertex list is a simple polygon.

``polygon_depth``: exact Euclidean distance to the boundary, positive inside (even-odd
rule, the boundary inside). With a finite ``reach`` [m] the depth is clipped to
``[-reach, reach]``; then each edge only meets the points within ``reach`` of its
bounding box and the points of its own y-span (the crossing count), found by bisection
in the points sorted by y: about ``m log m + m k + n`` work for ``m`` points, ``n``
edges and ``k`` edges crossing a horizontal line, instead of ``m n``. Signs do not
depend on ``reach``. Without a reach every point meets every edge, in blocks of at most
``BLOCK`` (point, edge) pairs.

``crossing_edges``: the first two edges of a closed vertex list that meet other than at
the vertex two neighbouring edges share (a self-intersection, a touching vertex, or an
edge folding back on its neighbour), all pairs at once in blocks, or None.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["polygon_depth", "crossing_edges", "BLOCK"]

#: Most (point, edge) pairs held at once [pairs]: ~8 MB per float64 array.
BLOCK = 1 << 20


def polygon_depth(vertices: np.ndarray, xy: np.ndarray, *,
                  reach: float = math.inf) -> np.ndarray:
    """Signed depth [m] of points ``xy`` (..., 2) in the polygon ``vertices`` (n, 2);
    (...), clipped to +-``reach`` [m]. NaN coordinates give NaN."""
    v = np.asarray(vertices, dtype=float)
    p = np.asarray(xy, dtype=float)
    flat = p.reshape(-1, 2)
    if math.isinf(reach):
        out = _all_edges(v, flat)
    else:
        out = _within_reach(v, flat, reach)
    out[np.isnan(flat).any(axis=1)] = np.nan
    return out.reshape(p.shape[:-1])


def _segment_distance(px: np.ndarray, py: np.ndarray, a: np.ndarray,
                      ab: np.ndarray) -> np.ndarray:
    """Distance [m] from points (px, py) to the segments from ``a`` along ``ab``
    (broadcast over the last axis of ``a`` and ``ab``: x = [..., 0], y = [..., 1])."""
    ax, ay, abx, aby = a[..., 0], a[..., 1], ab[..., 0], ab[..., 1]
    t = np.clip(((px - ax) * abx + (py - ay) * aby) / (abx * abx + aby * aby), 0.0, 1.0)
    return np.hypot(px - (ax + t * abx), py - (ay + t * aby))


def _all_edges(v: np.ndarray, p: np.ndarray) -> np.ndarray:
    a, b = v, np.roll(v, -1, axis=0)
    ab = b - a
    out = np.empty(len(p))
    step = max(1, BLOCK // len(v))
    for lo in range(0, len(p), step):
        px, py = p[lo:lo + step, :1], p[lo:lo + step, 1:]   # (c, 1): against every edge
        dist = _segment_distance(px, py, a, ab).min(axis=1)
        crosses = (a[:, 1] > py) != (b[:, 1] > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_at = a[:, 0] + (py - a[:, 1]) * ab[:, 0] / ab[:, 1]
        inside = np.count_nonzero(crosses & (px < x_at), axis=1) % 2 == 1
        out[lo:lo + step] = np.where(inside, dist, -dist)
    return out


def _within_reach(v: np.ndarray, p: np.ndarray, reach: float) -> np.ndarray:
    order = np.argsort(p[:, 1], kind="stable")
    xs, ys = p[order, 0], p[order, 1]
    w = np.roll(v, -1, axis=0)
    lo, hi = np.minimum(v, w), np.maximum(v, w)             # each edge's box (n, 2)
    cross_from = np.searchsorted(ys, lo[:, 1])              # lo_y <= y < hi_y: the
    cross_to = np.searchsorted(ys, hi[:, 1])                # points the edge crosses
    near_from = np.searchsorted(ys, lo[:, 1] - reach)       # (numpy's default side: the
    near_to = np.searchsorted(ys, hi[:, 1] + reach, side="right")  # first >=; here past <=)
    inside = np.zeros(len(p), dtype=bool)
    dist = np.full(len(p), float(reach))
    for i, (a, b) in enumerate(zip(v, w, strict=True)):
        ab = b - a
        if cross_to[i] > cross_from[i]:                     # ab[1] != 0 here
            s = slice(cross_from[i], cross_to[i])
            inside[s] ^= xs[s] < a[0] + (ys[s] - a[1]) * ab[0] / ab[1]
        sx = xs[near_from[i]:near_to[i]]
        k = np.flatnonzero((sx >= lo[i, 0] - reach) & (sx <= hi[i, 0] + reach))
        if k.size:
            k += near_from[i]
            dist[k] = np.minimum(dist[k], _segment_distance(xs[k], ys[k], a, ab))
    out = np.empty(len(p))
    out[order] = np.where(inside, dist, -dist)
    return out


def crossing_edges(vertices: np.ndarray) -> tuple[int, int] | None:
    """The first pair (i, j), i < j, of edges (edge i runs from vertex i to vertex i + 1,
    the last one back to vertex 0) that meet where a simple polygon's edges do not; None
    for a simple polygon. Vertices must be distinct. Only pairs whose bounding boxes
    overlap are looked at closely."""
    v = np.asarray(vertices, dtype=float)
    n = len(v)
    a, b = v, np.roll(v, -1, axis=0)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    step = max(1, BLOCK // n)
    for first in range(0, n, step):
        rows = np.arange(first, min(n, first + step))
        near = ((lo[rows, None] <= hi[None]) & (lo[None] <= hi[rows, None])).all(axis=-1)
        i, j = np.nonzero(near)
        i += first
        keep = j > i
        i, j = i[keep], j[keep]
        nxt = j == i + 1                                 # neighbours share vertex i + 1:
        wrap = (i == 0) & (j == n - 1)                   # wrong only when the second runs
        bad = np.where(nxt, _folds_back(a[i], b[i], b[j]),   # back along the first
                       np.where(wrap, _folds_back(a[j], b[j], b[i]), _meet(a[i], b[i],
                                                                            a[j], b[j])))
        if bad.any():
            k = int(np.argmax(bad))
            return (int(i[k]), int(j[k]))
    return None


def _cross(o: np.ndarray, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(p - o) x (q - o), over the last axis (x, y)."""
    return ((p[..., 0] - o[..., 0]) * (q[..., 1] - o[..., 1])
            - (p[..., 1] - o[..., 1]) * (q[..., 0] - o[..., 0]))


def _meet(p1: np.ndarray, p2: np.ndarray, p3: np.ndarray, p4: np.ndarray) -> np.ndarray:
    """Whether segments p1-p2 and p3-p4 whose bounding boxes overlap share a point
    (touching counts)."""
    sides_34 = np.sign(_cross(p1, p2, p3)) * np.sign(_cross(p1, p2, p4))
    sides_12 = np.sign(_cross(p3, p4, p1)) * np.sign(_cross(p3, p4, p2))
    return (sides_34 <= 0) & (sides_12 <= 0)


def _folds_back(p1: np.ndarray, p2: np.ndarray, p3: np.ndarray) -> np.ndarray:
    """Whether the edge p2-p3 after p1-p2 runs back along it (collinear, turning 180°)."""
    back = ((p1[..., 0] - p2[..., 0]) * (p3[..., 0] - p2[..., 0])
            + (p1[..., 1] - p2[..., 1]) * (p3[..., 1] - p2[..., 1])) > 0
    return (_cross(p1, p2, p3) == 0) & back
