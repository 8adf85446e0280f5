"""The boundary between likeme and a robot: every value a robot returns is checked where
it enters likeme, every time, by every loop (exploration in this process, in worker
processes and on Ray actors; imitate, pursue, tidy; the Gymnasium env).

    robot = checked(MyRobot(), name="mylab.robot:make")
    robot.act("object", "slide_left")    # an Outcome that is valid in robot.domain

:func:`checked` wraps a robot in a :class:`CheckedRobot`, which passes each call on and
checks what comes back (the frame calls, the camera and the optional hooks exist on it
exactly where the robot has them): an Outcome whose final state is a state of the
domain (not a NaN, not another type), whose ``completed`` is a bool and whose reason is
one of ``likeme.robot.FAILURES`` (None exactly when completed), with finite times >= 0;
frames of the camera's size and the frame format's dtypes; a ground truth
``state(name)`` that is a state of the domain. Anything else, and any exception the
robot raises inside a call, is a :class:`~likeme.base.errors.RobotError` (a bad frame a
``RobotFrameError``, also a ``FrameError``: a loop that can do without a look falls back
as for any unusable frame): one line naming the robot's factory, the call and the trial
it was part of (object, kind, state, action, seed), so that the command stops with that
line (exit 2) and whatever it had recorded is kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import partial
from numbers import Real
from typing import Any

import numpy as np

from likeme.base.errors import FrameError, RobotError, RobotFrameError
from likeme.perception.frames import Camera, Frame, validate_frame
from likeme.robot.protocol import FAILURES, Outcome, Robot

__all__ = ["CheckedRobot", "checked", "checked_if_robot", "robot_name", "shown_name"]


def robot_name(robot: object) -> str:
    """``module:Class`` of a robot, the name errors give it when no factory is known."""
    kind = type(robot)
    return f"{kind.__module__}:{kind.__qualname__}"


def shown_name(robot: object) -> str:
    """The name a report or an error shows for ``robot``: a CheckedRobot's factory
    (``module:FACTORY``), else its class's name."""
    if isinstance(robot, CheckedRobot):
        return robot.factory_name
    return type(robot).__name__


def checked_if_robot(thing: Any, *, name: str | None = None) -> Any:
    """``thing`` behind the boundary when it has a robot's members (a factory's product in a
    worker); anything else (a generic task's state) as it is."""
    if all(hasattr(thing, m) for m in ("domain", "reset", "act")):
        return checked(thing, name=name)
    return thing


def checked(robot: Robot, *, name: str | None = None, hint: bool = True) -> CheckedRobot:
    """``robot`` behind the boundary (itself when it already is); ``name``: the factory
    it was built by, as errors will name it (default ``module:Class``); ``hint``: end
    errors with how to check the robot."""
    if isinstance(robot, CheckedRobot):
        return robot
    return CheckedRobot(robot, name=name or robot_name(robot), hint=hint)


def _number(value: object) -> bool:
    """A finite real number >= 0 (not a bool)."""
    if not isinstance(value, Real) or isinstance(value, bool):
        return False
    number = float(value)
    return math.isfinite(number) and number >= 0


class CheckedRobot:
    """A robot whose every returned value is checked (see the module). Attributes that
    are not part of the protocol (``close``, a simulator's own) pass straight through."""

    def __init__(self, robot: Robot, *, name: str, hint: bool = True) -> None:
        self._robot = robot
        self.factory_name = name
        self._hint = hint
        self._scene: dict[str, list[Any]] = {}   # name -> [kind, state now]
        self._seed: int | None = None
        self._action: tuple[str, str, Any] | None = None   # object, action, state before
        self._planned: str | None = None
        self._spec = self._get("domain", lambda: robot.domain)
        self._camera: Camera | None = None
        self._states = tuple(self._spec.domain.states)

    # ---- the protocol --------------------------------------------------------------------
    @property
    def domain(self) -> Any:
        return self._spec

    @property
    def inner(self) -> Any:
        """The robot behind the boundary."""
        return self._robot

    def expect(self, action: str) -> None:
        """Say which action the next reset's trial is for, so that an error in the reset
        names it too (the loops' trials do)."""
        self._planned = action

    def reset(self, objects: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        self._scene = {str(n): [k, s] for n, (k, s) in objects.items()}
        self._seed, self._action = seed, None
        self._planned, planned = None, self._planned
        if planned is not None:
            name = next(iter(self._scene), "")
            self._action = (name, planned, self._scene.get(name, [None, None])[1])
        self._get(f"reset(seed={seed})", lambda: self._robot.reset(objects, seed=seed))

    def act(self, name: str, action: str) -> Outcome:
        self._action = (name, action, self._scene.get(name, [None, None])[1])
        call = f"act({name!r}, {action!r})"
        outcome = self._get(call, lambda: self._robot.act(name, action))
        self._outcome(call, outcome)
        if name in self._scene:
            self._scene[name][1] = outcome.final_state
        return outcome

    def __getattr__(self, attr: str) -> Any:
        """The camera and the frame calls (checked), the optional hooks (checked) where the
        robot offers them; anything else as the robot has it."""
        if attr.startswith("_"):
            raise AttributeError(attr)
        inner = getattr(self._robot, attr)
        if attr == "camera":
            return self._the_camera(inner)
        checked_call = {"observe": self._observe, "observe_background": self._background,
                        "state": partial(self._state, inner),
                        "demonstrate": partial(self._demonstrate, inner)}.get(attr)
        return checked_call if checked_call is not None and callable(inner) else inner

    # ---- the camera and the optional members ---------------------------------------------
    def _the_camera(self, camera: Any) -> Camera:
        if self._camera is None:
            if not isinstance(camera, Camera):
                self._fail("camera", f"is a {type(camera).__name__}, not a "
                           "likeme.perception.Camera")
            self._camera = camera
        return self._camera

    def _observe(self) -> Frame:
        return self._frame("observe()", self._get("observe()", self._robot.observe))

    def _background(self) -> Frame:
        return self._frame("observe_background()",
                           self._get("observe_background()", self._robot.observe_background))

    def _state(self, hook: Callable[[str], object], name: str) -> str:
        call = f"state({name!r})"
        value = self._get(call, lambda: hook(name))
        if not isinstance(value, str) or value not in self._states:
            self._fail(call, f"returned {value!r}, not a state of the domain "
                       f"({', '.join(self._states)})")
        return value

    def _demonstrate(self, hook: Callable[..., object], name: str, *, motion: str,
                     target: str) -> list[Frame]:
        call = f"demonstrate({name!r}, motion={motion!r}, target={target!r})"
        self._action = (name, f"demonstration {motion} to {target}",
                        self._scene.get(name, [None, None])[1])
        frames = self._get(call, lambda: hook(name, motion=motion, target=target))
        if not isinstance(frames, list) or not frames:
            self._fail(call, f"returned {type(frames).__name__}, not a non-empty list of "
                       "frames")
        for i, frame in enumerate(frames):
            self._frame(f"{call} frame {i}", frame)
        if name in self._scene:
            self._scene[name][1] = target
        return frames

    # ---- checks --------------------------------------------------------------------------
    def _outcome(self, call: str, outcome: Any) -> None:
        if not isinstance(outcome, Outcome):
            self._fail(call, f"returned a {type(outcome).__name__}, not a likeme.robot.Outcome")
        state = outcome.final_state
        if not isinstance(state, str) or state not in self._states:
            self._fail(call, f"returned final_state {state!r}, not a state of the domain "
                       f"({', '.join(self._states)})")
        if not isinstance(outcome.completed, (bool, np.bool_)):
            self._fail(call, f"returned completed={outcome.completed!r}, not a bool")
        reason = outcome.reason
        if reason is not None and (not isinstance(reason, str) or reason not in FAILURES):
            self._fail(call, f"returned reason {reason!r}; valid: None (completed), "
                       f"{', '.join(FAILURES)}")
        if bool(outcome.completed) != (reason is None):
            self._fail(call, f"returned completed={bool(outcome.completed)} with reason "
                       f"{reason!r}: the reason is None exactly when the action completed")
        for key in ("sim_seconds", "wall_seconds"):
            value = getattr(outcome, key)
            if not _number(value):
                self._fail(call, f"returned {key}={value!r}, not a finite number >= 0")

    def _frame(self, call: str, frame: Any) -> Frame:
        camera = (self._the_camera(self._get("camera", lambda: self._robot.camera))
                  if hasattr(self._robot, "camera") else None)   # no camera: format only
        try:
            return validate_frame(frame, camera, where="frame")
        except FrameError as exc:
            self._fail(call, f"returned a bad {exc}", error=RobotFrameError)
        raise AssertionError  # unreachable: _fail raises

    def _get(self, call: str, get: Callable[[], Any]) -> Any:
        try:
            return get()
        except RobotError:
            raise
        except Exception as exc:  # noqa: BLE001 - whatever a robot raises is its error
            text = " ".join(str(exc).split()) or "(no message)"
            self._fail(call, f"raised {type(exc).__name__}: {text}")

    def _fail(self, call: str, problem: str, *, error: type[RobotError] = RobotError) -> None:
        hint = f"; 'likeme check-robot {self.factory_name}' checks a robot" if self._hint else ""
        raise error(f"robot {self.factory_name}: {call} {problem} ({self._trial()}){hint}")

    def _trial(self) -> str:
        """The trial the call was part of, in words."""
        if not self._scene and self._seed is None:
            return "before any reset"
        name = self._action[0] if self._action else next(iter(self._scene), None)
        parts = []
        if name is not None and name in self._scene:
            kind, state = self._scene[name]
            state = self._action[2] if self._action else state
            parts.append(f"object {name!r}, kind {kind}, state {state}")
        if self._action:
            parts.append(f"action {self._action[1]}")
        parts.append(f"seed {self._seed}")
        return "trial: " + ", ".join(parts)
