"""Object identity across frames (paper III-B: the maximum number of objects is known and at
most one object appears or disappears per frame).

Each track keeps its *appearance at rest* (``Track.ref``): its last detection in a frame
where the hand was known and did not reach it -- before the hand arrived, or after it
left. A carried object keeps its colour, and comes back to the same resting height, so
the colour (``Detection.chroma``) of that clean view identifies the object when views
in the hand or merged with others are doubtful.

Distances are in the table plane plus the change of top height (HEIGHT_WEIGHT), so an
object carried over another keeps its identity while the two overlap. A track seen in
the previous frame is as near as the nearer of its last position and where its last
step would take it if its last two steps agree (``Track.ahead``: a hand carries at a
steady pace, so a carried object leaves a merged blob ahead, not beside, its last place;
an object at rest whose views jitter while something passes over it does not get
dragged along), plus CHROMA_WEIGHT
x the chroma distance from the track's appearance at rest (two objects of different
colours do not swap where they cross). Each frame, detections are matched to tracks in
three rounds:

1. centroid within ``gate`` [m] of the last position of a track seen in the previous
   frame, or within ``reappear`` [m] of a hidden track's last position or of its place
   at rest (it comes back where it vanished, or where it stood: the last glimpse of an
   object disappearing under an arm is partial, its centroid off); the most pairs, then
   the least total distance (closest pairs first swaps identities on near ties);
2. a detection left over goes to a confirmed track that was not matched and that can
   have gone elsewhere: its last position is now vacated (``occupied(xy)`` False: nothing
   stands there) or the hand reached it since it was last seen (``hand`` points within
   TOUCH_REACH of its rim in the table plane, at any height: a top grasp hides the object
   and lifts it in the same frame; without hand points every object counts as reached),
   and whose colour at rest is within CHROMA_GATE of the detection's (an object
   re-identified elsewhere has the colour it had; its colour is the one cue a merge or
   an occlusion does not move). Such a find is a glimpse until the object is seen again
   in the next frame; if it is not, the find is undone (a fragment of the hand that
   shows for one frame -- a palm edge-on, too dark for the skin band -- is not the
   object it happens to look like).
   An object the hand never came near whose place is still covered (under the arm or a
   sleeve) is hidden in place and cannot take a detection elsewhere. First the vacated
   ones (the object was carried away -- one hidden in place keeps its place), the most
   recently seen first, then the nearest (an object carried far while hidden keeps its
   identity; one carried over another does not take the other's): objects do not appear
   from nowhere while one is missing;
3. otherwise, if fewer than ``max_objects`` are known, the largest leftover detection
   starts a tentative track, confirmed after ``confirm_frames`` frames in a row (a hand
   fragment that flickers for a frame or two never becomes an object).

The objects of the first frame are confirmed at once (the scene before the hand enters);
``restart`` begins again from a later frame of that scene that shows more of them (two
touching objects seen as one in the first frame, apart in the next). The distances, their
constants and the matching rounds' assignment are ``likeme.perception.track_match``'s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from likeme.base.fast import assemble
from likeme.perception.merge import Prior
from likeme.perception.state import Detection
from likeme.perception.track_match import greedy, touches, touches_each

__all__ = ["Tracker", "Track", "STEADY"]

STEADY = 0.5         # a step within this share of its length of the step before is steady


@dataclass
class Track:
    """id; confirmed; seen: frame index -> Detection for the frames it was matched in;
    tags: what the caller remembers about the object (e.g. that it looks like skin);
    reached: the hand reached it since it was last seen; ref: its appearance at rest (see
    the module docstring)."""

    id: int
    confirmed: bool
    last: Detection
    streak: int = 1
    seen: dict[int, Detection] = field(default_factory=dict)
    tags: dict = field(default_factory=dict)
    reached: bool = True
    ref: Detection = field(init=False)   # the first detection until it rests (module doc)
    step: tuple[float, float] = (0.0, 0.0)

    before: tuple[float, float] = (0.0, 0.0)
    glimpse: tuple | None = None   # (frame, last, step, before) of a find elsewhere

    @property
    def ahead(self) -> tuple[float, float]:
        """Where it would be now if it went on as it went (its last step again, when that
        step was steady: within STEADY of the step before) [m]."""
        change = math.hypot(self.step[0] - self.before[0], self.step[1] - self.before[1])
        if change > STEADY * math.hypot(*self.step):
            return self.last.centroid
        return (self.last.centroid[0] + self.step[0], self.last.centroid[1] + self.step[1])

    def __post_init__(self) -> None:
        self.ref = self.last


class Tracker:
    """Feed ``update(index, detections)`` frame by frame; read ``objects`` at the end."""

    def __init__(self, *, max_objects: int = 3, gate: float = 0.2, reappear: float = 0.05,
                 confirm_frames: int = 3) -> None:
        self.max_objects = max_objects
        self.gate = gate
        self.reappear = reappear
        self.confirm_frames = confirm_frames
        self.tracks: list[Track] = []
        self.frames: list[int] = []
        self._next_id = 0

    @property
    def objects(self) -> list[Track]:
        """The confirmed tracks, by id."""
        return [t for t in self.tracks if t.confirmed]


    def priors(self) -> list[Prior]:
        """Every confirmed object as a ``likeme.perception.merge.Prior``: where it was last
        seen (where its last step takes it, if it was seen in the last frame), its colour
        and area at rest, whether it was seen in the last frame, its last top height."""
        last = self.frames[-1] if self.frames else None
        return [_prior(t.ahead if last in t.seen else t.last.centroid, t.ref.chroma,
                       t.ref.area_px, last in t.seen, t.last.height) for t in self.objects]

    def restart(self, index: int, detections: list[Detection]) -> None:
        """Begin again at frame ``index`` from these detections, all confirmed (a frame of
        the scene before the hand that shows more objects than the first; the frames
        before stay counted as used, their detections are forgotten)."""
        self.tracks, self._next_id = [], 0
        self.frames.append(index)
        for det in detections[:self.max_objects]:
            self._new(index, det, confirmed=True)

    def update(self, index: int, detections: list[Detection],
               occupied: Callable[[tuple[float, float]], bool] | None = None,
               hand: np.ndarray | None = None) -> None:
        """Match one frame's detections. occupied(xy): something stands at table point xy
        now (None: assume so). hand: the hand's table points (n, 3) [m] in this frame
        (empty: no hand; None: not known, every object counts as reached)."""
        first = not self.frames
        prev = self.frames[-1] if self.frames else None
        self.frames.append(index)
        if first:
            for det in detections[:self.max_objects]:
                self._new(index, det, confirmed=True)
                if hand is not None:
                    self.tracks[-1].reached = touches(hand, det)
            return
        free = list(range(len(detections)))
        matched: set[int] = set()
        for group in (self.objects, [t for t in self.tracks if not t.confirmed]):
            gates = [self.gate if prev in t.seen else self.reappear for t in group]
            for ti, di in greedy(group, detections, free, gates, prev=prev):
                self._hit(group[ti], index, detections[di])
                matched.add(id(group[ti]))
                free.remove(di)
        if hand is not None:
            objects = self.objects
            for t, near in zip(objects, touches_each(hand, [t.last for t in objects]),
                               strict=True):
                t.reached = near if id(t) in matched else (t.reached or near)
                if id(t) in matched and not near:
                    t.ref = t.last
        missing = [t for t in self.objects if id(t) not in matched]
        if occupied is not None:
            vacated = [t for t in missing if not occupied(t.last.centroid)]
            groups = [vacated, [t for t in missing if t not in vacated and t.reached]]
        else:
            groups = [[t for t in missing if t.reached]]
        for t in missing:
            if t.glimpse is not None:   # found elsewhere a frame ago, not seen since
                del t.seen[t.glimpse[0]]
                t.last, t.step, t.before = t.glimpse[1:]
            t.glimpse = None
        for group in groups:
            for ti, di in greedy(group, detections, free, [math.inf] * len(group),
                                  recent_first=True, same_colour=True, prev=prev):
                t = group[ti]
                t.glimpse = (index, t.last, t.step, t.before)
                self._hit(t, index, detections[di])
                matched.add(id(t))
                free.remove(di)
        for t in self.objects:
            if id(t) in matched and t.glimpse is not None and t.glimpse[0] != index:
                t.glimpse = None        # seen again: found
        self.tracks = [t for t in self.tracks if t.confirmed or id(t) in matched]
        for t in self.tracks:
            if id(t) not in matched:
                t.streak = 0
        if free and len(self.objects) < self.max_objects:
            di = max(free, key=lambda i: detections[i].area_px)
            if not any(not t.confirmed for t in self.tracks):
                self._new(index, detections[di], confirmed=self.confirm_frames <= 1)

    def _new(self, index: int, det: Detection, *, confirmed: bool) -> None:
        self.tracks.append(Track(id=-1, confirmed=confirmed, last=det, seen={index: det}))
        if confirmed:
            self._confirm(self.tracks[-1])

    def _hit(self, track: Track, index: int, det: Detection) -> None:
        prev = self.frames[-2] if len(self.frames) >= 2 else None
        track.before = track.step
        track.step = (det.centroid[0] - track.last.centroid[0],
                      det.centroid[1] - track.last.centroid[1]) if prev in track.seen \
            else (0.0, 0.0)
        track.last = det
        track.seen[index] = det
        track.streak += 1
        if not track.confirmed and track.streak >= self.confirm_frames:
            if len(self.objects) < self.max_objects:
                self._confirm(track)

    def _confirm(self, track: Track) -> None:
        track.confirmed = True
        track.id = self._next_id
        self._next_id += 1


def _prior(xy: tuple[float, float], chroma: tuple[float, float] | None, area_px: int,
           seen: bool, top: float) -> Prior:
    """``Prior(xy=xy, chroma=chroma, area_px=area_px, seen=seen, top=top)`` without the
    frozen dataclass's ``__init__`` (:func:`likeme.base.fast.assemble`)."""
    return assemble(Prior, xy=xy, chroma=chroma, area_px=area_px, seen=seen, top=top)
