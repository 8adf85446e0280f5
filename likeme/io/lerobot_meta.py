"""The LeRobot v3.0 dataset layout: paths, the ``meta/info.json`` schema, statistics, and
the episodes and tasks tables (as LeRobot 0.4+ writes and reads them)::

    meta/info.json                              codebase_version "v3.0", fps, features, paths
    meta/stats.json                             min / max / mean / std / count per feature
    meta/tasks.parquet                          task (the index) -> task_index
    meta/episodes/chunk-000/file-000.parquet    one row per episode: length, tasks, offsets
    data/chunk-000/file-000.parquet             one row per frame
    videos/<key>/chunk-000/file-000.mp4         the episodes' frames back to back
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["CODEBASE_VERSION", "DATA_PATH", "VIDEO_PATH", "EPISODES_PATH", "TASKS_PATH",
           "INFO_PATH", "STATS_PATH", "DEFAULT_FEATURES", "info_dict", "Stats",
           "CHUNKS_SIZE", "DATA_FILES_SIZE_IN_MB", "VIDEO_FILES_SIZE_IN_MB"]

CODEBASE_VERSION = "v3.0"
INFO_PATH, STATS_PATH, TASKS_PATH = "meta/info.json", "meta/stats.json", "meta/tasks.parquet"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
CHUNKS_SIZE = 1000           # LeRobot's defaults: files per chunk folder,
DATA_FILES_SIZE_IN_MB = 100  # largest data file [MB] and
VIDEO_FILES_SIZE_IN_MB = 200  # largest video file [MB] before a new one is started
DEFAULT_FEATURES: dict[str, dict[str, Any]] = {
    "timestamp": {"dtype": "float32", "shape": [1], "names": None},
    "frame_index": {"dtype": "int64", "shape": [1], "names": None},
    "episode_index": {"dtype": "int64", "shape": [1], "names": None},
    "index": {"dtype": "int64", "shape": [1], "names": None},
    "task_index": {"dtype": "int64", "shape": [1], "names": None},
}


def info_dict(*, fps: int, features: Mapping[str, dict[str, Any]], episodes: int, frames: int,
              tasks: int, video: bool, robot_type: str | None) -> dict[str, Any]:
    """``meta/info.json`` with exactly the keys of LeRobot's DatasetInfo."""
    return {"codebase_version": CODEBASE_VERSION, "fps": int(fps),
            "features": {**dict(features), **DEFAULT_FEATURES},
            "total_episodes": episodes, "total_frames": frames, "total_tasks": tasks,
            "chunks_size": CHUNKS_SIZE, "data_files_size_in_mb": DATA_FILES_SIZE_IN_MB,
            "video_files_size_in_mb": VIDEO_FILES_SIZE_IN_MB, "data_path": DATA_PATH,
            "video_path": VIDEO_PATH if video else None, "robot_type": robot_type,
            "splits": {"train": f"0:{episodes}"}}


STATS_FRAMES = 100   # images: statistics from at most this many frames an episode, and
STATS_SIDE = 150     # [px] strided to about this size, as LeRobot samples them


def _sample(images: np.ndarray) -> np.ndarray:
    """Evenly spaced frames and a pixel stride: (n, H, W, ...) -> a small sample."""
    n, h, w = images.shape[:3]
    step = max(1, -(-max(h, w) // STATS_SIDE))
    keep = np.unique(np.linspace(0, n - 1, min(n, STATS_FRAMES)).round().astype(int))
    return images[keep, ::step, ::step]


class Stats:
    """Running min / max / mean / std / count per feature, as ``meta/stats.json`` holds
    them: per element for vectors, per channel (shape (3, 1, 1), in [0, 1]) for images
    and over every pixel for depth maps (both from a sample: ``_sample``)."""

    def __init__(self) -> None:
        self._acc: dict[str, list[Any]] = {}

    def add(self, key: str, values: np.ndarray, *, image: bool = False) -> None:
        """``values``: (n, ...) samples; for an image, (n, H, W, 3) uint8."""
        values = np.asarray(values)
        if image:
            x = _sample(values).reshape(-1, 3).astype(np.float64) / 255.0  # (pixels, 3)
        elif values.ndim == 3:  # (n, H, W) depth maps: one statistic over the pixels
            x = _sample(values).reshape(-1, 1).astype(np.float64)
        else:
            x = values.astype(np.float64)
            x = x.reshape(x.shape[0], -1) if x.ndim > 1 else x.reshape(-1, 1)
        acc = self._acc.get(key)
        part = [x.min(0), x.max(0), x.sum(0), (x * x).sum(0), x.shape[0], image,
                values.shape[0] if image else x.shape[0]]
        if acc is None:
            self._acc[key] = part
            return
        acc[0], acc[1] = np.minimum(acc[0], part[0]), np.maximum(acc[1], part[1])
        acc[2], acc[3], acc[4], acc[6] = acc[2] + part[2], acc[3] + part[3], acc[4] + part[4], \
            acc[6] + part[6]

    def to_json(self) -> dict[str, dict[str, list[Any]]]:
        out = {}
        for key, (lo, hi, s, ss, n, image, count) in self._acc.items():
            mean = s / n
            std = np.sqrt(np.maximum(ss / n - mean * mean, 0.0))
            shape = (3, 1, 1) if image else (-1,)
            out[key] = {name: np.reshape(v, shape).tolist()
                        for name, v in (("min", lo), ("max", hi), ("mean", mean), ("std", std))}
            out[key]["count"] = [int(count)]
        return out
