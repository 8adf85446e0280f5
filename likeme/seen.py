"""What the robot saw in a demonstration: a scripted one on a robot that is also a
Demonstrator (:func:`watch_demonstration`), or a recorded, unscripted one in a frame
folder (:func:`watch_recording`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from likeme.core.errors import FrameError
from likeme.explore import OBJECT, perceive_state, start_scene
from likeme.perception import Background, Recording, load_recording, watch
from likeme.perception.watch import Watch

__all__ = ["Seen", "watch_demonstration", "watch_recording"]

#: The motion of a track perception saw stay put.
STILL = "none"


@dataclass(frozen=True)
class Seen:
    """What the robot saw: the moved object's initial and final states and motion (a
    demonstration motion, or ``none``: nothing moved), and how many frames perception
    used / skipped as unusable."""

    initial: str
    final: str
    motion: str
    frames_used: int
    frames_skipped: int


def _moved(seen: Watch, *, outside: str | None, after: str | None) -> Seen:
    tracks = sorted(seen.objects, key=lambda t: t.motion == STILL)  # moved objects first
    if not tracks:
        if outside is None:
            raise FrameError("watch: perception saw no object in the demonstration")
        return Seen(outside, after or outside, STILL, seen.frames_used, seen.frames_skipped)
    track = tracks[0]
    return Seen(track.initial, track.final if after is None else after, track.motion,
                seen.frames_used, seen.frames_skipped)


def watch_demonstration(robot: Any, *, kind: str, initial: str, final: str, motion: str,
                        seed: int) -> Seen:
    """Set up one object of ``kind`` in ``initial``; the human moves it to ``final`` by
    ``motion``; the robot watches the frames. ``robot`` is a Robot and a Demonstrator.

    The final state is what the robot sees when it looks at the table after the human
    has gone (as it does after its own actions): an object that fell out of view during
    the demonstration, which the frames alone leave where it was last seen, is then in
    the domain's state outside the table."""
    background = start_scene(robot, kind, initial, seed=seed)
    frames = robot.demonstrate(OBJECT, motion=motion, target=final)
    seen = watch(frames, camera=robot.camera, background=background, domain=robot.domain)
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
