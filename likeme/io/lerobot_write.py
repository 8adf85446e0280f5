"""The LeRobot v3.0 writer: frames go to one data parquet file (a row group per episode)
and the colour frames to one MP4 file, back to back; the episodes, tasks, statistics and
info tables are written when the last episode is in. Memory holds one episode."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from likeme.base.errors import DataError
from likeme.base.files import write_atomic
from likeme.io.lerobot_meta import (
    DATA_PATH,
    EPISODES_PATH,
    INFO_PATH,
    STATS_PATH,
    TASKS_PATH,
    VIDEO_PATH,
    Stats,
    info_dict,
)
from likeme.perception.overlay import png_bytes

__all__ = ["DatasetWriter"]

_FIRST = {"chunk_index": 0, "file_index": 0}
_SCALAR = {"float32": pa.float32(), "int64": pa.int64(), "bool": pa.bool_(),
           "uint16": pa.uint16()}
_IMAGE = pa.struct([("bytes", pa.binary()), ("path", pa.string())])


def _column(values: list[Any], ft: dict[str, Any]) -> pa.Array:
    """One feature's values (one per frame) as the Arrow column LeRobot's Hugging Face
    features read: scalars, fixed-size lists (1-D), nested lists (2-D), image structs."""
    dtype, shape = ft["dtype"], ft["shape"]
    if dtype == "image":
        return pa.array([{"bytes": png_bytes(v), "path": None} for v in values], type=_IMAGE)
    t = _SCALAR[dtype]
    if shape == [1]:
        return pa.array(np.asarray(values).reshape(-1), type=t)
    flat = pa.array(np.asarray(values).reshape(-1), type=t)
    if len(shape) == 1:
        return pa.FixedSizeListArray.from_arrays(flat, shape[0])
    h, w = shape
    rows = pa.ListArray.from_arrays(pa.array(np.arange(0, len(flat) + 1, w, dtype=np.int32)),
                                    flat)
    return pa.ListArray.from_arrays(
        pa.array(np.arange(0, len(values) * h + 1, h, dtype=np.int32)), rows)


class DatasetWriter:
    """Add episodes, then ``finish``. ``features`` (without LeRobot's default ones) are set
    by the first source; later sources must match (``where`` names them in errors)."""

    def __init__(self, root: Path, *, video: bool) -> None:
        self.root, self.video = root, video
        self.feats: dict[str, dict[str, Any]] | None = None
        self.fps = 0
        self.tasks: dict[str, int] = {}
        self.episodes: list[dict[str, Any]] = []
        self.stats = Stats()
        self.frames = 0
        self._pq: pq.ParquetWriter | None = None
        self._mp4: Any = None
        self._video_key = ""

    def features(self, feats: dict[str, dict[str, Any]], *, fps: int, where: str = "") -> None:
        if self.feats is None:
            self.feats, self.fps = feats, fps
            self._video_key = next((k for k, f in feats.items() if f["dtype"] == "video"), "")
        elif (feats, fps) != (self.feats, self.fps):
            raise DataError(f"{where}: frames of another size or rate ({fps} frames/s) than the "
                            f"first source's ({self.fps} frames/s); a dataset has one of each")

    def _schema_columns(self, n: int, e: int, task_index: int) -> dict[str, pa.Array]:
        k = np.arange(n)
        return {"timestamp": pa.array((k / self.fps).astype(np.float32)),
                "frame_index": pa.array(k, type=pa.int64()),
                "episode_index": pa.array(np.full(n, e), type=pa.int64()),
                "index": pa.array(self.frames + k, type=pa.int64()),
                "task_index": pa.array(np.full(n, task_index), type=pa.int64())}

    def add(self, task: str, columns: dict[str, list[Any]],
            colors: list[np.ndarray] | None = None) -> None:
        """One episode: ``columns`` feature -> one value per frame; ``colors`` the colour
        frames (H, W, 3) uint8 when the dataset has a colour feature."""
        assert self.feats is not None, "features() first"
        e, n = len(self.episodes), len(next(iter(columns.values())))
        task_index = self.tasks.setdefault(task, len(self.tasks))
        cols = dict(columns)
        if colors is not None and not self.video:
            cols[next(k for k, f in self.feats.items() if f["dtype"] == "image")] = colors
        arrays = {key: _column(cols[key], ft) for key, ft in self.feats.items()
                  if ft["dtype"] != "video"}
        arrays.update(self._schema_columns(n, e, task_index))
        for key, values in cols.items():
            self._add_stats(key, values)
        for key in ("timestamp", "frame_index", "episode_index", "index", "task_index"):
            self.stats.add(key, arrays[key].to_numpy(zero_copy_only=False))
        table = pa.table(arrays)
        if self._pq is None:
            path = self.root / DATA_PATH.format(**_FIRST)
            path.parent.mkdir(parents=True)
            self._pq = pq.ParquetWriter(path, table.schema)
        self._pq.write_table(table)
        row = {"episode_index": e, "tasks": [task], "length": n, "data/chunk_index": 0,
               "data/file_index": 0, "dataset_from_index": self.frames,
               "dataset_to_index": self.frames + n, "meta/episodes/chunk_index": 0,
               "meta/episodes/file_index": 0}
        if self.video and colors is not None:
            row.update(self._add_video(colors))
        self.episodes.append(row)
        self.frames += n

    def _add_stats(self, key: str, values: list[Any]) -> None:
        ft = self.feats[key] if self.feats and key in self.feats else {"dtype": "image"}
        if ft["dtype"] in ("image", "video"):
            self.stats.add(key, np.stack(values), image=True)
        elif len(ft["shape"]) == 2:  # depth maps: statistics over the pixels
            self.stats.add(key, np.stack(values))
        else:
            self.stats.add(key, np.asarray(values, dtype=np.float64))

    def _add_video(self, colors: list[np.ndarray]) -> dict[str, Any]:
        from likeme.io.video import Mp4Writer

        key = self._video_key
        if self._mp4 is None:
            path = self.root / VIDEO_PATH.format(video_key=key, **_FIRST)
            path.parent.mkdir(parents=True)
            h, w = colors[0].shape[:2]
            self._mp4 = Mp4Writer(path, width=w, height=h, fps=self.fps)
        start = self._mp4.frames
        for c in colors:
            self._mp4.write(c)
        self._add_stats(key, colors)
        return {f"videos/{key}/chunk_index": 0, f"videos/{key}/file_index": 0,
                f"videos/{key}/from_timestamp": start / self.fps,
                f"videos/{key}/to_timestamp": self._mp4.frames / self.fps}

    def finish(self, *, robot_type: str | None) -> tuple[int, int, tuple[str, ...]]:
        """Close the data and video files, write the metadata; (episodes, frames, tasks)."""
        if not self.episodes or self._pq is None or self.feats is None:
            raise DataError("nothing to export: the sources hold no trials or frames")
        self._pq.close()
        feats = {k: dict(f) for k, f in self.feats.items()}
        if self._mp4 is not None:
            self._mp4.close()
            feats[self._video_key]["info"] = self._mp4.info()
        path = self.root / EPISODES_PATH.format(**_FIRST)
        path.parent.mkdir(parents=True)
        pq.write_table(pa.Table.from_pylist(self.episodes), path)
        self._write_tasks()
        write_atomic(self.root / STATS_PATH, json.dumps(self.stats.to_json(), indent=1))
        info = info_dict(fps=self.fps, features=feats, episodes=len(self.episodes),
                         frames=self.frames, tasks=len(self.tasks), video=self._mp4 is not None,
                         robot_type=robot_type)
        write_atomic(self.root / INFO_PATH, json.dumps(info, indent=4))
        return len(self.episodes), self.frames, tuple(self.tasks)

    def _write_tasks(self) -> None:
        """``meta/tasks.parquet`` as pandas writes a frame indexed by ``task``: LeRobot reads
        it with ``pandas.read_parquet`` and looks tasks up in the index."""
        names = list(self.tasks)
        table = pa.table({"task_index": pa.array([self.tasks[t] for t in names], pa.int64()),
                          "task": pa.array(names, pa.string())})
        pandas_meta = {"index_columns": ["task"], "column_indexes": [], "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
             "numpy_type": "int64", "metadata": None},
            {"name": "task", "field_name": "task", "pandas_type": "unicode",
             "numpy_type": "object", "metadata": None}],
            "creator": {"library": "pyarrow", "version": pa.__version__},
            "pandas_version": "2.0.0"}
        table = table.replace_schema_metadata({"pandas": json.dumps(pandas_meta)})
        pq.write_table(table, self.root / TASKS_PATH)
