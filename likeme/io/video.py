"""Encoding colour frames as an MP4 file with PyAV (FFmpeg's libraries, shipped in the
``av`` wheel): H.264 (libx264), yuv420p, a key frame every ``GOP`` frames so that a reader
seeks to any timestamp quickly, as LeRobot's own encoder does."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.base.extras import require

__all__ = ["Mp4Writer", "CODEC", "PIX_FMT", "GOP", "CRF"]

CODEC = "libx264"
CODEC_NAME = "h264"   # how FFmpeg (and LeRobot's info.json) name the stream's codec
PIX_FMT = "yuv420p"   # the pixel format every player and decoder reads
GOP = 2               # frames between key frames: LeRobot's choice for random access
CRF = 18              # x264 constant quality: visually lossless (0 = lossless, 23 = default)


class Mp4Writer:
    """Append (H, W, 3) uint8 RGB frames at ``fps``; frame ``k`` is at ``k / fps`` [s]."""

    def __init__(self, path: str | Path, *, width: int, height: int, fps: int) -> None:
        av = require("av", extra="lerobot", what="writing video")
        if width % 2 or height % 2:
            raise DataError(f"{path}: {PIX_FMT} video needs an even width and height, got "
                            f"{width}x{height}; use --images to store PNG frames instead")
        self.path = Path(path)
        self._av = av
        self._box = av.open(str(self.path), mode="w")
        self._stream = self._box.add_stream(CODEC, rate=Fraction(fps))
        self._stream.width, self._stream.height = width, height
        self._stream.pix_fmt = PIX_FMT
        self._stream.time_base = Fraction(1, fps)
        self._stream.options = {"crf": str(CRF), "g": str(GOP), "bf": "0"}
        self.fps = int(fps)
        self.frames = 0

    def write(self, rgb: np.ndarray) -> None:
        frame = self._av.VideoFrame.from_ndarray(np.ascontiguousarray(rgb), format="rgb24")
        frame.pts = self.frames
        self._box.mux(self._stream.encode(frame))
        self.frames += 1

    def close(self) -> None:
        self._box.mux(self._stream.encode(None))
        self._box.close()

    def __enter__(self) -> Mp4Writer:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if kind is None:
            self.close()
        else:
            self._box.close()

    def info(self) -> dict[str, Any]:
        """The ``info`` block LeRobot keeps for a video feature."""
        s = self._stream
        return {"video.height": s.height, "video.width": s.width, "video.codec": CODEC_NAME,
                "video.pix_fmt": PIX_FMT, "video.is_depth_map": False,
                "video.fps": self.fps, "video.channels": 3,
                "has_audio": False}
