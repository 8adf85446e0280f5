"""Blob -> Detection: centroid, rotated box and discrete state (paper III-C).

The state is the domain's (``likeme.spec.DomainSpec.state_of`` of the centroid; default
the paper's domain): the same classifier the simulator's ground truth uses.

Every blob pixel is back-projected with its depth to the table frame. The object's upper
half (points above the middle of its visible height range) is its top: its mean (x, y) is
the centroid -- the sides a tilted camera also sees would pull it towards the camera.
The grasp box is the top's rotated box in the table frame: its major axis is the principal
axis of the top's (x, y) points and its size their extents along the axes. (On rounded
objects -- pear, lemon -- ``cv2.minAreaRect`` is ill-conditioned: measured on ray-cast
ellipsoids its angle was off by up to 12 degrees against 3 for the principal axis;
``rotated_box`` offers it, with an angle taken from the box corners, so the same on every
OpenCV version, whose own angle convention changed in 4.5.1.) Angles are in [-pi/2, pi/2).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from likeme.base.fast import assemble, mean_rows
from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame
from likeme.perception.merge import pixel_chroma, split_merged
from likeme.perception.segment import MIN_AREA_FRAC, Blob, segment
from likeme.perception.skin import SkinModel
from likeme.spec import DomainSpec, load_domain

__all__ = ["Detection", "detect", "describe_blob", "describe_blobs", "rotated_box",
           "chroma"]


@dataclass(frozen=True)
class Detection:
    """One object seen in one frame.

    centroid: (x, y) in the table frame [m].  angle: major axis in the table frame [rad],
    in [-pi/2, pi/2).  size: (length, width) of the top's rotated box [m].  height: top of
    the object above the table plane [m] (90th percentile).  area_px: full-res pixels.
    pixel_centroid: (u, v) [px].  state: the domain's state of the centroid.
    chroma: mean chromaticity (r, g) / (r + g + b) of its pixels (blind to shading; None:
    colours not given).
    """

    centroid: tuple[float, float]
    angle: float
    size: tuple[float, float]
    height: float
    area_px: int
    pixel_centroid: tuple[float, float]
    state: str
    chroma: tuple[float, float] | None = None


def describe_blob(blob: Blob, *, domain: DomainSpec, step: int = 2,
                  colors: np.ndarray | None = None) -> Detection:
    """Centroid, box, height and state (in ``domain``) of one blob; with ``colors`` (N, 3)
    uint8 RGB of (some of) its pixels, its chroma too."""
    return describe_blobs([blob], domain=domain, step=step,
                          colors=None if colors is None else [colors])[0]


def describe_blobs(blobs: Sequence[Blob], *, domain: DomainSpec, step: int = 2,
                   colors: Sequence[np.ndarray] | None = None) -> list[Detection]:
    """``describe_blob`` of each blob, their states classified in one call; ``colors``:
    per blob, its colours (or None)."""
    if not blobs:
        return []
    parts = [_measure(b, step) for b in blobs]
    states = domain.state_index(np.array([p["centroid"] for p in parts]))
    tints = [None] * len(blobs) if colors is None else _chromas(colors)
    return [_detection(p, domain.domain.states[int(k)], c)
            for p, k, c in zip(parts, states, tints, strict=True)]


def _detection(fields: dict, state: str, chroma: tuple[float, float] | None) -> Detection:
    """``Detection(**fields, state=state, chroma=chroma)`` without the frozen dataclass's
    ``__init__`` (:func:`likeme.base.fast.assemble`: a tenth of a frame's describing)."""
    return assemble(Detection, **fields, state=state, chroma=chroma)


def _measure(blob: Blob, step: int) -> dict:
    """A Detection's fields of one blob, all but its state and chroma."""
    z = blob.points[:, 2]
    n = len(z)
    k10, k90 = int(0.1 * (n - 1)), int(0.9 * (n - 1))
    part = np.partition(z, (k10, k90))
    z10, z90 = float(part[k10]), float(part[k90])
    top = blob.points[z >= 0.5 * (z10 + z90)]
    if len(top) < 3:
        top = blob.points
    mean = mean_rows(top[:, :2])
    x, y = float(mean[0]), float(mean[1])
    angle, size = _box(top[:, :2], mean)
    n_px = len(blob.u)
    u = np.add.reduce(blob.u, dtype=np.float64) / np.intp(n_px)   # (= u.mean(), as below)
    v = np.add.reduce(blob.v, dtype=np.float64) / np.intp(n_px)
    return dict(centroid=(x, y), angle=angle, size=size, height=float(z90),
                area_px=int(n_px) * step * step, pixel_centroid=(float(u), float(v)))


def _chromas(colors: Sequence[np.ndarray]) -> list[tuple[float, float]]:
    """``chroma`` of each set of colours: every pixel's chromaticity from one call over
    all of them (per pixel, so the same floats), then each set's mean (``mean_rows``:
    the same floats as ``mean(axis=0)``) of its own rows."""
    flat = [np.asarray(c).reshape(-1, 3) for c in colors]
    if any(not len(c) for c in flat):
        return [chroma(c) for c in colors]
    every = pixel_chroma(np.concatenate(flat))
    out, start = [], 0
    for c in flat:
        r, g = mean_rows(every[start:start + len(c)])
        out.append((float(r), float(g)))
        start += len(c)
    return out


def chroma(colors: np.ndarray) -> tuple[float, float]:
    """Mean chromaticity (r, g) / (r + g + b) of (N, 3) uint8 RGB colours (+1 each: no 0/0)."""
    r, g = pixel_chroma(colors).mean(axis=0)
    return float(r), float(g)


def _box(xy: np.ndarray, mean: np.ndarray | None = None) -> tuple[float, tuple[float, float]]:
    """Major-axis angle (principal axis of the points) and extents along the axes [m];
    ``mean``: the points' mean, if known."""
    d = xy - (mean_rows(xy) if mean is None else mean)
    sxx, syy, sxy = float(d[:, 0] @ d[:, 0]), float(d[:, 1] @ d[:, 1]), float(d[:, 0] @ d[:, 1])
    angle = 0.5 * math.atan2(2 * sxy, sxx - syy)  # the major eigenvector of the 2x2 scatter
    angle = (angle + math.pi / 2) % math.pi - math.pi / 2
    c, s = math.cos(angle), math.sin(angle)
    d = d.astype(np.float64)   # (once: what each product would cast it to)
    along, across = d @ np.array([c, s]), d @ np.array([-s, c])
    return angle, (float(_ptp(along)), float(_ptp(across)))


def _ptp(a: np.ndarray) -> np.floating:
    """``np.ptp(a)`` of a 1-D array: its maximum less its minimum."""
    return np.maximum.reduce(a) - np.minimum.reduce(a)


def rotated_box(xy: np.ndarray) -> tuple[tuple[float, float], tuple[float, float], float]:
    """``cv2.minAreaRect`` of (N, 2) points with a version-independent angle: (centre,
    (length, width), major-axis angle in [-pi/2, pi/2)), computed from the box corners."""
    rect = cv2.minAreaRect(np.ascontiguousarray(xy, dtype=np.float32))
    corners = cv2.boxPoints(rect)
    e1, e2 = corners[1] - corners[0], corners[2] - corners[1]
    l1, l2 = float(np.hypot(*e1)), float(np.hypot(*e2))
    major = e1 if l1 >= l2 else e2
    angle = (math.atan2(float(major[1]), float(major[0])) + math.pi / 2) % math.pi - math.pi / 2
    centre = (float(rect[0][0]), float(rect[0][1]))
    return centre, (max(l1, l2), min(l1, l2)), angle


def detect(frame: Frame, *, camera: Camera, background: Background,
           skin: SkinModel | None = None, step: int = 2,
           min_area_frac: float = MIN_AREA_FRAC,
           priors: Sequence[tuple[float, float]] = (), where: str = "frame",
           domain: DomainSpec | None = None) -> list[Detection]:
    """The objects in one frame, largest first, at most ``camera.max_objects``.

    domain: whose table outline masks the image and whose regions name the states (None:
    the paper's domain).
    skin: None uses camera.extra["skin"] if present, else SkinModel.default().
    priors: the objects' centroids (x, y) [m] in the previous frame, if known: a blob
    holding two of them is split (touching objects; see ``merge``).
    Raises FrameError (malformed frame) or UnusableFrameError (too few depth readings).
    """
    skin = SkinModel.for_camera(camera.extra) if skin is None else skin
    domain = load_domain(None) if domain is None else domain
    seg = segment(frame, camera=camera, background=background, skin=skin, step=step,
                  min_area_frac=min_area_frac, where=where, table=domain.table)
    blobs = split_merged(seg.blobs, priors) if len(priors) >= 2 else seg.blobs
    return describe_blobs(blobs[:camera.max_objects], domain=domain, step=step)
