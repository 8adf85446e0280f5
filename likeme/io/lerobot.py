"""Exploration trials and recorded demonstrations as a LeRobot v3.0 dataset (layout in
likeme.io.lerobot_meta), written with pyarrow (and PyAV for video).

- A log (``.jsonl``): every trial is a 2-frame episode, fps 1. ``observation.state``
  (n_kinds + n_states,) float32 one-hot kind and state, before and after; ``action``
  (n_actions,) float32 one-hot in the first frame, zeros in the last; ``next.done``.
- A recorded-frame folder: one episode, its frames at the recording's rate.
  ``observation.images.color`` (H, W, 3) as H.264 video (or PNG images with
  ``video=False``), ``observation.depth`` (H, W) uint16 [mm], ``observation.time`` [s].

The task of an episode is its goal: the first goal (in domain order) whose target is the
final state (the trial's next state; for a recording, what perception saw the moved
object end in), else the final state's name. Logs and recordings have different
features, so one dataset holds one or the other.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.extras import require
from likeme.core import DataError, Domain, read_experiences
from likeme.io.folders import atomic_folder
from likeme.perception import Background, load_recording, watch

__all__ = ["export_lerobot", "LeRobotExport", "COLOR_KEY", "DEPTH_KEY"]

COLOR_KEY, DEPTH_KEY, TIME_KEY = "observation.images.color", "observation.depth", "observation.time"
TRIAL_FPS = 1  # [frames/s] a trial is two snapshots, before and after the action


@dataclass(frozen=True)
class LeRobotExport:
    """What was written: ``folder``, ``episodes``, ``frames``, ``tasks`` (in task order)."""

    folder: Path
    episodes: int
    frames: int
    tasks: tuple[str, ...]


@dataclass
class _Episode:
    task: str
    columns: dict[str, list[Any]]  # feature -> one value per frame
    colors: list[np.ndarray] | None = None


def _task(domain: Domain, final: str) -> str:
    return next((g for g, s in domain.goals.items() if s == final), final)


def _trials(path: Path, domain: Domain) -> Iterator[_Episode]:
    eye_k, eye_s = np.eye(len(domain.kinds)), np.eye(len(domain.states))
    eye_a = np.eye(len(domain.actions))
    for e in read_experiences(path, domain):
        k = eye_k[domain.index("kind", e.kind)]
        before = np.concatenate([k, eye_s[domain.index("state", e.state)]])
        after = np.concatenate([k, eye_s[domain.index("state", e.next_state)]])
        yield _Episode(_task(domain, e.next_state), {
            "observation.state": [before, after],
            "action": [eye_a[domain.index("action", e.action)], np.zeros(len(domain.actions))],
            "next.done": [False, True]})


def _recording_fps(rec: Any) -> int:
    if len(rec.times) < 2:
        return int(rec.camera.extra.get("fps", 30))
    return max(1, int(round(1.0 / float(np.median(np.diff(rec.times))))))


def _recording(rec: Any, folder: Path, domain: Domain) -> _Episode:
    seen = watch(rec, background=Background.from_frames([rec.background]))
    moved = [o for o in seen.objects if o.motion != "none"] or list(seen.objects)
    if not moved:
        raise DataError(f"{folder}: perception sees no object, so the demonstration has no goal")
    final = moved[0].final
    colors, depths = [], []
    for frame in rec:
        colors.append(frame.color)
        depths.append(frame.depth)
    return _Episode(_task(domain, final), {DEPTH_KEY: depths, TIME_KEY: list(rec.times)}, colors)


def _sources(paths: Sequence[str | Path], domain: Domain) -> tuple[str, list[Path]]:
    kinds = set()
    out = []
    for p in map(Path, paths):
        if p.is_dir():
            kinds.add("recordings")
        elif p.suffix.lower() == ".jsonl" and p.is_file():
            kinds.add("logs")
        else:
            raise DataError(f"{p}: not a .jsonl exploration log nor a recorded-frame folder")
        out.append(p)
    if len(kinds) != 1:
        raise DataError("give exploration logs or recorded-frame folders, not both: their "
                        "features differ (export each to its own dataset)")
    return kinds.pop(), out


def export_lerobot(paths: Sequence[str | Path], out: str | Path, *, domain: Domain | None = None,
                   video: bool = True, robot_type: str | None = "likeme") -> LeRobotExport:
    """Write ``paths`` (logs, or recording folders) as a LeRobot v3.0 dataset in the new
    folder ``out`` (built under a temporary name, then renamed)."""
    require("pyarrow", extra="lerobot", what="likeme export-lerobot")
    from likeme.io.lerobot_write import DatasetWriter

    domain = domain or Domain.default()
    kind, sources = _sources(paths, domain)
    with atomic_folder(out, what="dataset") as tmp:
        writer = DatasetWriter(tmp, video=video and kind == "recordings")
        if kind == "logs":
            writer.features(_trial_features(domain), fps=TRIAL_FPS)
            for p in sources:
                for ep in _trials(p, domain):
                    writer.add(ep.task, ep.columns)
        else:
            for p in sources:
                rec = load_recording(p)
                ep = _recording(rec, p, domain)
                writer.features(_recording_features(rec.camera, video), fps=_recording_fps(rec),
                                where=str(p))
                writer.add(ep.task, ep.columns, colors=ep.colors)
        result = writer.finish(robot_type=robot_type)
    return LeRobotExport(Path(out), *result)


def _trial_features(d: Domain) -> dict[str, dict[str, Any]]:
    return {"observation.state": {"dtype": "float32", "shape": [len(d.kinds) + len(d.states)],
                                  "names": [*(f"kind.{k}" for k in d.kinds),
                                            *(f"state.{s}" for s in d.states)]},
            "action": {"dtype": "float32", "shape": [len(d.actions)], "names": list(d.actions)},
            "next.done": {"dtype": "bool", "shape": [1], "names": None}}


def _recording_features(camera: Any, video: bool) -> dict[str, dict[str, Any]]:
    h, w = camera.height, camera.width
    return {COLOR_KEY: {"dtype": "video" if video else "image", "shape": [h, w, 3],
                        "names": ["height", "width", "channels"]},
            DEPTH_KEY: {"dtype": "uint16", "shape": [h, w], "names": ["height", "width"]},
            TIME_KEY: {"dtype": "float32", "shape": [1], "names": None}}

