"""Imitating a place: the loop ``likeme imitate`` runs when the model file has a continuous
model (``likeme.continuous``).

The demonstration gives positions, not only states: where the camera saw the moved object
start and end, from a recorded demonstration (:func:`seen_recording`: the moved track's
first and last centroids, ``likeme watch``) or from a scripted human on a robot that is also
a Demonstrator (:func:`seen_scripted`: the robot looks at the table before and after). The
robot then looks at its own object (laid out in ``robot_from``, seeded), infers the goal
point and the action and parameters of highest predicted success from where its object
is (``likeme.continuous.decide_place``), and acts (``act_with``) or asks; asked, the human
puts the object at the point the robot aims for (``demonstrate_at`` when the human can,
else into that point's state). A demonstration perception doubts is asked for at once.

Success: the object ends within the tolerance of where the human put it (by the robot's
ground truth when it has the ``position`` hook, else by its camera), as in the experiment
``likeme reproduce --continuous``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError, FrameError
from likeme.continuous import GOAL_TOLERANCE, ContinuousModel, decide_place
from likeme.core.decisions.act_or_ask import PERCEPTION_UNCERTAIN, REASONS
from likeme.loops.param_trials import _look
from likeme.loops.seen import NOTHING_MOVED, STILL
from likeme.loops.trial import OBJECT, PlacingDemonstrator, start_scene
from likeme.perception import Background, load_recording, watch
from likeme.robot import true_position

__all__ = ["SeenPlace", "PlaceEpisode", "seen_recording", "seen_scripted", "seen_at",
           "imitate_place"]

Point = tuple[float, float]


@dataclass(frozen=True)
class SeenPlace:
    """What the robot saw of a demonstration, in the table frame [m]: start and end of
    the moved object, the truth of the end when known, and perception's doubts."""

    start: Point
    end: Point
    end_true: Point | None = None
    doubts: tuple[str, ...] = ()


@dataclass(frozen=True)
class PlaceEpisode:
    """One place imitated: kind; seen; own (the robot's object's seen start); decision
    (``to_dict``: goal, action, p_success, ask_human, reason); performer (``robot`` or
    ``human``); final (seen) and final_true; error [m] from where the human put it;
    success (error within the tolerance)."""

    kind: str
    seen: SeenPlace
    own: Point
    decision: dict[str, Any]
    performer: str
    final: Point | None
    final_true: Point | None
    error: float
    success: bool

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "seen": {"start": list(self.seen.start),
                                            "end": list(self.seen.end),
                                            "doubts": list(self.seen.doubts)},
                "own": list(self.own), **self.decision, "performer": self.performer,
                "final": None if self.final is None else list(self.final),
                "final_true": None if self.final_true is None else list(self.final_true),
                "error_m": round(self.error, 5), "success": self.success}


def _point(xy: Any) -> Point:
    return round(float(xy[0]), 5), round(float(xy[1]), 5)


def seen_recording(recording: str | Path, *, domain: Any) -> SeenPlace:
    """The moved object's first and last centroids in a recorded demonstration."""
    rec = load_recording(recording)
    seen = watch(rec, background=Background.from_frames([rec.background]), domain=domain)
    tracks = sorted(seen.objects, key=lambda t: t.motion == STILL)   # moved first
    if not tracks:
        raise FrameError(f"{recording}: perception saw no object in the demonstration")
    t = tracks[0]
    doubts = tuple(t.doubts) + ((NOTHING_MOVED,) if t.motion == STILL else ())
    return SeenPlace(_point(t.centroid_start), _point(t.centroid_end), None, doubts)


def seen_scripted(robot: PlacingDemonstrator, *, kind: str, initial: str, final: str, motion: str,
                  seed: int) -> SeenPlace:
    """The scripted human moves the object from ``initial`` into ``final`` by
    ``motion``; the robot looks before and after."""
    return _seen(robot, kind, initial, seed,
                 lambda: robot.demonstrate(OBJECT, motion=motion, target=final))


def seen_at(robot: PlacingDemonstrator, *, kind: str, initial: str, motion: str, point: Any,
            seed: int) -> SeenPlace:
    """The scripted human puts the object from ``initial`` at ``point`` (x, y) [m] by
    ``motion`` (``demonstrate_at``); the robot looks before and after."""
    xy = (float(point[0]), float(point[1]))
    return _seen(robot, kind, initial, seed,
                 lambda: robot.demonstrate_at(OBJECT, motion=motion, point=xy))


def _seen(robot: PlacingDemonstrator, kind: str, initial: str, seed: int, show: Any) -> SeenPlace:
    background = start_scene(robot, kind, initial, seed=seed)
    _, start = _look(robot, background)
    show()
    _, end = _look(robot, background)
    if start is None or end is None:
        raise FrameError("imitate: the camera did not see the object before and after the "
                         "demonstration")
    truth = true_position(robot, OBJECT)
    return SeenPlace(_point(start), _point(end), None if truth is None else _point(truth))


def imitate_place(model: ContinuousModel, robot: PlacingDemonstrator, *, kind: str,
                  seen: SeenPlace,
                  robot_from: str, tau: float = 0.5, tolerance: float = GOAL_TOLERANCE,
                  seed: int = 0, motion: str | None = None) -> PlaceEpisode:
    """Imitate ``seen`` with the robot's own object laid out in ``robot_from`` (seeded);
    ``motion``: how the human moves it when asked (default: the domain's lifting one)."""
    background = start_scene(robot, kind, robot_from, seed=seed)
    _, own = _look(robot, background)
    if own is None:
        raise FrameError("imitate: the camera does not see the robot's object")
    d = decide_place(model, kind=kind, start=np.asarray(seen.start),
                     end=np.asarray(seen.end), robot_start=np.asarray(own), tau=tau,
                     tolerance=tolerance)
    ask, reason = d.ask_human, d.reason
    if seen.doubts:
        ask, reason = True, REASONS[PERCEPTION_UNCERTAIN]
    aim = (float(d.goal.aim_[0]), float(d.goal.aim_[1]))
    if ask:
        how = motion or robot.domain.motion(lifted=True)
        if how is None:
            raise DataError("imitate: the domain has no lifted motion for the person to "
                            "show the place with; give the motion")
        if callable(getattr(robot, "demonstrate_at", None)):
            robot.demonstrate_at(OBJECT, motion=how, point=aim)
        else:
            robot.demonstrate(OBJECT, motion=how, target=robot.domain.state_of(aim))
    else:
        robot.act_with(OBJECT, d.choice.action, d.choice.params)
    _, final = _look(robot, background)
    truth = true_position(robot, OBJECT)
    intended = np.asarray(seen.end if seen.end_true is None else seen.end_true)
    landed = truth if truth is not None else final
    error = float(np.hypot(*(np.asarray(landed) - intended))) if landed is not None \
        else float("inf")
    g = d.goal
    decision = {"goal": {"map": _point(g.map_), "mean": _point(g.mean_),
                         "cov": np.round(g.cov_, 8).tolist(), "aim": _point(aim),
                         "tolerance": g.tolerance},
                "action": {"name": d.choice.action, "params": d.choice.params},
                "p_success": round(d.choice.p_success, 4),
                "p_interval": [round(p, 4) for p in d.choice.p_interval],
                "ask_human": bool(ask), "reason": reason}
    return PlaceEpisode(kind, seen, _point(own), decision, "human" if ask else "robot",
                        None if final is None else _point(final),
                        None if truth is None else _point(truth), error, error < tolerance)
