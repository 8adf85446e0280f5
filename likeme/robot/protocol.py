"""What any robot, simulated or real, must offer likeme.

``likeme.world.Tabletop`` is one implementation (a MuJoCo simulation) and
``likeme.testing.ScriptedRobot`` another (no physics: a transition table and ray-cast
frames). To run the loops on your own arm and camera, write a class with these methods;
nothing needs to inherit from anything (the protocols are structural), and
``likeme.testing.check_robot(robot)`` tells you the first thing that does not conform.

A robot speaks one domain (``robot.domain``, a ``likeme.spec.DomainSpec``): object states,
actions and kinds are that domain's names, and a model given to a command must have been
learned in it (:func:`check_model_domain`). A robot that knows the truth about an object
(a simulator's pose; on a real robot, a motion-capture system) also offers the optional
ground-truth hook ``state(name)`` (:class:`GroundTruth`): the loops then record it beside
what the camera saw, so a mis-calibrated camera shows up as disagreements.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol, get_args, runtime_checkable

from likeme.base.errors import DomainError
from likeme.core import Domain
from likeme.perception.frames import Camera, Frame

if TYPE_CHECKING:
    from likeme.spec import DomainSpec

__all__ = ["Outcome", "Robot", "Demonstrator", "GroundTruth", "FAILURES", "Failure", "true_state",
           "check_model_domain", "first_difference", "ParameterisedRobot", "GroundTruthPosition",
           "true_position"]

#: Why an action did not complete. ``None`` on an Outcome means it completed.
#: (``unstable``: the simulation diverged, no outcome; ``fell_over``: the object tipped.)
Failure = Literal["ik_failed", "not_lifted", "dropped", "timeout", "unstable", "fell_over"]
FAILURES: tuple[Failure, ...] = get_args(Failure)


@dataclass(frozen=True)
class Outcome:
    """The result of one action on one object.

    final_state: the object's state afterwards, as the robot's ground truth knows it
        (the simulator's true pose; on a real robot, your best measurement).
    completed: whether the motion ran to its end.
    reason: ``None`` if completed, else one of ``FAILURES``.
    sim_seconds: simulated time the action took [s] (real robots: wall time).
    wall_seconds: wall-clock time the action took [s].
    """

    final_state: str
    completed: bool
    reason: Failure | None
    sim_seconds: float
    wall_seconds: float


@runtime_checkable
class Robot(Protocol):
    """An arm that acts on objects on a table, and a camera that looks at them."""

    @property
    def domain(self) -> DomainSpec:
        """The domain the robot speaks: its states (regions), actions (skills), kinds."""
        ...

    @property
    def camera(self) -> Camera:
        """The calibrated RGB-D camera (intrinsics and its pose in the table frame)."""
        ...

    def reset(self, objects: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        """Put the named objects on the scene: name -> (kind, state). Seeded randomness
        (poses within the state's region, materials) comes from ``seed`` only."""
        ...

    def act(self, name: str, action: str) -> Outcome:
        """Perform ``action`` on object ``name`` and report what happened."""
        ...

    def observe(self) -> Frame:
        """The current RGB-D frame."""
        ...

    def observe_background(self) -> Frame:
        """An RGB-D frame of the empty table, as recorded when the system starts."""
        ...


@runtime_checkable
class GroundTruth(Protocol):
    """Optional: a robot that knows where an object truly is."""

    def state(self, name: str) -> str:
        """The true state of object ``name`` now (a state of ``robot.domain``)."""
        ...


@runtime_checkable
class ParameterisedRobot(Robot, Protocol):
    """Optional: a robot with parameterised actions (``likeme.continuous``): the domain's
    actions that declare ``ranges`` (a place *at* a point, a push *along* a heading *for*
    a distance ...)."""

    def act_with(self, name: str, action: str, params: Mapping[str, float]) -> Outcome:
        """Perform the parameterised ``action`` on object ``name`` with ``params`` (one
        finite number per parameter the action declares, inside its range)."""
        ...


@runtime_checkable
class GroundTruthPosition(Protocol):
    """Optional: a robot that knows where an object truly is on the table."""

    def position(self, name: str) -> tuple[float, float]:
        """The true ``(x, y)`` of object ``name`` now, in the table frame [m]."""
        ...


def true_position(robot: Robot, name: str) -> tuple[float, float] | None:
    """The robot's true position of ``name`` when it offers the hook; else None."""
    position = getattr(robot, "position", None)
    return position(name) if callable(position) else None


@runtime_checkable
class Demonstrator(Protocol):
    """A human (or a stand-in) that shows the robot what to do, and helps when asked."""

    def demonstrate(self, name: str, *, motion: str, target: str) -> list[Frame]:
        """Move object ``name`` to state ``target`` by ``motion`` (one of the domain's
        demonstration motions, e.g. lifting or sliding it); return the camera frames seen
        meanwhile, hand included."""
        ...


def true_state(robot: Robot, name: str) -> str | None:
    """The robot's ground truth for object ``name`` when it offers the hook; else None."""
    state = getattr(robot, "state", None)
    return state(name) if callable(state) else None


def first_difference(a: Domain, b: Domain) -> str | None:
    """The first name that differs between two domains (kinds, states, actions, goals, in
    that order and in domain order), told in words; None when they agree."""
    diff = a.first_difference(b, ("kind", "state", "action", "goal"))
    if diff is None:
        return None
    axis, j, mine, theirs = diff
    return f"{axis} {j} is {mine} in the model but {theirs} on the robot"


def check_model_domain(model_domain: Domain, spec: DomainSpec) -> None:
    """DomainError unless the model was learned in ``spec``, the domain a robot speaks
    (``robot.domain``); the message names the first name that differs and the file."""
    diff = first_difference(model_domain, spec.domain)
    if diff is not None:
        raise DomainError(f"the model was learned in another domain than the robot's "
                          f"({spec.source}): {diff}; learn the model in the robot's domain "
                          "or give the robot that domain (--domain FILE)")
