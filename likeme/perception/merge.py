"""Touching objects: one blob that holds two objects tracked apart a frame ago.

When a pushed object comes to rest against another, their blobs merge and the tracker
would see one object where there were two. Given the objects' centroids in the previous
frame (``priors``, table (x, y) [m]), and only when there are fewer blobs than priors (one
object seems to have vanished), a blob whose points lie within ``reach`` of two or more
priors that are nearer to it than to any other blob is split between them: each point
goes to the nearest centre, and the centres are re-estimated a few times (k-means in the
table plane, seeded at the priors). A split leaving a part under ``min_points`` is not made.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from likeme.perception.segment import Blob

__all__ = ["split_merged"]

REACH = 0.03  # [m] a prior within this of a blob's points is inside the blob


def split_merged(blobs: Sequence[Blob], priors: Sequence[tuple[float, float]], *,
                 min_points: int = 20, reach: float = REACH, iterations: int = 4) -> list[Blob]:
    """The blobs, with every merged blob split into one blob per object it holds."""
    if len(priors) < 2 or len(blobs) >= len(priors) or not blobs:
        return list(blobs)
    seeds = np.asarray(priors, dtype=np.float64).reshape(-1, 2)
    xys = [b.points[:, :2].astype(np.float64) for b in blobs]
    near = np.array([np.linalg.norm(xy[:, None, :] - seeds[None], axis=2).min(axis=0)
                     for xy in xys])                                  # (n_blobs, n_priors)
    owner = np.argmin(near, axis=0)  # each prior belongs to its nearest blob only
    out: list[Blob] = []
    for i, (blob, xy) in enumerate(zip(blobs, xys, strict=True)):
        inside = np.flatnonzero((owner == i) & (near[i] < reach))
        parts = _kmeans(xy, seeds[inside], iterations) if len(inside) >= 2 else None
        if parts is None or min(np.bincount(parts, minlength=len(inside))) < min_points:
            out.append(blob)
            continue
        for k in range(len(inside)):
            sel = parts == k
            out.append(Blob(u=blob.u[sel], v=blob.v[sel], points=blob.points[sel]))
    return sorted(out, key=lambda b: -len(b.u))


def _kmeans(xy: np.ndarray, centres: np.ndarray, iterations: int) -> np.ndarray:
    centres = centres.copy()
    labels = np.zeros(len(xy), np.intp)
    for _ in range(iterations):
        labels = np.argmin(np.linalg.norm(xy[:, None, :] - centres[None], axis=2), axis=1)
        for k in range(len(centres)):
            if np.any(labels == k):
                centres[k] = xy[labels == k].mean(axis=0)
    return labels
