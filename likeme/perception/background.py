"""The depth background: the empty table, per pixel (paper III-B).

A pixel is foreground only when its depth reading is nearer than the background by more
than ``tolerance_mm`` (paper: 15 mm). Zero is "no reading", never "very near": a pixel
with no reading now is never foreground, and background holes are filled from their
nearest neighbours (the nearer one, so holes never create foreground); large holes stay
unknown and are never foreground.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field

import cv2
import numpy as np

from likeme.base.errors import FrameError
from likeme.perception.frames import Frame, validate_frame

__all__ = ["Background"]

MIN_DEPTH_MM = 200  # [mm] nearer readings are sensor junk, as no reading
FILL_ITERATIONS = 4  # background holes up to ~2*4 px wide are filled from neighbours


@dataclass(frozen=True, eq=False)
class Background:
    """depth_mm: (H, W) float32 background depth [mm], 0 = unknown.  tolerance_mm [mm]."""

    depth_mm: np.ndarray
    tolerance_mm: float = 15.0
    _cache: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_frames(cls, frames: Iterable[Frame], *, tolerance_mm: float = 15.0) -> Background:
        """The per-pixel median of the non-zero readings of one or more empty-table frames."""
        depths = []
        for i, frame in enumerate(frames):
            validate_frame(frame, None, f"background frame {i}")
            depths.append(frame.depth)
        if not depths:
            raise FrameError("background: no frames given")
        if any(d.shape != depths[0].shape for d in depths):
            raise FrameError("background: frames of different sizes")
        if not np.isfinite(tolerance_mm) or tolerance_mm < 0:
            raise FrameError(f"background: tolerance_mm must be >= 0, got {tolerance_mm}")
        if len(depths) == 1:
            bg = depths[0].astype(np.float32)
            bg[bg < MIN_DEPTH_MM] = 0
        else:
            stack = np.stack(depths).astype(np.float32)
            stack[stack < MIN_DEPTH_MM] = np.nan
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN pixels: no reading
                bg = np.nan_to_num(np.nanmedian(stack, axis=0), nan=0.0).astype(np.float32)
        if not np.any(bg > 0):
            raise FrameError("background: the empty-table depth has no readings at all")
        return cls(depth_mm=_fill_holes(bg), tolerance_mm=float(tolerance_mm))

    @property
    def shape(self) -> tuple[int, int]:
        return self.depth_mm.shape[0], self.depth_mm.shape[1]

    def threshold(self, step: int = 1) -> np.ndarray:
        """(H/step, W/step) uint16: a reading d is foreground iff 0 < d < threshold."""
        if step not in self._cache:
            bg = self.depth_mm[::step, ::step]
            thr = np.ceil(bg - self.tolerance_mm)
            thr[bg <= 0] = 0
            self._cache[step] = np.ascontiguousarray(np.clip(thr, 0, 65535).astype(np.uint16))
        return self._cache[step]

    def foreground(self, depth: np.ndarray, *, step: int = 1) -> np.ndarray:
        """(H/step, W/step) bool foreground mask of a uint16 depth image [mm]."""
        d = depth[::step, ::step]
        thr = self.threshold(step)
        if d.shape != thr.shape:
            raise FrameError(f"depth is {depth.shape[1]}x{depth.shape[0]} but the background is "
                             f"{self.shape[1]}x{self.shape[0]}")
        return (d < thr) & (d >= MIN_DEPTH_MM)


def _fill_holes(bg: np.ndarray) -> np.ndarray:
    big = np.float32(1e9)
    out = bg.copy()
    kernel = np.ones((3, 3), np.uint8)
    for _ in range(FILL_ITERATIONS):
        holes = out <= 0
        if not holes.any():
            break
        nearest = cv2.erode(np.where(holes, big, out), kernel)  # min of valid neighbours
        fill = holes & (nearest < big)
        out[fill] = nearest[fill]
    return out
