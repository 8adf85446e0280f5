"""One trial of self-discovery (Algorithm 1, line 3): reset, act, look.

The final state recorded as ``next_state`` is what the robot's camera sees, through
the same perception that watches the human; the robot's ground truth goes beside it
as ``true_state``, so a mis-calibrated camera shows up as disagreements.
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple, Protocol, cast

from likeme.base.errors import RobotError, WorldError
from likeme.perception import Background, Frame, detect
from likeme.robot import Demonstrator, GroundTruthPosition, Outcome, ParameterisedRobot, Robot
from likeme.robot.boundary import shown_name

__all__ = ["TrialSpec", "OBJECT", "start_scene", "perceive_state", "run_trial", "trial_record",
           "DemonstratingRobot", "PlacingDemonstrator", "demonstrating", "placing"]

#: The name of the one object on the table during exploration.
OBJECT = "object"


class TrialSpec(NamedTuple):
    """Which trial: object kind, start state, action, and trial number (0-based)."""

    kind: str
    state: str
    action: str
    trial: int


class DemonstratingRobot(Robot, Demonstrator, Protocol):
    """A robot that also stands in for the human: it demonstrates, and helps when asked
    (the simulator does; likeme.robot.Demonstrator)."""


class PlacingDemonstrator(ParameterisedRobot, Demonstrator, GroundTruthPosition, Protocol):
    """A robot with parameterised actions that also stands in for the human, who may put an
    object at a point, and knows where objects truly are (ScriptedRobot and the simulator
    do): what the continuous experiment needs."""

    def demonstrate_at(self, name: str, *, motion: str, point: tuple[float, float]
                       ) -> list[Frame]:
        """The human moves object ``name`` to ``point`` (x, y) [m] by ``motion``."""
        ...


def demonstrating(robot: Robot) -> DemonstratingRobot:
    """``robot`` as the human's stand-in, or a RobotError when it cannot demonstrate."""
    if not callable(getattr(robot, "demonstrate", None)):
        raise RobotError(f"{shown_name(robot)} has no demonstrate(): a scripted human "
                         "needs a robot that is also a Demonstrator (likeme.robot)")
    return cast(DemonstratingRobot, robot)


def placing(robot: Robot) -> PlacingDemonstrator:
    """``robot`` as the continuous experiment's, or a RobotError naming what it lacks."""
    missing = [m for m in ("act_with", "demonstrate", "demonstrate_at", "position")
               if not callable(getattr(robot, m, None))]
    if missing:
        raise RobotError(f"{shown_name(robot)} has no {', '.join(m + '()' for m in missing)}"
                         ": the continuous experiment needs a robot with parameterised actions "
                         "(act_with) that also puts an object at a point as the human "
                         "(demonstrate_at) and knows where objects are (position), as "
                         "likeme.testing:ScriptedRobot and likeme.world:Tabletop do")
    return cast(PlacingDemonstrator, robot)


def start_scene(robot: Robot, kind: str, state: str, *, seed: int) -> Background:
    """Lay out the one object (``OBJECT``) of ``kind`` in ``state`` from ``seed``, and
    take the empty-table background as the system does when it starts."""
    robot.reset({OBJECT: (kind, state)}, seed=seed)
    return Background.from_frames([robot.observe_background()])


def perceive_state(robot: Robot, background: Background) -> str:
    """The state of the (largest) object the camera sees now; the domain's state outside
    the table when it sees none (an object that left the work area and the view)."""
    detections = detect(robot.observe(), camera=robot.camera, background=background,
                        domain=robot.domain)
    if detections:
        return max(detections, key=lambda d: d.area_px).state
    outside = robot.domain.outside_state
    if outside is None:
        raise WorldError("the camera sees no object, and the domain has no state outside "
                         "the table to put it in")
    return outside


def run_trial(robot: Robot, spec: TrialSpec, seed: int) -> dict[str, Any]:
    """Run one trial from a fresh, seeded scene; return its log record."""
    start = time.perf_counter()
    expect = getattr(robot, "expect", None)  # a CheckedRobot names the trial in its errors
    if callable(expect):
        expect(spec.action)
    background = start_scene(robot, spec.kind, spec.state, seed=seed)
    outcome = robot.act(OBJECT, spec.action)
    perceived = perceive_state(robot, background)
    return trial_record(spec, seed, perceived, outcome, start)


def trial_record(spec: TrialSpec, seed: int, perceived: str | None, outcome: Outcome,
                 start: float) -> dict[str, Any]:
    """The log record of a trial begun at ``start`` (``time.perf_counter()``); ``perceived``
    None: the camera saw no object and the domain has no state outside the table."""
    return {
        "kind": spec.kind, "state": spec.state, "action": spec.action,
        "next_state": perceived, "true_state": outcome.final_state,
        "completed": bool(outcome.completed), "reason": outcome.reason,
        "seed": int(seed), "trial": int(spec.trial),
        "sim_seconds": round(float(outcome.sim_seconds), 6),
        "wall_seconds": round(time.perf_counter() - start, 3),
    }
