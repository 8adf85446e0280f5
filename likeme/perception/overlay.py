"""The picture a person wants when tuning thresholds: one frame with the background
dimmed, foreground kept, the hand tinted magenta, the domain's table edge and region
boundaries, and each object's rotated box (drawn at its top height) with its state
(coloured by the state's position in the domain). ``strip`` puts a few such frames of a
demonstration side by side under what ``watch`` read (each object's states, motion and
confidence), so a reader sees at a glance why it was read so."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import cv2
import numpy as np

from likeme.base.errors import FrameError
from likeme.base.files import write_atomic
from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame
from likeme.perception.segment import MIN_AREA_FRAC, Segmentation, segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import Detection, describe_blob
from likeme.spec import DomainSpec, load_domain
from likeme.spec.boundaries import boundary_segments

__all__ = ["overlay", "Overlay", "strip", "strip_frames", "STRIP_FRAMES", "png_bytes",
           "write_png"]

STRIP_FRAMES = 6     # overlay frames in a strip
STRIP_SCALE = 0.5    # each at half size


class Overlay(NamedTuple):
    """image: (H, W, 3) uint8 RGB; detections: all blobs, largest first (those beyond
    max_objects drawn grey); segmentation: the masks behind the picture."""

    image: np.ndarray
    detections: list[Detection]
    segmentation: Segmentation

# RGB colour of the i-th state's boxes (cycled for domains with more states)
_PALETTE = ((60, 200, 255), (255, 170, 40), (255, 60, 60), (120, 255, 120), (230, 120, 255),
            (255, 255, 120))


def overlay(frame: Frame, *, camera: Camera, background: Background,
            skin: SkinModel | None = None, step: int = 2,
            min_area_frac: float = MIN_AREA_FRAC, domain: DomainSpec | None = None) -> Overlay:
    """The picture of one frame, its detections and segmentation (states of ``domain``;
    None: the paper's)."""
    skin = SkinModel.for_camera(camera.extra) if skin is None else skin
    domain = load_domain(None) if domain is None else domain
    seg = segment(frame, camera=camera, background=background, skin=skin, step=step,
                  min_area_frac=min_area_frac, table=domain.table)
    dets = [describe_blob(b, domain=domain, step=step) for b in seg.blobs]
    h, w = frame.depth.shape
    grow = (w, h)
    fg = cv2.resize(seg.foreground.astype(np.uint8), grow, interpolation=cv2.INTER_NEAREST)
    hand = cv2.resize(seg.hand.astype(np.uint8), grow, interpolation=cv2.INTER_NEAREST)
    img = frame.color.astype(np.float32)
    img[fg == 0] *= 0.3
    img[hand > 0] = 0.5 * img[hand > 0] + 0.5 * np.array([255, 0, 255], np.float32)
    out = np.ascontiguousarray(img.astype(np.uint8))
    _draw_table(out, camera, domain)
    states = domain.domain.states
    for i, det in enumerate(dets):
        color = _PALETTE[states.index(det.state) % len(_PALETTE)]
        _draw_detection(out, camera, det, color if i < camera.max_objects else (128, 128, 128))
    return Overlay(out, dets, seg)


def _poly(camera: Camera, pts: np.ndarray) -> np.ndarray | None:
    uv = camera.table_to_pixels(pts)
    if np.isnan(uv).any():
        return None
    return np.round(uv).astype(np.int32).reshape(-1, 1, 2)


def _draw_table(img: np.ndarray, camera: Camera, domain: DomainSpec) -> None:
    pts = domain.geometry.outline_points()
    edge = _poly(camera, np.column_stack([pts, np.zeros(len(pts))]))
    if edge is not None:
        cv2.polylines(img, [edge], True, (255, 255, 255), 1, cv2.LINE_AA)
    for a, b in boundary_segments(domain):
        line = _poly(camera, np.array([[*a, 0.0], [*b, 0.0]]))
        if line is not None:
            cv2.polylines(img, [line], False, (80, 80, 255), 1, cv2.LINE_AA)


def _draw_detection(img: np.ndarray, camera: Camera, det: Detection,
                    color: tuple[int, int, int]) -> None:
    (x, y), (length, width), c = det.centroid, det.size, math.cos(det.angle)
    s = math.sin(det.angle)
    ax, ay = np.array([c, s]) * length / 2, np.array([-s, c]) * width / 2
    corners = [(x, y) + sx * ax + sy * ay for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    pts = np.array([[px, py, det.height] for px, py in corners])
    box = _poly(camera, pts)
    if box is not None:
        cv2.polylines(img, [box], True, color, 2, cv2.LINE_AA)
    u, v = (int(round(q)) for q in det.pixel_centroid)
    cv2.circle(img, (u, v), 3, color, -1)
    label = f"{det.state} ({x:+.2f},{y:+.2f}) h={det.height:.2f}"
    cv2.putText(img, label, (u + 6, v - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.4, color, 1, cv2.LINE_AA)


def strip(frames: Sequence[Frame], seen: Any, *, camera: Camera, background: Background,
          skin: SkinModel | None = None, count: int = STRIP_FRAMES,
          scale: float = STRIP_SCALE, domain: DomainSpec | None = None) -> np.ndarray:
    """A strip of ``count`` overlay frames side by side (evenly spaced from the first to the
    last; unusable ones left out), each ``scale`` of full size, under a banner line per
    object of ``seen`` (a ``Watch``): id, initial -> final, motion, confidence, and its
    warnings. (H, W, 3) uint8 RGB."""
    tiles = []
    for i in strip_frames(len(frames), count):
        try:
            img = overlay(frames[i], camera=camera, background=background, skin=skin,
                          domain=domain).image
        except FrameError:
            continue
        cv2.putText(img, f"frame {i}", (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.6,
                    (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA))
    if not tiles:
        raise FrameError("strip: none of the chosen frames is usable")
    row = np.concatenate(tiles, axis=1)
    lines = [f"object {o.id}: {o.initial} -> {o.final}  {o.motion}  confidence "
             f"{o.confidence:.2f}{'  UNCERTAIN' if o.uncertain else ''}" for o in seen.objects]
    lines += [f"warning: {w}" for w in seen.warnings]
    banner = np.zeros((18 * len(lines) + 8, row.shape[1], 3), np.uint8)
    for k, line in enumerate(lines):
        cv2.putText(banner, line[:160], (8, 18 * k + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                    (255, 255, 255), 1, cv2.LINE_AA)
    return np.ascontiguousarray(np.concatenate([banner, row], axis=0))


def strip_frames(n: int, count: int = STRIP_FRAMES) -> list[int]:
    """The frame indices a strip shows: ``count`` evenly spaced over 0 .. n-1."""
    if n <= 0:
        return []
    return sorted({int(round(x)) for x in np.linspace(0, n - 1, min(count, n))})


def png_bytes(image: np.ndarray, *, compression: int = 3) -> bytes:
    """An (H, W, 3) uint8 RGB picture as PNG bytes (``compression`` 0-9: zlib's level)."""
    ok, buf = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR),
                           [cv2.IMWRITE_PNG_COMPRESSION, compression])
    if not ok:
        raise FrameError("OpenCV could not encode a PNG picture")
    return buf.tobytes()


def write_png(path: str | Path, image: np.ndarray, *, compression: int = 3) -> Path:
    """Write an (H, W, 3) uint8 RGB picture (an overlay, a strip) to ``path`` as a PNG,
    atomically; returns the path."""
    return write_atomic(Path(path), png_bytes(image, compression=compression))
