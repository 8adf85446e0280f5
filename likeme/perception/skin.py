"""An HSV skin-colour model (paper III-B).

Hue on OpenCV's 0-180 scale, wrapping (hue 175 is 5 away from hue 0). The authors'
released code used hue 0 +- 20, S > 50, V > 50: ``SkinModel.default()``.
``SkinModel.fit(pixels)`` learns the band from sample skin pixels of your own camera.

Speed: the test is made once per model as a few boxes in 8-bit HSV (each run of band
hues, with S and V above their minima) and each pixel is checked with ``cv2.inRange``;
``tests/perception/test_segment_fast.py`` pins it against the per-channel test.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import Any

import cv2
import numpy as np

from likeme.base.errors import CameraError, DataError

__all__ = ["SkinModel"]

HUE_LEVELS = 256  # values an 8-bit hue channel can hold (OpenCV's RGB2HSV gives 0-179)
MAX_BOXES = 3     # hue runs up to which the test is a few cv2.inRange boxes (a band: 1-2)


@dataclass(frozen=True)
class SkinModel:
    """Skin iff circular |hue - hue_centre| <= hue_width, S > s_min and V > v_min.

    hue_centre, hue_width on OpenCV's 0-180 scale; s_min, v_min on 0-255.
    """

    hue_centre: float = 0.0
    hue_width: float = 20.0
    s_min: float = 50.0
    v_min: float = 50.0

    # per 8-bit hue, whether it is in the band (the same test as on every pixel), and the
    # test as boxes: tables of the model's own, not fields (so not in eq, repr or to_json),
    # made on first use
    @cached_property
    def _hue_ok(self) -> np.ndarray:
        return _hue_distance(np.arange(HUE_LEVELS, dtype=np.int16),
                             self.hue_centre) <= self.hue_width

    @cached_property
    def _boxes(self) -> list[tuple[tuple[int, int, int], tuple[int, int, int]]] | None:
        return _hsv_boxes(self._hue_ok, self.s_min, self.v_min)

    @classmethod
    def default(cls) -> SkinModel:
        """The authors' thresholds: hue 0 +- 20, S > 50, V > 50."""
        return cls()

    @classmethod
    def fit(cls, rgb_pixels: np.ndarray, *, coverage: float = 0.95) -> SkinModel:
        """Fit the band to sample skin pixels, (N, 3) uint8 RGB (any shape ending in 3):
        circular mean hue, a width covering ``coverage`` of the samples, and S, V minima
        just below the ``1 - coverage`` quantile."""
        px = np.asarray(rgb_pixels)
        if px.dtype != np.uint8 or px.ndim < 2 or px.shape[-1] != 3 or px.size < 30:
            raise DataError(f"SkinModel.fit: expected >= 10 uint8 RGB pixels (..., 3), got "
                            f"shape {px.shape} {px.dtype}")
        if not 0.5 <= coverage < 1.0:
            raise DataError(f"SkinModel.fit: coverage must be in [0.5, 1), got {coverage}")
        hsv = _hsv(px.reshape(-1, 3)).astype(float)
        ang = hsv[:, 0] * (np.pi / 90.0)
        centre = float(np.arctan2(np.sin(ang).mean(), np.cos(ang).mean()) * 90.0 / np.pi) % 180
        dist = _hue_distance(hsv[:, 0], centre)
        width = float(np.quantile(dist, coverage)) + 1.0
        low = 1.0 - coverage
        s_min = max(0.0, float(np.quantile(hsv[:, 1], low)) - 1.0)
        v_min = max(0.0, float(np.quantile(hsv[:, 2], low)) - 1.0)
        return cls(hue_centre=centre, hue_width=min(width, 90.0), s_min=s_min, v_min=v_min)

    def classify(self, rgb: np.ndarray) -> np.ndarray:
        """Boolean skin mask of the shape ``rgb.shape[:-1]``; rgb uint8 RGB (..., 3)."""
        px = np.asarray(rgb, dtype=np.uint8)
        if px.size == 0:
            return np.zeros(px.shape[:-1], bool)
        hsv = _hsv8(px.reshape(-1, 3))
        if self._boxes is not None:   # the same test as a few boxes in HSV (module doc)
            if not self._boxes:
                return np.zeros(px.shape[:-1], bool)
            hsv = hsv.reshape(1, -1, 3)   # (one row of 3-channel pixels, as OpenCV's)
            inside: np.ndarray = cv2.inRange(hsv, *self._boxes[0])   # (uint8 0/255)
            for low, high in self._boxes[1:]:
                inside |= cv2.inRange(hsv, low, high)
            return (inside != 0).reshape(px.shape[:-1])
        ok = self._hue_ok[hsv[:, 0]]
        ok &= hsv[:, 1] > self.s_min
        ok &= hsv[:, 2] > self.v_min
        return ok.reshape(px.shape[:-1])

    def to_json(self) -> dict[str, float]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: Mapping[str, Any], where: str = "skin") -> SkinModel:
        if not isinstance(data, Mapping):
            raise CameraError(f"{where}: the skin model must be a JSON object")
        unknown = sorted(set(data) - set(cls.__dataclass_fields__))
        if unknown:
            raise CameraError(f"{where}: unknown skin key(s) {', '.join(unknown)}; valid: "
                              f"{', '.join(cls.__dataclass_fields__)}")
        vals = {}
        for key, value in data.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not np.isfinite(value):
                raise CameraError(f"{where}: {key} must be a finite number, got {value!r}")
            vals[key] = float(value)
        return cls(**vals)

    @classmethod
    def for_camera(cls, extra: Mapping[str, Any]) -> SkinModel:
        """The model stored in camera.json under "skin", else the default."""
        return cls.from_json(extra["skin"], "camera.json skin") if "skin" in extra \
            else cls.default()


def _hsv_boxes(hue_ok: np.ndarray, s_min: float, v_min: float
               ) -> list[tuple[tuple[int, int, int], tuple[int, int, int]]] | None:
    """The skin test as boxes ((h, s, v) low, high, inclusive) of 8-bit HSV: one per run
    of hues in the band, S and V from the integer above their minima (S > 50.0 is
    S >= 51); None when it is not a few boxes (the per-channel test then runs)."""
    if not (np.isfinite(s_min) and np.isfinite(v_min)):
        return None
    s_low, v_low = max(math.floor(s_min) + 1, 0), max(math.floor(v_min) + 1, 0)
    if s_low > 255 or v_low > 255:
        return []
    edges = np.flatnonzero(np.diff(np.concatenate(([0], hue_ok.view(np.int8), [0]))))
    runs = edges.reshape(-1, 2) - [0, 1]   # (first, last) hue of each run
    if len(runs) > MAX_BOXES:
        return None
    return [((int(a), s_low, v_low), (int(b), 255, 255)) for a, b in runs]


def _hsv8(px: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 RGB (N > 0) -> (N, 3) uint8 HSV (H 0-180). The pixels go to OpenCV as
    one image row: as a column (one pixel a row) the conversion took 20x longer, with the
    same result (checked on all 2^24 colours)."""
    return cv2.cvtColor(np.ascontiguousarray(px).reshape(1, -1, 3),
                        cv2.COLOR_RGB2HSV).reshape(-1, 3)


def _hsv(px: np.ndarray) -> np.ndarray:
    """(N, 3) uint8 RGB -> (N, 3) int16 HSV (H 0-180)."""
    if len(px) == 0:
        return np.zeros((0, 3), np.int16)
    return _hsv8(px).astype(np.int16)


def _hue_distance(hue: np.ndarray, centre: float) -> np.ndarray:
    d = np.abs(hue - centre) % 180
    return np.minimum(d, 180 - d)
