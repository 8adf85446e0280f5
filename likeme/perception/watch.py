"""A demonstration's frames -> per object: initial state, final state, place or push.

An object *moved* when its state changed or its centroid moved more than
``move_threshold`` [m]; the kind of motion (place / push) comes from every cue the frames
hold -- visible lift, a hidden carry under the hand, the path's continuity, arrival from
off the table -- as ``likeme.perception.motion`` explains; ``none`` when it did not move.

The states and motions are the domain's (``likeme.spec``; default the paper's): the motion
is the domain's first lifted motion when lifted, else its first slid one. An object that
is not seen at the end was last seen outside the table or within ``edge_margin`` [m] of
the table edge, or vanished while a hand was in view and its place is empty at the end ->
the domain's outside state (it fell or was carried out of view); otherwise its last known
state is kept and ``seen_at_end`` is False (hidden: not a confident answer). Every object
gets a ``confidence`` in [0, 1]; it is ``uncertain`` (ask the person rather than act on
it) when the motion's confidence is below UNCERTAIN_BELOW, when it rests within
LINE_MARGIN of a line between states at the start or the end, or when it was not seen at
the end. Before the hand arrives, a blob whose height profile dips between two peaks, or
that holds two coherent colours, is two touching objects (``merge.split_touching``); once
tracked, their priors keep them apart. A skin-coloured object (more than half of its
pixels in the skin band before the hand arrived) is kept out of the hand while it touches
it (segment ``keep``).

Warnings (``Watch.warnings``): no hand was seen in any frame (nothing was demonstrated,
or the skin model does not fit this camera), and colours that look channel-swapped (no
skin, but the arm crossing the table edge is skin-coloured with red and blue swapped: an
RGB image written as BGR). Frames that cannot be used (no depth readings, unreadable or
malformed files) are skipped and counted; a folder with no usable frame is an error.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from likeme.core.errors import FrameError
from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame
from likeme.perception.merge import split_merged, split_touching
from likeme.perception.motion import read_motion
from likeme.perception.recording import Recording
from likeme.perception.segment import Keep, Segmentation, segment, table_geometry
from likeme.perception.skin import SkinModel
from likeme.perception.state import Detection, describe_blob
from likeme.perception.track import Track, Tracker
from likeme.spec import DomainSpec, load_domain

__all__ = ["ObjectTrack", "Watch", "watch", "recording_background", "LIFT_THRESHOLD",
           "MOVE_THRESHOLD", "DOUBT_MOTION", "DOUBT_ON_LINE", "DOUBT_HIDDEN"]

LIFT_THRESHOLD = 0.03  # [m]
MOVE_THRESHOLD = 0.05  # [m]
EDGE_MARGIN = 0.08     # [m]
UNCERTAIN_BELOW = 0.75  # a motion read with less confidence is flagged uncertain
LINE_MARGIN = 0.012    # [m] an object this near a line between states may be on either side
SKIN_OBJECT = 0.5      # share of an object's pixels in the skin band that make it skin-like
KEEP_MARGIN = 0.012    # [m] a skin-like object's keep disc: half its length + this
KEEP_ABOVE = 0.015     # [m] ... and up to this above its resting top
NONE = "none"          # the motion of an object that did not move
SWAPPED_FRAMES = 2     # frames whose arm is skin only with red and blue swapped: a warning
OCCUPIED_PX = 2        # [grid px] half-window looked at for "something stands there"
OCCUPIED_Z = 0.03      # [m] height of the point looked at (an object's middle)
_ARM_PIXELS = 40       # [grid px] foreground past the table edge that can be an arm
#: Why a reading is uncertain: the motion was read with low confidence, the object rests
#: near a line between states (at the start or the end), it was not seen at the end.
DOUBT_MOTION, DOUBT_ON_LINE, DOUBT_HIDDEN = ("motion read with low confidence",
                                             "rests near a line between states",
                                             "not seen at the end")


@dataclass(frozen=True)
class ObjectTrack:
    """One object through a demonstration: states, motion (the domain's or NONE),
    first and last seen centroids (x, y) [m], max_lift [m] above its resting height,
    track: (frame index, (x, y) [m] or None) for every usable frame from its first, and
    seen_at_end: False when it was hidden in the last usable frame (final is then its
    last known state, or off the table if it was last seen at or beyond the table edge).
    confidence in [0, 1] and uncertain (see the module docstring), with its ``doubts``
    (DOUBTS' lines: why it is uncertain); cues: the motion's cues
    (``likeme.perception.motion``)."""

    id: int
    initial: str
    final: str
    motion: str
    centroid_start: tuple[float, float]
    centroid_end: tuple[float, float]
    max_lift: float
    track: tuple[tuple[int, tuple[float, float] | None], ...]
    seen_at_end: bool = True
    confidence: float = 1.0
    uncertain: bool = False
    cues: dict = field(default_factory=dict)
    doubts: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "initial": self.initial, "final": self.final,
                "motion": self.motion, "centroid_start": [round(c, 4) for c in self.centroid_start],
                "centroid_end": [round(c, 4) for c in self.centroid_end],
                "max_lift": round(self.max_lift, 4),
                "seen_at_end": self.seen_at_end, "confidence": round(self.confidence, 3),
                "uncertain": self.uncertain, "doubts": list(self.doubts),
                "cues": dict(self.cues)}


@dataclass(frozen=True)
class Watch:
    """objects: the tracked objects, by id. skipped: (frame index, reason) per skipped
    frame. hand_frames: usable frames with a hand in view. warnings: one line each."""

    objects: tuple[ObjectTrack, ...]
    frames_used: int
    frames_skipped: int
    skipped: tuple[tuple[int, str], ...] = ()
    hand_frames: int = 0
    warnings: tuple[str, ...] = ()

    @property
    def moved(self) -> tuple[ObjectTrack, ...]:
        return tuple(o for o in self.objects if o.motion != NONE)

    @property
    def uncertain(self) -> bool:
        """Some moved object's reading is uncertain (or nothing was seen to move)."""
        return not self.moved or any(o.uncertain for o in self.moved)

    def to_json(self) -> dict[str, Any]:
        return {"objects": [o.to_json() for o in self.objects],
                "frames_used": self.frames_used, "frames_skipped": self.frames_skipped,
                "hand_frames": self.hand_frames, "uncertain": self.uncertain,
                "warnings": list(self.warnings)}


@dataclass
class _Eyes:
    """Per-frame memory of a watch: the hand points of frames with a hand, and counts."""

    hands: dict[int, np.ndarray] = field(default_factory=dict)
    swapped: int = 0
    occupied: Any = None   # occupied(xy) of the last usable frame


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
    eyes = _Eyes()
    skipped: list[tuple[int, str]] = []
    for index, frame, problem in _frames(frames):
        if problem is None:
            try:
                _look(index, frame, camera, background, skin, step, tracker, eyes,
                      _where(frames, index), domain)
            except FrameError as exc:
                problem = str(exc)
        if problem is not None:
            skipped.append((index, problem))
    if not tracker.frames:
        if isinstance(frames, Recording) and not len(frames):
            raise FrameError(f"{frames.folder}: no frames (a recording needs 000000.color.png "
                             "+ 000000.depth.png and onwards)")
        first = skipped[0][1] if skipped else "no frames"
        raise FrameError(f"watch: no usable frame ({len(skipped)} skipped; first: {first})")
    objects = tuple(_summarise(t, tracker.objects, tracker.frames, eyes, domain, lift_threshold,
                               move_threshold, min_lift_frames, edge_margin)
                    for t in tracker.objects)
    return Watch(objects=objects, frames_used=len(tracker.frames),
                 frames_skipped=len(skipped), skipped=tuple(skipped),
                 hand_frames=len(eyes.hands), warnings=_warnings(eyes, len(tracker.frames)))


def _look(index: int, frame: Frame, camera: Camera, background: Background,
          skin: SkinModel, step: int, tracker: Tracker, eyes: _Eyes, where: str,
          domain: DomainSpec) -> None:
    """Segment one frame (keeping skin-like objects out of the hand), detect, track."""
    keep = [Keep(t.last.centroid, max(t.last.size) / 2 + KEEP_MARGIN,
                 t.tags["rest"] + KEEP_ABOVE)
            for t in tracker.objects if t.tags.get("skin")]
    seg = segment(frame, camera=camera, background=background, skin=skin, step=step,
                  keep=keep, where=where, table=domain.table)
    priors = tracker.previous()
    blobs = split_merged(seg.blobs, priors) if len(priors) >= 2 else seg.blobs
    if not eyes.hands and not seg.hand.any() and len(blobs) < camera.max_objects:
        blobs = sorted((p for b in blobs for p in split_touching(b, frame.color[b.v, b.u])),
                       key=lambda b: -len(b.u))
    blobs = blobs[:camera.max_objects]
    dets = [describe_blob(b, domain=domain, step=step) for b in blobs]
    eyes.occupied = _occupancy(seg, camera, step)
    tracker.update(index, dets, occupied=eyes.occupied)
    hand = bool(seg.hand.any())
    if hand:
        eyes.hands[index] = seg.hand_points.astype(np.float32)
    elif _looks_swapped(seg, frame, camera, skin, step):
        eyes.swapped += 1
    for t in tracker.tracks:
        if "skin" not in t.tags and index in t.seen:
            k = next(k for k, d in enumerate(dets) if d is t.seen[index])
            b = blobs[k]
            share = float(seg.skin[b.v // step, b.u // step].mean())
            t.tags["skin"] = share > SKIN_OBJECT and not hand
            t.tags["rest"] = t.seen[index].height


def _occupancy(seg: Segmentation, camera: Camera, step: int):
    """occupied(xy): foreground within OCCUPIED_PX grid pixels of table point xy's image."""
    def occupied(xy: tuple[float, float]) -> bool:
        uv = camera.table_to_pixels(np.array([[xy[0], xy[1], OCCUPIED_Z]]))[0]
        if not np.all(np.isfinite(uv)):
            return False
        c, r = int(uv[0]) // step, int(uv[1]) // step
        h, w = seg.foreground.shape
        r0, r1 = max(r - OCCUPIED_PX, 0), min(r + OCCUPIED_PX + 1, h)
        c0, c1 = max(c - OCCUPIED_PX, 0), min(c + OCCUPIED_PX + 1, w)
        return bool(r1 > r0 and c1 > c0 and seg.foreground[r0:r1, c0:c1].mean() > 0.5)
    return occupied


def _looks_swapped(seg: Segmentation, frame: Frame, camera: Camera, skin: SkinModel,
                   step: int) -> bool:
    """No hand, but foreground crossing the table edge that is skin once red and blue
    are swapped (an arm in a BGR image)."""
    outside = table_geometry(camera, step).outside.astype(bool)
    vs, us = np.nonzero(seg.foreground & outside)
    if len(vs) < _ARM_PIXELS:
        return False
    colors = frame.color[vs * step, us * step]
    return bool(skin.classify(colors[:, ::-1]).mean() > 0.5 > skin.classify(colors).mean())


def _warnings(eyes: _Eyes, used: int) -> tuple[str, ...]:
    out = []
    if not eyes.hands:
        out.append(f"no hand was seen in any of the {used} usable frames (was anything "
                   "demonstrated? does the skin model fit this camera?)")
    if eyes.swapped >= SWAPPED_FRAMES:
        out.append(f"colours look channel-swapped in {eyes.swapped} frames (no skin, but the "
                   "arm is skin-coloured with red and blue swapped: an RGB image written "
                   "as BGR?)")
    return tuple(out)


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


def _summarise(t: Track, tracks: list[Track], used: list[int], eyes: _Eyes,
               domain: DomainSpec, lift_threshold: float,
               move_threshold: float, min_lift_frames: int, edge_margin: float) -> ObjectTrack:
    order = sorted(t.seen)
    seen = [t.seen[i] for i in order]
    first, last = seen[0], seen[-1]
    seen_at_end = used[-1] in t.seen
    outside = domain.outside_state
    final = last.state
    at_edge = last.state == outside or domain.table.edge_distance(last.centroid) < edge_margin
    hand_after = any(i in eyes.hands for i in used if i > order[-1])
    carried_off = not seen_at_end and hand_after and not eyes.occupied(last.centroid)
    if not seen_at_end and (at_edge or carried_off):
        final = outside
    populated = min(min(o.seen) for o in tracks)   # the first frame any object was seen
    arrived = order[0] > populated and any(i in eyes.hands for i in used if i <= order[0])
    initial = outside if arrived else first.state
    rest = float(np.median([d.height for d in seen[:3]]))
    lifts = np.array([d.height - rest for d in seen])
    moved = arrived or final != first.state or _dist(first, last) > move_threshold
    read = read_motion(t.seen, used, eyes.hands, moved=moved, arrived=arrived,
                       at_edge=at_edge, lift_threshold=lift_threshold,
                       move_threshold=move_threshold, min_lift_frames=min_lift_frames)
    on_line = (not arrived and _near_line(first.centroid, domain)) or \
        (seen_at_end and _near_line(last.centroid, domain))
    doubts = tuple(why for why, doubt in ((DOUBT_MOTION, read.confidence < UNCERTAIN_BELOW),
                                          (DOUBT_ON_LINE, on_line),
                                          (DOUBT_HIDDEN, not seen_at_end)) if doubt)
    uncertain = bool(doubts)
    confidence = read.confidence * (0.5 if on_line or not seen_at_end else 1.0)
    track = tuple((i, t.seen[i].centroid if i in t.seen else None)
                  for i in used if i >= order[0])
    motion = NONE if read.lifted is None else _motion(domain, read.lifted)
    return ObjectTrack(id=t.id, initial=initial, final=final, motion=motion,
                       centroid_start=first.centroid, centroid_end=last.centroid,
                       max_lift=float(max(lifts.max(), 0.0)), seen_at_end=seen_at_end,
                       track=track, confidence=confidence, uncertain=uncertain,
                       cues=dict(read.cues), doubts=doubts)


def _motion(domain: DomainSpec, lifted: bool) -> str:
    """The domain's motion for a lifted (or slid) object; without one, the other."""
    return domain.motion(lifted=lifted) or domain.motion(lifted=not lifted) or NONE


def _near_line(xy: tuple[float, float], domain: DomainSpec) -> bool:
    """Some point within LINE_MARGIN of ``xy`` is in another state."""
    here = domain.state_of(xy)
    return any(domain.state_of((xy[0] + LINE_MARGIN * math.cos(a),
                                xy[1] + LINE_MARGIN * math.sin(a))) != here
               for a in np.linspace(0, 2 * math.pi, 8, endpoint=False))


def _dist(a: Detection, b: Detection) -> float:
    return math.hypot(a.centroid[0] - b.centroid[0], a.centroid[1] - b.centroid[1])
