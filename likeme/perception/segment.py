"""Foreground -> hand removal -> object blobs (paper III-B), on a subsampled grid.

The masks are computed every ``step`` pixels (default 2: 320x240 for a Kinect), which keeps
the pipeline fast; blob pixels carry their full-resolution (u, v) and depth.

- foreground: a reading (>= MIN_DEPTH_MM) nearer than the background by more than its
  tolerance; points higher than MAX_HEIGHT above the table are never objects;
- the foreground is median-filtered (3x3: fills sensor dropouts, drops speckle);
- skin: foreground pixels inside the HSV skin band; hands, their tip and the ``keep``
  regions carved out of them (skin-coloured objects) are ``likeme.perception.hand``'s;
  hands are removed together with a thin fringe around them;
- an arm: with a hand in view, a blob reaching ARM_BEYOND past the table edge above the
  table plane is the sleeve, not an object;
- objects: the remaining foreground, closed (5x5: bridges stripes of missing readings
  across an object), split
  into connected components of at least ``min_area_frac`` of the table's image area
  (MIN_AREA_FRAC, 0.1 %; see there why not the authors' 0.3 %) that do not touch the
  image border; a blob's points are its foreground pixels (never a pixel without a depth
  reading).

Speed: every mask is a contiguous grid (one copy of the depth's grid pixels per frame, so
flat indexing never copies; at step 2 read as pixel pairs, ``_grid``), colours are looked
up only at foreground pixels, the components come from their outlines
(``likeme.perception.components``), not from a label image with per-pixel statistics, a
blob's pixels come from ``cv2.findNonZero``, the hand's fringe and pixels are worked out
in the hand's box only, and every blob's points are back-projected at once
(``tests/perception/test_segment_fast.py`` pins each against the direct way).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from likeme.base.errors import FrameError
from likeme.perception.background import Background
from likeme.perception.components import components
from likeme.perception.frames import Camera, Frame, validate_frame
from likeme.perception.hand import Keep, find_hands, hand_tip, kept
from likeme.perception.skin import SkinModel
from likeme.perception.table_grid import TableGeometry, table_geometry
from likeme.spec import Table

__all__ = ["Blob", "Keep", "Segmentation", "UnusableFrameError", "segment", "table_geometry",
           "MIN_AREA_FRAC", "TableGeometry"]

MIN_VALID_FRACTION = 0.25  # a frame with fewer depth readings on the table is unusable
MIN_DEPTH_MM = 200         # [mm] nearer readings are sensor junk (a Kinect reads from ~500)
MAX_HEIGHT = 0.8           # [m] object points higher above the table are not objects
HAND_FRINGE = 2            # [grid px] removed around a hand (its shaded, non-skin rim)
# Smallest object blob, as a fraction of the table's image area. The authors' code used
# 0.3 %, i.e. 34 cm2 of a 60 cm-radius table: the top-down silhouette of the calibrated
# lemon (8.6 x 6 cm) itself. Measured on simulator frames after exploration trials
# (Kinect noise, step 2) the lemon's blob is 0.27-0.33 % of the table, so at 0.3 % about
# half of all lemons vanished (seen off_table); depth speckle and floor noise stay below
# 0.03 %. 0.1 % leaves a factor of ~3 on both sides.
MIN_AREA_FRAC = 0.001
ARM_BEYOND = 0.1           # [m] no object hovers this far past the table edge: an arm does
ARM_MIN_Z = -0.02          # [m] ... above the table plane (objects past the edge fall below)
ENTRY_SAMPLE = 64          # arm points kept for where the arm comes in (the hand's tip)
HAND_SAMPLE = 256          # hand points kept per frame (for the hand's height over an object)


class UnusableFrameError(FrameError):
    """A frame that is well formed but cannot be read (e.g. no depth readings): skip it."""


@dataclass(frozen=True, eq=False)
class Blob:
    """One object component: full-res pixels u, v (N,), their table points (N, 3) [m]."""

    u: np.ndarray
    v: np.ndarray
    points: np.ndarray


@dataclass(frozen=True, eq=False)
class Segmentation:
    """Grid masks (h, w) bool and the object blobs, largest first. hand_points: up to
    HAND_SAMPLE table points (n, 3) [m] of the hand, evenly drawn (empty: no hand); tip:
    the hand's tip (x, y) [m] (``likeme.perception.hand.hand_tip``; None: no hand);
    has_hand: whether ``hand`` has a pixel (known while segmenting: no pass over it)."""

    step: int
    foreground: np.ndarray
    skin: np.ndarray
    hand: np.ndarray
    blobs: list[Blob]
    hand_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float32))
    tip: tuple[float, float] | None = None
    has_hand: bool = False


_CLOSE = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (5, 5))
_LITTLE = sys.byteorder == "little"
_FRINGE = np.ones((2 * HAND_FRINGE + 1,) * 2, np.uint8)


def segment(frame: Frame, *, camera: Camera, background: Background, skin: SkinModel,
            step: int = 2, min_area_frac: float = MIN_AREA_FRAC,
            keep: Sequence[Keep] = (), where: str = "frame",
            table: Table | None = None) -> Segmentation:
    """Segment one frame. FrameError for a malformed frame, UnusableFrameError for one
    with too few depth readings on the table. ``keep``: see the module docstring. table:
    the outline (None: the disc of ``camera.table_radius``)."""
    validate_frame(frame, camera, where)
    if background.shape != frame.depth.shape:
        raise FrameError(f"{where}: frame is {frame.depth.shape[::-1]} but the background is "
                         f"{background.shape[::-1]}")
    geo = table_geometry(camera, step, table)
    depth = _grid(frame.depth, step)   # (contiguous: flat indexing is free)
    reading = depth >= MIN_DEPTH_MM
    valid = np.count_nonzero(reading & geo.table) / geo.table_grid_px
    if valid < MIN_VALID_FRACTION:
        raise UnusableFrameError(f"{where}: unusable, only {valid:.0%} of the table has depth "
                                 f"readings (need {MIN_VALID_FRACTION:.0%})")
    raw = np.less(depth, background.threshold(step))
    raw &= reading
    raw = raw.view(np.uint8)
    fg = cv2.medianBlur(raw, 3)  # fills salt holes (dropouts) and drops speckle
    skin_mask = _skin(frame.color, fg, skin, geo)
    hand, entry, box = find_hands(skin_mask, fg, geo.outside)
    objects = fg
    hand_points, tip, has_hand = _hand(hand, reading, depth, geo, entry, keep, box)
    if has_hand and box is not None:   # a hand has its box
        objects = _without_hand(fg, hand, box)
    min_area = min_area_frac * geo.table_area_px / (step * step)
    blobs = _blobs(objects, raw, depth, geo, min_area,
                   arm_radius=geo.radius + ARM_BEYOND if has_hand else None)
    return Segmentation(step=step, foreground=fg.view(bool), skin=skin_mask.view(bool),
                        hand=hand, blobs=blobs, hand_points=hand_points, tip=tip,
                        has_hand=has_hand)


def _grid(depth: np.ndarray, step: int) -> np.ndarray:
    """``depth[::step, ::step]``, contiguous. At step 2 a native uint16 image with
    contiguous rows of even width is read as 32-bit words, two pixels each, whose low
    half (little-endian) is the even pixel: one cast of every other row instead of
    numpy's 2-byte strided copy, about 2.5x faster, the same values."""
    if step == 2 and _LITTLE and depth.dtype == np.uint16 and depth.ndim == 2 \
            and depth.strides[1] == 2 and depth.shape[1] % 2 == 0:
        return depth.view(np.uint32)[::2].astype(np.uint16)
    return np.ascontiguousarray(depth[::step, ::step])


def _without_hand(fg: np.ndarray, hand: np.ndarray, box: tuple[int, int, int, int]
                  ) -> np.ndarray:
    """fg (uint8 0/1) without the hand and a fringe of HAND_FRINGE around it, worked out
    in the hand's ``box`` grown by the fringe only (outside it the fringe is empty)."""
    h, w = fg.shape
    x0, y0 = max(box[0] - HAND_FRINGE, 0), max(box[1] - HAND_FRINGE, 0)
    x1, y1 = min(box[2] + HAND_FRINGE, w), min(box[3] + HAND_FRINGE, h)
    ring = cv2.dilate(hand[y0:y1, x0:x1].view(np.uint8), _FRINGE)
    objects = fg.copy()
    objects[y0:y1, x0:x1] = cv2.subtract(fg[y0:y1, x0:x1], ring)   # (0/1: saturated)
    return objects


def _hand(hand: np.ndarray, reading: np.ndarray, depth: np.ndarray, geo: TableGeometry,
          entry: np.ndarray, keep: Sequence[Keep], box: tuple[int, int, int, int] | None
          ) -> tuple[np.ndarray, tuple[float, float] | None, bool]:
    """The hand's sampled table points (n, 3) [m], its tip and whether a hand is left,
    after carving the ``keep`` regions out of ``hand`` (h, w) bool (in place); box: where
    the hand's pixels are (``find_hands``; None: none)."""
    if box is None:
        return np.zeros((0, 3), np.float32), None, False
    x0, y0, x1, y1 = box   # its pixels with a reading (without, a point is at the camera)
    xy = cv2.findNonZero((hand[y0:y1, x0:x1] & reading[y0:y1, x0:x1]).view(np.uint8))
    xy = np.zeros((0, 2), np.intp) if xy is None else xy.reshape(-1, 2)
    hidx = (xy[:, 1] + y0).astype(np.intp) * hand.shape[1] + (xy[:, 0] + x0)   # (raster
    every = _points(hidx, depth, geo) if keep else None   # (to carve the kept ones out)
    k = max(1, -(-len(hidx) // HAND_SAMPLE))                                   # order)
    sample = hidx[::k]
    hpts = _points(sample, depth, geo) if every is None else every[::k]   # (the same floats)
    out = geo.outside.ravel()[sample] > 0
    if out.any():
        entry_pts = hpts[out]
    else:
        entry = entry[depth.ravel()[entry] >= MIN_DEPTH_MM]
        entry_pts = _points(entry[::max(1, len(entry) // ENTRY_SAMPLE)], depth, geo)
    tip = hand_tip(hpts, entry_pts)
    if every is not None:
        carve = kept(every, keep, tip)
        if carve.any():
            hand.ravel()[hidx[carve]] = False
            hidx, every = hidx[~carve], every[~carve]
            return every[::max(1, -(-len(hidx) // HAND_SAMPLE))], tip, \
                bool(len(hidx)) or bool(hand.any())
    return hpts, tip, True


def _skin(color: np.ndarray, fg: np.ndarray, skin: SkinModel, geo: TableGeometry
          ) -> np.ndarray:
    """(h, w) uint8 0/1: the foreground grid pixels whose full-res colour is skin."""
    skin_mask = np.zeros(fg.shape, np.uint8)
    idx = np.flatnonzero(fg.view(bool))   # (a bool view: ~10x faster than on uint8)
    if idx.size:
        if color.flags.c_contiguous:
            full = idx if geo.step == 1 else geo.full_index[idx]   # (step 1: the same)
            colors = np.take(color.reshape(-1, 3), full, axis=0)
        else:   # (a flat view would be a copy of the whole image)
            vs, us = np.divmod(idx, fg.shape[1])
            colors = color[vs * geo.step, us * geo.step]
        skin_mask.ravel()[idx[skin.classify(colors)]] = 1
    return skin_mask


def _points(idx: np.ndarray, depth: np.ndarray, geo: TableGeometry) -> np.ndarray:
    """Table points (n, 3) [m] of flat grid indices ``idx``."""
    z = depth.ravel()[idx].astype(np.float32) / 1000.0
    return geo.origin + z[:, None] * geo.rays.reshape(-1, 3)[idx]


def _blobs(mask: np.ndarray, raw: np.ndarray, depth: np.ndarray, geo: TableGeometry,
           min_area: float, arm_radius: float | None = None) -> list[Blob]:
    """Components of ``mask`` (uint8); their points are the ``raw`` foreground pixels.
    With ``arm_radius`` [m], a blob with points beyond it above ARM_MIN_Z is an arm."""
    m = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, _CLOSE)  # bridges gaps of up to 4 grid px
    found = []
    for outline, (x0, y0, cw, ch) in components(m, min_area):
        sub = np.zeros((ch, cw), np.uint8)
        cv2.drawContours(sub, [outline], -1, 1, thickness=cv2.FILLED, offset=(-x0, -y0))
        sub &= raw[y0:y0 + ch, x0:x0 + cw]   # holes filled, then its foreground pixels
        xy = cv2.findNonZero(sub)   # (x, y) in raster order, as np.nonzero's
        if xy is not None and len(xy) >= min_area:
            xy = xy.reshape(-1, 2).astype(np.intp)
            vs, us = xy[:, 1] + y0, xy[:, 0] + x0
            found.append((len(vs), x0, y0, int(vs[0]), int(us[0]), vs, us))
    # largest first, then by box corner and first pixel (raster order): a fixed order
    found.sort(key=lambda f: (-f[0], f[1], f[2], f[3], f[4]))
    if not found:
        return []
    # every blob's points at once (the same floats as blob by blob), then cut per blob
    counts = np.array([f[0] for f in found])
    starts = np.cumsum(counts) - counts
    vs, us = np.concatenate([f[5] for f in found]), np.concatenate([f[6] for f in found])
    pts = _points(vs * m.shape[1] + us, depth, geo)
    low = pts[:, 2] <= MAX_HEIGHT
    n_low = np.add.reduceat(low, starts, dtype=np.intp)
    arm = np.zeros(len(found), bool) if arm_radius is None else np.logical_or.reduceat(
        low & (pts[:, 0] ** 2 + pts[:, 1] ** 2 > arm_radius ** 2) & (pts[:, 2] > ARM_MIN_Z),
        starts)
    u, v = us * geo.step, vs * geo.step
    blobs = []
    for k in np.flatnonzero((n_low >= min_area) & ~arm):
        part = slice(starts[k], starts[k] + counts[k])
        if n_low[k] == counts[k]:
            blobs.append(Blob(u=u[part], v=v[part], points=pts[part]))
        else:
            sel = low[part]
            blobs.append(Blob(u=u[part][sel], v=v[part][sel], points=pts[part][sel]))
    return blobs
