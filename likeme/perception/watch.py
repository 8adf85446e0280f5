"""A demonstration's frames -> per object: initial state, final state, place or push.

An object *moved* when its state changed or its centroid moved more than
``move_threshold`` [m]; it was *placed* when it also rose more than ``lift_threshold`` [m]
above its resting height (its height in the first frames it was seen) in at least
``min_lift_frames`` frames, else *pushed*; ``none`` when it did not move.

The states and motions are the domain's (``likeme.spec``; default the paper's): the motion
is the domain's first lifted motion when lifted, else its first slid one. An object that
is not seen at the end was last seen outside the table or within ``edge_margin`` [m] of
the table edge -> the domain's outside state (it fell or was carried out of view);
otherwise its last known state is kept and ``seen_at_end`` is False (hidden: not a
confident answer).
Frames that cannot be used (no depth readings, unreadable or malformed files) are skipped
and counted; a folder with no usable frame at all is an error.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from likeme.core.errors import FrameError
from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame
from likeme.perception.recording import Recording
from likeme.perception.skin import SkinModel
from likeme.perception.state import Detection, detect
from likeme.perception.track import Track, Tracker
from likeme.spec import DomainSpec, load_domain

__all__ = ["ObjectTrack", "Watch", "watch", "recording_background", "LIFT_THRESHOLD",
           "MOVE_THRESHOLD"]

LIFT_THRESHOLD = 0.03  # [m]
MOVE_THRESHOLD = 0.05  # [m]
EDGE_MARGIN = 0.08     # [m]


@dataclass(frozen=True)
class ObjectTrack:
    """One object through a demonstration: states, motion (the domain's or "none"),
    first and last seen centroids (x, y) [m], max_lift [m] above its resting height,
    track: (frame index, (x, y) [m] or None) for every usable frame from its first, and
    seen_at_end: False when it was hidden in the last usable frame (final is then its
    last known state, or the outside state if it was last seen at or beyond the edge)."""

    id: int
    initial: str
    final: str
    motion: str
    centroid_start: tuple[float, float]
    centroid_end: tuple[float, float]
    max_lift: float
    track: tuple[tuple[int, tuple[float, float] | None], ...]
    seen_at_end: bool = True

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "initial": self.initial, "final": self.final,
                "motion": self.motion, "centroid_start": [round(c, 4) for c in self.centroid_start],
                "centroid_end": [round(c, 4) for c in self.centroid_end],
                "max_lift": round(self.max_lift, 4),
                "seen_at_end": self.seen_at_end}


@dataclass(frozen=True)
class Watch:
    """objects: the tracked objects, by id. skipped: (frame index, reason) per skipped frame."""

    objects: tuple[ObjectTrack, ...]
    frames_used: int
    frames_skipped: int
    skipped: tuple[tuple[int, str], ...] = ()

    @property
    def moved(self) -> tuple[ObjectTrack, ...]:
        return tuple(o for o in self.objects if o.motion != "none")

    def to_json(self) -> dict[str, Any]:
        return {"objects": [o.to_json() for o in self.objects],
                "frames_used": self.frames_used, "frames_skipped": self.frames_skipped}


def watch(frames: Iterable[Frame] | Recording, *, camera: Camera | None = None,
          background: Background | None = None, skin: SkinModel | None = None,
          lift_threshold: float = LIFT_THRESHOLD, move_threshold: float = MOVE_THRESHOLD,
          min_lift_frames: int = 2, edge_margin: float = EDGE_MARGIN, gate: float = 0.2,
          step: int = 2, domain: DomainSpec | None = None) -> Watch:
    """Watch a demonstration. With a Recording, camera and background default to its own.
    domain: whose states and motions to report (None: the paper's)."""
    if isinstance(frames, Recording):
        camera = camera or frames.camera
        background = background or recording_background(frames)
    if camera is None or background is None:
        raise FrameError("watch: camera and background are required for plain frame lists")
    skin = SkinModel.for_camera(camera.extra) if skin is None else skin
    domain = load_domain(None) if domain is None else domain
    tracker = Tracker(max_objects=camera.max_objects, gate=gate)
    skipped: list[tuple[int, str]] = []
    for index, frame, problem in _frames(frames):
        if problem is None:
            try:
                dets = detect(frame, camera=camera, background=background, skin=skin,
                              step=step, priors=tracker.previous(), where=_where(frames, index),
                              domain=domain)
            except FrameError as exc:
                problem = str(exc)
        if problem is not None:
            skipped.append((index, problem))
            continue
        tracker.update(index, dets)
    if not tracker.frames:
        if isinstance(frames, Recording) and not len(frames):
            raise FrameError(f"{frames.folder}: no frames (a recording needs 000000.color.png "
                             "+ 000000.depth.png and onwards)")
        first = skipped[0][1] if skipped else "no frames"
        raise FrameError(f"watch: no usable frame ({len(skipped)} skipped; first: {first})")
    objects = tuple(_summarise(t, tracker.frames, domain, lift_threshold,
                               move_threshold, min_lift_frames, edge_margin)
                    for t in tracker.objects)
    return Watch(objects=objects, frames_used=len(tracker.frames),
                 frames_skipped=len(skipped), skipped=tuple(skipped))


def recording_background(recording: Recording, *, tolerance_mm: float = 15.0) -> Background:
    """The recording's background (its empty table), its problems named by its file."""
    try:
        return Background.from_frames([recording.background], tolerance_mm=tolerance_mm)
    except FrameError as exc:
        where = recording.folder / "background.depth.png"
        raise FrameError(f"{where}: {str(exc).removeprefix('background: ')}") from None


def _frames(frames: Iterable[Frame] | Recording):
    if isinstance(frames, Recording):
        for i in range(len(frames)):
            try:
                yield i, frames[i], None
            except FrameError as exc:
                yield i, None, str(exc)
    else:
        for i, frame in enumerate(frames):
            yield i, frame, None


def _where(frames: Any, index: int) -> str:
    if isinstance(frames, Recording):
        return str(frames.paths[index][1])
    return f"frame {index}"


def _summarise(t: Track, used: list[int], domain: DomainSpec, lift_threshold: float,
               move_threshold: float, min_lift_frames: int, edge_margin: float) -> ObjectTrack:
    seen = [t.seen[i] for i in sorted(t.seen)]
    first, last = seen[0], seen[-1]
    seen_at_end = used[-1] in t.seen
    final = last.state
    outside = domain.outside_state
    if not seen_at_end and (last.state == outside
                            or domain.table.edge_distance(last.centroid) < edge_margin):
        final = outside
    rest = float(np.median([d.height for d in seen[:3]]))
    lifts = np.array([d.height - rest for d in seen])
    lifted = int(np.count_nonzero(lifts > lift_threshold)) >= min_lift_frames
    moved = final != first.state or _dist(first, last) > move_threshold
    motion = _motion(domain, lifted) if moved else "none"
    track = tuple((i, t.seen[i].centroid if i in t.seen else None)
                  for i in used if i >= min(t.seen))
    return ObjectTrack(id=t.id, initial=first.state, final=final, motion=motion,
                       centroid_start=first.centroid, centroid_end=last.centroid,
                       max_lift=float(max(lifts.max(), 0.0)), seen_at_end=seen_at_end,
                       track=track)


def _motion(domain: DomainSpec, lifted: bool) -> str:
    """The domain's motion for a lifted (or slid) object; without one, the other."""
    return domain.motion(lifted=lifted) or domain.motion(lifted=not lifted) or "none"


def _dist(a: Detection, b: Detection) -> float:
    return math.hypot(a.centroid[0] - b.centroid[0], a.centroid[1] - b.centroid[1])
