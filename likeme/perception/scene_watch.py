"""A demonstration of several moves -> a scene: every object, its kind, and every move.

``watch_scene`` runs :func:`likeme.perception.watch.watch` over the recording, then
(given an :class:`~likeme.perception.appearance.AppearanceModel`) measures each object's
colour and size in the first frame it was seen -- before the hand reaches it -- and
guesses its kind with its probability. The moves are listed in the order they began:
the first frame where the object is more than ``move_threshold`` [m] from where it
started (or was not seen any more). ``to_scene`` is the scene file ``likeme infer
--scene`` reads; without an appearance model every kind is ``null`` and must be given.

``join_demonstrations`` concatenates the frames of successive one-object demonstrations
into one recording's frames (times made increasing), for a multi-move recording.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from likeme.base.errors import FrameError
from likeme.perception.appearance import AppearanceModel, KindGuess, appearance_features
from likeme.perception.background import Background
from likeme.perception.frames import Frame
from likeme.perception.merge import split_merged
from likeme.perception.recording import Recording
from likeme.perception.segment import Blob, segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import describe_blob
from likeme.perception.watch import MOVE_THRESHOLD, ObjectTrack, Watch, watch
from likeme.spec import DomainSpec, load_domain

__all__ = ["SceneWatch", "SeenObject", "watch_scene", "join_demonstrations",
           "object_features", "FRAME_GAP"]

#: Time between the last frame of one demonstration and the first of the next [s]
#: (one frame at 30 Hz: the recording looks continuous).
FRAME_GAP = 1.0 / 30.0
#: A blob whose centroid is farther than this from the object's is not that object [m]
#: (half an object's spacing on the paper's table).
MATCH_RADIUS = 0.08


@dataclass(frozen=True)
class SeenObject:
    """One object of the scene: ``name`` (``o<track id>``), its track, its kind guess
    (None without an appearance model) and its ``final`` state (the track's, or, with an
    appearance model, the end-frame object that looks like it: see ``watch_scene``).
    ``moved_at``: the frame its move began (None when it did not move)."""

    name: str
    track: ObjectTrack
    guess: KindGuess | None
    moved_at: int | None
    final: str | None = None
    still: bool = False

    @property
    def motion(self) -> str:
        """The track's motion, or "none" for an object re-identified where it started."""
        return "none" if self.still else self.track.motion

    @property
    def end(self) -> str:
        return self.track.final if self.final is None else self.final

    def to_json(self) -> dict[str, Any]:
        g = self.guess
        return {"name": self.name, "kind": None if g is None else g.kind,
                "initial": self.track.initial, "final": self.end,
                "motion": self.motion, "kind_p": None if g is None else round(g.p, 4),
                "ambiguous": None if g is None else g.ambiguous, "moved_at": self.moved_at}


@dataclass(frozen=True)
class SceneWatch:
    """objects: in track order; moves: the moved ones in the order their moves began."""

    objects: tuple[SeenObject, ...]
    watch: Watch

    @property
    def moves(self) -> tuple[SeenObject, ...]:
        moved = [o for o in self.objects if o.moved_at is not None and not o.still]
        return tuple(sorted(moved, key=lambda o: (o.moved_at, o.name)))

    @property
    def ambiguous(self) -> tuple[SeenObject, ...]:
        """Objects whose kind the camera could not tell apart (the loop asks)."""
        return tuple(o for o in self.objects if o.guess is not None and o.guess.ambiguous)

    def to_scene(self) -> dict[str, Any]:
        """The scene file's form (plus what watch saw: motion, kind_p, ambiguous, moved_at,
        and the moves' order)."""
        return self.watch.to_json() | {
            "objects": [o.track.to_json() | o.to_json() for o in self.objects],
            "moves": [o.name for o in self.moves]}


def watch_scene(recording: Recording, *, appearance: AppearanceModel | None = None,
                domain: DomainSpec | None = None, background: Background | None = None,
                move_threshold: float = MOVE_THRESHOLD, **options: Any) -> SceneWatch:
    """Watch a multi-move recording and name every object's kind (see the module)."""
    domain = load_domain(None) if domain is None else domain
    seen = watch(recording, domain=domain, background=background,
                 move_threshold=move_threshold, **options)
    if background is None:
        from likeme.perception.watch import recording_background  # noqa: PLC0415
        background = recording_background(recording)
    objects = []
    starts = []
    for t in seen.objects:
        guess, x = None, None
        if appearance is not None:
            x = _features(recording, t, background, domain,
                          [u.centroid_start for u in seen.objects])
            guess = None if x is None else appearance.guess(x)
        starts.append(x)
        objects.append(SeenObject(name=f"o{t.id}", track=t, guess=guess,
                                  moved_at=_moved_at(t, move_threshold)))
    known = [x for x in starts if x is not None]
    if appearance is not None and len(known) == len(starts):
        finals = _reidentify(recording, seen, known, appearance, background, domain)
        objects = [_with_end(o, f, c, move_threshold)
                   for o, (f, c) in zip(objects, finals, strict=True)]
    return SceneWatch(objects=tuple(objects), watch=seen)


def object_features(frame: Frame, *, recording_camera: Any, background: Background,
                    centroid: tuple[float, float] | None, domain: DomainSpec,
                    priors: Sequence[tuple[float, float]] = ()) -> np.ndarray:
    """``(6,)`` appearance features of the blob nearest ``centroid`` (None: the largest
    blob) in one frame; ``priors``: where all objects are, to split touching ones
    (``likeme.perception.merge``). FrameError when no blob is there."""
    best, best_d = None, math.inf
    for blob in _blobs(frame, recording_camera, background, domain, priors):
        det = describe_blob(blob, domain=domain)
        d = 0.0 if centroid is None else math.dist(det.centroid, centroid)
        if d < best_d:
            best, best_d = (blob, det), d
        if centroid is None:
            break
    if best is None or best_d > MATCH_RADIUS:
        raise FrameError(f"appearance: no object near {centroid} in the frame")
    return appearance_features(best[0], best[1], frame)


def join_demonstrations(parts: Sequence[Sequence[Frame]], *,
                        gap: float = FRAME_GAP) -> list[Frame]:
    """The frames of successive demonstrations as one recording: each part's times are
    shifted to start ``gap`` [s] after the previous part's last frame."""
    out: list[Frame] = []
    offset = 0.0
    for part in parts:
        if not part:
            continue
        start = float(part[0].time)
        base = offset if not out else out[-1].time + gap
        out += [replace(f, time=base + float(f.time) - start) for f in part]
        offset = out[-1].time
    return out


def _blobs(frame: Frame, camera: Any, background: Background, domain: DomainSpec,
           priors: Sequence[tuple[float, float]]) -> list[Blob]:
    seg = segment(frame, camera=camera, background=background,
                  skin=SkinModel.for_camera(camera.extra), table=domain.table)
    return list(split_merged(seg.blobs, priors) if len(priors) >= 2 else seg.blobs)


def _features(recording: Recording, t: ObjectTrack, background: Background,
              domain: DomainSpec, priors: Sequence[tuple[float, float]]) -> np.ndarray | None:
    first = next((i for i, c in t.track if c is not None), None)
    if first is None:
        return None
    try:
        return object_features(recording[first], recording_camera=recording.camera,
                               background=background, centroid=t.centroid_start,
                               domain=domain, priors=priors)
    except FrameError:
        return None


def _with_end(o: SeenObject, final: str | None, at: tuple[float, float] | None,
              move_threshold: float) -> SeenObject:
    if final is None:
        return o
    still = (final == o.track.initial and at is not None
             and math.dist(o.track.centroid_start, at) < move_threshold)
    return replace(o, final=final, still=still, moved_at=None if still else o.moved_at)


def _reidentify(recording: Recording, seen: Watch, starts: list[np.ndarray],
                appearance: AppearanceModel, background: Background,
                domain: DomainSpec) -> list[tuple[str | None, tuple[float, float] | None]]:
    """Each object's final state from the last frame: its objects matched to the first
    frame's by appearance (z-distance under the model's deviations) plus how far each
    lies from where the object's track ended (in ``MATCH_RADIUS``), cheapest pair first.
    The tracker can swap two objects whose paths cross while the hand hides one; their
    looks do not swap. An object with no match left the table (the outside state), or,
    without one, keeps its track's final state (None)."""
    last = max(i for t in seen.objects for i, _ in t.track)
    priors = [t.centroid_end for t in seen.objects if t.seen_at_end]
    try:
        frame = recording[last]
        blobs = _blobs(frame, recording.camera, background, domain, priors)
    except FrameError:
        return [(None, None)] * len(starts)
    ends = [(describe_blob(b, domain=domain), b) for b in blobs]
    feats = [appearance_features(b, d, frame) for d, b in ends]
    pairs = []
    scale = np.mean(appearance.stds_, axis=0)
    for i, (t, x) in enumerate(zip(seen.objects, starts, strict=True)):
        for j, (d, _) in enumerate(ends):
            z = float((((feats[j] - x) / scale) ** 2).sum())
            far = math.dist(d.centroid, t.centroid_end) / MATCH_RADIUS
            pairs.append((z + far * far, i, j))
    out: list[tuple[str | None, tuple[float, float] | None]] = [
        (domain.outside_state, None)] * len(starts)
    used_i: set[int] = set()
    used_j: set[int] = set()
    for _, i, j in sorted(pairs):
        if i not in used_i and j not in used_j:
            used_i.add(i)
            used_j.add(j)
            out[i] = (ends[j][0].state, ends[j][0].centroid)
    return out


def _moved_at(t: ObjectTrack, move_threshold: float) -> int | None:
    """The first frame it was seen away from its start; if never, the frame after which
    it was never seen again (carried out of view)."""
    if t.motion == "none":
        return None
    x0, y0 = t.centroid_start
    for i, c in t.track:
        if c is not None and math.hypot(c[0] - x0, c[1] - y0) > move_threshold:
            return i
    last_seen = max((j for j, (_, c) in enumerate(t.track) if c is not None), default=0)
    return t.track[min(last_seen + 1, len(t.track) - 1)][0]
