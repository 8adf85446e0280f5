"""What the robot saw in a demonstration: a scripted one on a robot that is also a
Demonstrator (:func:`watch_demonstration`), or a recorded, unscripted one in a frame
folder (:func:`watch_recording`).

What perception doubts travels with it: ``Seen.uncertain`` and its ``doubts`` (the moved
object's, from ``likeme watch``: a motion read with low confidence, an object resting near
a line between states, one not seen at the end; or nothing seen to move). Every loop that
imitates a watched demonstration then asks the person (reason ``perception-uncertain``,
``likeme.core.decisions.act_or_ask``) rather than act on a reading it does not trust. After a
scripted demonstration the robot looks at the table itself, which settles where the object
ended: "not seen at the end" is then no longer a doubt."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from likeme.base.errors import FrameError
from likeme.loops.trial import OBJECT, DemonstratingRobot, perceive_state, start_scene
from likeme.perception import Background, Recording, load_recording, watch
from likeme.perception.frames import Camera, Frame
from likeme.perception.overlay import strip as overlay_strip
from likeme.perception.overlay import write_png
from likeme.perception.reading import DOUBT_HIDDEN, ObjectTrack, Watch

__all__ = ["Seen", "watch_demonstration", "watch_recording", "write_strip", "NOTHING_MOVED",
           "NOTHING_SEEN"]

#: The motion of a track perception saw stay put.
STILL = "none"
#: Doubts of a demonstration as a whole: no object was seen at all, or none seen to move.
NOTHING_SEEN, NOTHING_MOVED = "no object seen", "nothing seen to move"
#: A demonstration's strip in a report: this many frames, each at most this wide [px]
#: (0.3 of the 640x480 simulator's; a smaller camera's frames are kept at full size), at
#: zlib level 6 (about 75 kB and 0.1 s of CPU a strip from the simulator, so a report of
#: 24 demonstrations gains ~1.9 MB; level 9 saves 5 % of the bytes for 20x the encoding).
STRIP_FRAMES, STRIP_TILE_WIDTH, STRIP_COMPRESSION = 4, 192, 6


@dataclass(frozen=True)
class Seen:
    """What the robot saw: the moved object's initial and final states and motion (a
    demonstration motion, or ``none``: nothing moved), and how many frames perception
    used / skipped as unusable; ``confidence`` in [0, 1] of the object's reading (watch's),
    ``doubts`` why it is not trusted (see the module), ``uncertain`` whether there is any:
    then the robot asks the person rather than act on it."""

    initial: str
    final: str
    motion: str
    frames_used: int
    frames_skipped: int
    confidence: float = 1.0
    doubts: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "doubts", tuple(self.doubts))  # e.g. a list from JSON

    @property
    def uncertain(self) -> bool:
        return bool(self.doubts)


def _moved(seen: Watch, *, outside: str | None, after: str | None) -> Seen:
    tracks = sorted(seen.objects, key=lambda t: t.motion == STILL)  # moved objects first
    if not tracks:
        if outside is None:
            raise FrameError("watch: perception saw no object in the demonstration")
        return Seen(outside, after or outside, STILL, seen.frames_used, seen.frames_skipped,
                    0.0, (NOTHING_SEEN,))
    track = tracks[0]
    return Seen(track.initial, track.final if after is None else after, track.motion,
                seen.frames_used, seen.frames_skipped, track.confidence,
                _doubts(track, looked=after is not None))


def _doubts(track: ObjectTrack, *, looked: bool) -> tuple[str, ...]:
    """The track's doubts; ``looked``: the robot saw the table itself afterwards, so where
    the object ended is known even when the frames lost it."""
    doubts = tuple(d for d in track.doubts if not (looked and d == DOUBT_HIDDEN))
    return doubts + ((NOTHING_MOVED,) if track.motion == STILL else ())


def watch_demonstration(robot: DemonstratingRobot, *, kind: str, initial: str, final: str,
                        motion: str, seed: int, strip: str | Path | None = None) -> Seen:
    """Set up one object of ``kind`` in ``initial``; the human moves it to ``final`` by
    ``motion``; the robot watches the frames. ``robot`` is a Robot and a Demonstrator.
    ``strip``: also write there what the robot saw (:func:`write_strip`).

    The final state is what the robot sees when it looks at the table after the human
    has gone (as it does after its own actions): an object that fell out of view during
    the demonstration, which the frames alone leave where it was last seen, is then in
    the domain's state outside the table."""
    background = start_scene(robot, kind, initial, seed=seed)
    frames = robot.demonstrate(OBJECT, motion=motion, target=final)
    seen = watch(frames, camera=robot.camera, background=background, domain=robot.domain)
    if strip is not None:
        write_strip(strip, frames, seen, camera=robot.camera, background=background,
                    domain=robot.domain)
    after = perceive_state(robot, background)
    return _moved(seen, outside=robot.domain.outside_state, after=after)


def watch_recording(recording: str | Path | Recording, *, domain: Any = None) -> Seen:
    """What a recorded demonstration (a frame folder, see ``likeme watch``) shows: the
    object that moved, from its first to its last state. ``domain``: the DomainSpec the
    states are in (default the paper's)."""
    from likeme.spec import DomainSpec, load_domain

    spec = domain if isinstance(domain, DomainSpec) else load_domain(domain)
    rec = recording if isinstance(recording, Recording) else load_recording(recording)
    seen = watch(rec, background=Background.from_frames([rec.background]), domain=spec)
    return _moved(seen, outside=spec.outside_state, after=None)


def write_strip(path: str | Path, frames: Sequence[Frame], seen: Watch, *, camera: Camera,
                background: Background, domain: Any) -> Path:
    """Write what the robot saw of a demonstration as a PNG at ``path``: the strip of
    ``likeme watch --overlay`` (STRIP_FRAMES overlay frames under what ``seen`` read), each
    frame at most STRIP_TILE_WIDTH wide."""
    scale = min(1.0, STRIP_TILE_WIDTH / frames[0].color.shape[1])
    return write_png(path, overlay_strip(frames, seen, camera=camera, background=background,
                                         domain=domain, count=STRIP_FRAMES, scale=scale),
                     compression=STRIP_COMPRESSION)
