"""Frames held in memory as a ``Recording``: what perception's ``watch_scene`` reads, for
frames the experiment's robot has just produced (no frame folder written to disk)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from likeme.perception.frames import Camera, Frame
from likeme.perception.recording import Recording

__all__ = ["FrameList"]


class FrameList(Recording):
    """``frames`` seen by ``camera``, with the empty table ``background``."""

    def __init__(self, camera: Camera, background: Frame, frames: Sequence[Frame]) -> None:
        names = [(Path(f"frame {i}"), Path(f"frame {i}")) for i in range(len(frames))]
        super().__init__(Path("(in memory)"), camera, background, names,
                         [float(f.time) for f in frames])
        self._frames = list(frames)

    def __getitem__(self, i):
        return self._frames[i]  # an index or a slice
