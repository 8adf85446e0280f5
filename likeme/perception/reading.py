"""What a watch read: per object its states, its motion and how sure the reading is.

An object *moved* when its state changed or its centroid moved more than
``move_threshold`` [m]; the kind of motion (place / push) comes from every cue the frames
hold -- visible lift, a hidden carry under the hand, the path's continuity, arrival from
off the table -- as ``likeme.perception.motion`` explains; ``none`` when it did not move.

The states and motions are the domain's (``likeme.spec``; default the paper's): the motion
is the domain's first lifted motion when lifted, else its first slid one. An object that
is not seen at the end was last seen outside the table or within ``edge_margin`` [m] of
the table edge, or was last seen sliding towards the edge at a steady pace that would
take it over within EDGE_STEPS frames (a push off the table whose last moments the hand
hides), or vanished while a hand was in view and its place is empty at the end -> the
domain's outside state (it fell or was carried out of view; at the edge, it went over,
so its gap is no hidden carry); otherwise its last known
state is kept and ``seen_at_end`` is False (hidden: not a confident answer). Every object
gets a ``confidence`` in [0, 1]; it is ``uncertain`` (ask the person rather than act on
it) when the motion's confidence is below UNCERTAIN_BELOW, when it rests within
LINE_MARGIN of a line between states at the start or the end, or when it was not seen at
the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from likeme.perception.motion import read_motion
from likeme.perception.state import Detection
from likeme.perception.track import STEADY, Track
from likeme.spec import DomainSpec

__all__ = ["ObjectTrack", "Watch", "Eyes", "summarise", "NONE", "UNCERTAIN_BELOW",
           "LINE_MARGIN", "DOUBT_MOTION", "DOUBT_ON_LINE", "DOUBT_HIDDEN"]

UNCERTAIN_BELOW = 0.75  # a motion read with less confidence is flagged uncertain
LINE_MARGIN = 0.012    # [m] an object this near a line between states may be on either side
NONE = "none"          # the motion of an object that did not move
EDGE_STEPS = 3         # [frames] a slide this many more steps past the edge went over it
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
    (the DOUBT_* lines: why it is uncertain); cues: the motion's cues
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
class Eyes:
    """Per-frame memory of a watch: the hand points and the hand's tip of frames with a
    hand, the frames whose colours looked swapped, and occupied(xy) of the last frame."""

    hands: dict[int, np.ndarray] = field(default_factory=dict)
    tips: dict[int, tuple[float, float] | None] = field(default_factory=dict)
    swapped: int = 0
    occupied: Any = None   # occupied(xy) of the last usable frame


def summarise(t: Track, tracks: list[Track], used: list[int], eyes: Eyes,
               domain: DomainSpec, lift_threshold: float,
               move_threshold: float, min_lift_frames: int, edge_margin: float) -> ObjectTrack:
    """One tracked object's reading (see the module docstring); ``tracks``: all of them,
    ``used``: the usable frame indices."""
    order = sorted(t.seen)
    seen = [t.seen[i] for i in order]
    first, last = seen[0], seen[-1]
    seen_at_end = used[-1] in t.seen
    outside = domain.outside_state
    final = last.state
    rest = float(np.median([d.height for d in seen[:3]]))
    at_edge = last.state == outside \
        or float(domain.geometry.edge_distance(last.centroid)) < edge_margin \
        or (not seen_at_end and _heading_over(t.seen, order, used, domain, rest, lift_threshold))
    hand_after = any(i in eyes.hands for i in used if i > order[-1])
    carried_off = not seen_at_end and hand_after and not eyes.occupied(last.centroid)
    if not seen_at_end and (at_edge or carried_off) and outside is not None:
        final = outside   # (a domain without an outside region: its last state stays)
    populated = min(min(o.seen) for o in tracks)   # the first frame any object was seen
    arrived = order[0] > populated and any(i in eyes.hands for i in used if i <= order[0])
    initial = outside if arrived and outside is not None else first.state
    lifts = np.array([d.height - rest for d in seen])
    moved = arrived or final != first.state or _dist(first, last) > move_threshold
    read = read_motion(t.seen, used, eyes.hands, moved=moved, arrived=arrived,
                       at_edge=at_edge, lift_threshold=lift_threshold,
                       move_threshold=move_threshold, min_lift_frames=min_lift_frames,
                       tips=eyes.tips)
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


def _heading_over(seen: dict[int, Detection], order: list[int], used: list[int],
                  domain: DomainSpec, rest: float, lift_threshold: float) -> bool:
    """Last seen sliding (at table level) at a steady pace -- its last three sightings in
    consecutive frames, the last step within STEADY of the one before -- that EDGE_STEPS
    more such steps take past the table edge."""
    if len(order) < 3 or used.index(order[-1]) - used.index(order[-3]) != 2:
        return False
    a, b, c = (np.asarray(seen[i].centroid) for i in order[-3:])
    step, before = c - b, b - a
    if seen[order[-1]].height - rest > lift_threshold or \
            np.linalg.norm(step - before) > STEADY * np.linalg.norm(step):
        return False
    return bool(domain.geometry.edge_distance(tuple(c + EDGE_STEPS * step)) < 0)


def _motion(domain: DomainSpec, lifted: bool) -> str:
    """The domain's motion for a lifted (or slid) object; without one, the other."""
    return domain.motion(lifted=lifted) or domain.motion(lifted=not lifted) or NONE


def _near_line(xy: tuple[float, float], domain: DomainSpec) -> bool:
    """Some point within LINE_MARGIN of ``xy`` is in another state (eight points around
    it, classified in one call with ``xy`` itself, as a frame's detections are)."""
    x, y = xy
    ring = [(x, y)] + [(x + LINE_MARGIN * math.cos(a), y + LINE_MARGIN * math.sin(a))
                       for a in np.linspace(0, 2 * math.pi, 8, endpoint=False).tolist()]
    states = domain.state_index(np.array(ring))
    return bool(np.any(states[1:] != states[0]))


def _dist(a: Detection, b: Detection) -> float:
    return math.hypot(a.centroid[0] - b.centroid[0], a.centroid[1] - b.centroid[1])
