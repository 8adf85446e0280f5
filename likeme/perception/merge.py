"""Touching objects: one blob that holds two objects tracked apart a frame ago.

When a pushed object comes to rest against another, their blobs merge and the tracker
would see one object where there were two. Given the objects' centroids in the previous
frame (``priors``, table (x, y) [m]), and only when fewer blobs lie within ``reach`` of
some prior than there are priors (one object seems to have vanished; blobs far from every
prior -- a hand fragment, something new -- do not count), a blob whose points lie within
``reach`` of two or more priors that are nearer to it than to any other blob is split
between them: each point
goes to the nearest centre, and the centres are re-estimated a few times (k-means in the
table plane, seeded at the priors). A split leaving a part under ``min_points`` is not made.

What a prior also knows (``Prior``) makes the split see more:

- its colour at rest: when the colours of all the objects in a blob are known, a point
  goes to the centre nearest in the table plane *plus* SPLIT_CHROMA x its chroma distance
  from the object's colour (an object carried over another of another colour, or a lemon
  against a pear half under an arm, splits along the colour edge, not down the middle);
- its last top height: a point more than SPLIT_ABOVE above it belongs to another object
  of the blob (what is carried over an object is higher than that object's top; same
  colours do not tell them apart, heights do);
- hidden objects: an object not seen in the previous frame (under an arm, say) is a prior
  too, but only for a blob with room for it: the blob's area is at least ROOM x the sum of
  the areas at rest of the objects it would hold (two touching objects that come out from
  under an arm as one blob are two; one object beside a hidden one's last place is one).

Objects touching from the first frame have no priors: ``split_touching`` tells them apart
by the dip of the height profile where they meet, or by colour (before the hand arrives the tracker
fixes their count, and from then on the priors keep them apart).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from likeme.perception.segment import Blob

__all__ = ["Prior", "split_merged", "split_touching", "pixel_chroma"]

REACH = 0.03  # [m] a prior within this of a blob's points is inside the blob
#: A blob has room for a hidden object when its area is at least this share of the areas
#: at rest of all the objects it would hold (one object's blob is about half of two's).
ROOM = 0.8
SPLIT_CHROMA = 0.5    # [m per chroma unit] colour in a split: lemon-pear's 0.10 = 5 cm
#: [m] an object rises at most this much between frames unless carried (a carry lifts it
#: 5 cm a frame at 15 fps): a point higher above its last top is the carried one's
SPLIT_ABOVE = 0.04
TOUCH_CELL = 0.006    # [m] height-map cell of split_touching
TOUCH_VALLEY = 0.012  # [m] touching objects' surfaces dip this much where they meet
TOUCH_CHROMA = 0.05   # chromaticity distance of two colours (lemon-pear 0.10, lemon-chicken 0.15)
TOUCH_COHERENT = 0.85  # share of a colour cluster's points nearer its own centre
TOUCH_MIN_CELLS = 12  # cells a peak needs (12 x 0.36 cm2: about 4 cm2, a fingertip)
NEAR_SAMPLE = 32      # points per blob of the quick "every object is still there" test


@dataclass(frozen=True)
class Prior:
    """An object known before this frame: ``xy`` where it was last seen [m]; ``chroma``
    its colour at rest (None: unknown); ``area_px`` its blob's area at rest [full-res
    px]; ``seen``: it was seen in the previous frame (else it is hidden); ``top``: its
    top height when last seen [m] (None: unknown)."""

    xy: tuple[float, float]
    chroma: tuple[float, float] | None = None
    area_px: int = 0
    seen: bool = True
    top: float | None = None


def split_merged(blobs: Sequence[Blob], priors: Sequence[tuple[float, float] | Prior], *,
                 min_points: int = 20, reach: float = REACH, iterations: int = 4,
                 colors: Callable[[Blob], np.ndarray] | None = None,
                 step: int = 2) -> list[Blob]:
    """The blobs, with every merged blob split into one blob per object it holds (module
    docstring). colors(blob): the (N, 3) uint8 RGB of its pixels (for priors whose colour
    is known); step: the grid step of the blobs (for areas)."""
    known = [p if isinstance(p, Prior) else Prior(xy=(p[0], p[1])) for p in priors]
    if len(known) < 2 or not blobs:
        return list(blobs)
    seeds = np.array([p.xy for p in known], dtype=np.float64).reshape(-1, 2)
    if all(p.seen for p in known) and _enough_near(blobs, seeds, reach):
        return list(blobs)
    ends = np.cumsum([len(b.points) for b in blobs])
    starts = np.concatenate(([0], ends[:-1]))
    every = np.concatenate([b.points[:, :2] for b in blobs]).astype(np.float64)
    near = np.minimum.reduceat(_distances(every, seeds), starts, axis=0)  # (blobs, priors)
    seen = np.array([p.seen for p in known])
    vanished = np.count_nonzero(near[:, seen].min(axis=1, initial=np.inf) < reach) \
        < np.count_nonzero(seen)
    if not vanished and seen.all():
        return list(blobs)
    xys = [every[a:b] for a, b in zip(starts, ends, strict=True)]
    owner = np.argmin(near, axis=0)  # each prior belongs to its nearest blob only
    out: list[Blob] = []
    for i, (blob, xy) in enumerate(zip(blobs, xys, strict=True)):
        inside = list(np.flatnonzero((owner == i) & (near[i] < reach)))
        room = len(blob.u) * step * step >= ROOM * sum(known[k].area_px for k in inside)
        if not room or all(seen[k] for k in inside):   # no hidden one, or no room for it
            inside = [k for k in inside if seen[k]] if vanished else []
        parts = _split(xy, blob, [known[k] for k in inside], colors, iterations) \
            if len(inside) >= 2 else None
        if parts is None or min(np.bincount(parts, minlength=len(inside))) < min_points:
            out.append(blob)
            continue
        for k in range(len(inside)):
            sel = parts == k
            out.append(Blob(u=blob.u[sel], v=blob.v[sel], points=blob.points[sel]))
    return sorted(out, key=lambda b: -len(b.u))


def _enough_near(blobs: Sequence[Blob], seeds: np.ndarray, reach: float) -> bool:
    """Whether as many blobs as there are priors have one of every NEAR_SAMPLE-th point
    within ``reach`` of a prior: the same distances as the full test on a subset, so when
    it holds so does the full test's (no prior seems to have vanished), at a fraction of
    its cost."""
    if any(not len(b.points) for b in blobs):
        return False
    sample = [b.points[::max(1, len(b.points) // NEAR_SAMPLE), :2] for b in blobs]
    starts = np.cumsum([0] + [len(s) for s in sample[:-1]])
    every = np.concatenate(sample).astype(np.float64)
    near = np.minimum.reduceat(_distances(every, seeds), starts, axis=0)
    return bool(np.count_nonzero(near.min(axis=1) < reach) >= len(seeds))


def _split(xy: np.ndarray, blob: Blob, priors: list[Prior],
           colors: Callable[[Blob], np.ndarray] | None, iterations: int) -> np.ndarray:
    """Labels (N,): k-means in the table plane seeded at the priors, with each point's
    chroma distance from each prior's colour (x SPLIT_CHROMA [m]) added when all are known,
    and no point more than SPLIT_ABOVE above a prior's last top given to it."""
    centres = np.array([p.xy for p in priors], dtype=np.float64)
    extra = np.zeros((len(xy), len(priors)))
    if colors is not None and all(p.chroma is not None for p in priors):
        chroma = pixel_chroma(colors(blob))
        ref = np.array([p.chroma for p in priors], dtype=np.float64)
        extra += (SPLIT_CHROMA * np.linalg.norm(chroma[:, None] - ref[None], axis=2)) ** 2
    if all(p.top is not None for p in priors):
        above = blob.points[:, 2, None] > np.array([p.top for p in priors]) + SPLIT_ABOVE
        above[above.all(axis=1)] = False          # too high for all: no one's in particular
        extra[above] = np.inf
    return _kmeans(xy, centres, iterations, extra=extra if extra.any() else None)


def _distances(xy: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """(n, k) distances [m] of points (n, 2) to centres (k, 2): the same floats as
    ``np.linalg.norm(xy[:, None] - centres[None], axis=2)``, without its (n, k, 2) array."""
    dx = xy[:, 0, None] - centres[None, :, 0]
    dy = xy[:, 1, None] - centres[None, :, 1]
    dx *= dx
    dy *= dy
    dx += dy
    return np.sqrt(dx, out=dx)


def _kmeans(xy: np.ndarray, centres: np.ndarray, iterations: int,
            extra: np.ndarray | None = None) -> np.ndarray:
    """Labels (N,) of k-means in the table plane from ``centres`` (k, 2); ``extra`` (N, k):
    a cost added to each point's squared distance from each centre (None: plain)."""
    centres = centres.copy()
    labels = np.zeros(len(xy), np.intp)
    for _ in range(iterations):
        if extra is None:
            labels = np.argmin(_distances(xy, centres), axis=1)
        else:
            labels = np.argmin(((xy[:, None, :] - centres[None]) ** 2).sum(axis=2) + extra,
                               axis=1)
        for k in range(len(centres)):
            if np.any(labels == k):
                centres[k] = xy[labels == k].mean(axis=0)
    return labels


def split_touching(blob: Blob, colors: np.ndarray | None = None, *, cell: float = TOUCH_CELL,
                   valley: float = TOUCH_VALLEY, min_points: int = 20,
                   iterations: int = 4) -> list[Blob]:
    """One blob -> the objects it holds (for objects touching before any are tracked),
    told apart by depth, else by colour. Depth: the blob's top view as a height map of
    ``cell`` [m] cells (highest point per cell); lowering a threshold from the highest
    cell down, two or more components above it that each rise ``valley`` [m] above it
    are two objects touching (the surfaces dip where rounded objects meet). Colour
    (``colors``: (N, 3) uint8 RGB of the blob's pixels): two clusters of chromaticity
    (r, g) / (r + g + b) -- blind to shading -- more than TOUCH_CHROMA apart, each
    spatially coherent (TOUCH_COHERENT of its points nearer its own centre), split by
    colour. The depth peaks seed a k-means split of the points in the table plane."""
    xy, z = blob.points[:, :2].astype(np.float64), blob.points[:, 2].astype(np.float64)
    if len(z) < 2 * min_points:
        return [blob]
    lo = xy.min(axis=0)
    ij = np.floor((xy - lo) / cell).astype(np.intp)
    h, w = ij.max(axis=0) + 1
    top = np.full((h, w), -np.inf)
    np.maximum.at(top, (ij[:, 0], ij[:, 1]), z)
    seeds = _peaks(top, valley, lo, cell)
    parts: np.ndarray | None
    if len(seeds) >= 2:
        parts = _kmeans(xy, seeds, iterations)
    elif colors is not None:
        parts = _colour_parts(xy, colors, min_points)
        if parts is None:
            return [blob]
    else:
        return [blob]
    counts = np.bincount(parts)
    if counts.min() < min_points:
        return [blob]
    return [Blob(u=blob.u[parts == k], v=blob.v[parts == k], points=blob.points[parts == k])
            for k in range(len(counts))]


def _peaks(top: np.ndarray, valley: float, lo: np.ndarray, cell: float) -> np.ndarray:
    """Centres (k, 2) [m] of the parts of a height map that stand ``valley`` above a
    common threshold, at the highest threshold that separates two or more."""
    known = np.isfinite(top)
    zmax, zmin = float(top[known].max()), float(top[known].min())
    top = cv2.medianBlur(np.where(known, top, zmin).astype(np.float32), 3)  # depth noise
    level = zmax - valley
    while level > zmin + 0.5 * valley:
        n, labels = cv2.connectedComponents((top > level).astype(np.uint8), connectivity=8)
        tall = [k for k in range(1, n)
                if np.count_nonzero(labels == k) >= TOUCH_MIN_CELLS
                and top[labels == k].max() >= level + valley]
        if len(tall) >= 2:
            return np.array([(np.argwhere(labels == k).mean(axis=0) + 0.5) * cell + lo
                             for k in tall])
        level -= 0.25 * valley
    return np.zeros((0, 2))


def pixel_chroma(colors: np.ndarray) -> np.ndarray:
    """Chromaticity (N, 2) (r, g) / (r + g + b) of (N, 3) uint8 RGB colours (+1 each: no
    0/0): the colour without its brightness, so the same across a shaded surface."""
    rgb = colors.reshape(-1, 3).astype(np.float64) + 1.0
    return rgb[:, :2] / rgb.sum(axis=1, keepdims=True)


def _colour_parts(xy: np.ndarray, colors: np.ndarray, min_points: int) -> np.ndarray | None:
    """Labels (N,) of two well-separated, spatially coherent colour clusters, or None."""
    chroma = pixel_chroma(colors)
    a = chroma[np.argmax(np.linalg.norm(chroma - chroma.mean(axis=0), axis=1))]
    b = chroma[np.argmax(np.linalg.norm(chroma - a, axis=1))]
    centres = np.array([a, b])
    for _ in range(5):
        labels = np.argmin(np.linalg.norm(chroma[:, None] - centres[None], axis=2), axis=1)
        if min(np.bincount(labels, minlength=2)) < min_points:
            return None
        centres = np.array([chroma[labels == k].mean(axis=0) for k in (0, 1)])
    if np.linalg.norm(centres[0] - centres[1]) < TOUCH_CHROMA:
        return None
    places = np.array([xy[labels == k].mean(axis=0) for k in (0, 1)])
    nearer = np.argmin(np.linalg.norm(xy[:, None] - places[None], axis=2), axis=1)
    coherent = min(np.mean(nearer[labels == k] == k) for k in (0, 1))
    return labels if coherent >= TOUCH_COHERENT else None
