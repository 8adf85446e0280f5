"""The conformance check of the parameterised call (``ParameterisedRobot.act_with``).

``check_parameterised(robot)`` is the part of ``check_robot`` for a robot whose domain
declares parameterised actions (``[actions.NAME] ranges``): each such action, called
with the middle of its ranges after a seeded reset, returns an Outcome in the domain's
states; twice from the same seed it ends in the same place; a parameter outside its
range is refused with a likeme error (not performed); and the optional ``position``
hook gives two finite coordinates [m]. A domain without parameterised actions passes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NoReturn

from likeme.base.errors import LikemeError
from likeme.robot.check import ConformanceError
from likeme.robot.protocol import Outcome, Robot, true_position

__all__ = ["check_parameterised"]

_NAME = "object"


def _fail(problem: str) -> NoReturn:
    raise ConformanceError(f"check_robot: {problem}")


def _position(robot: Robot, where: str) -> tuple[float, float] | None:
    xy = true_position(robot, _NAME)
    if xy is None:
        return None
    ok = (isinstance(xy, tuple | list) and len(xy) == 2
          and all(isinstance(c, int | float) and math.isfinite(c) for c in xy))
    if not ok:
        _fail(f"{where}: position({_NAME!r}) must be two finite numbers (x, y) [m], got {xy!r}")
    return float(xy[0]), float(xy[1])


def _once(robot: Robot, act_with: Callable[..., Outcome], kind: str, state: str, action: str,
          params: dict[str, float], seed: int) -> tuple[Outcome, tuple[float, float] | None]:
    robot.reset({_NAME: (kind, state)}, seed=seed)
    where = f"act_with({_NAME!r}, {action!r}, {params})"
    outcome = act_with(_NAME, action, params)
    if not isinstance(outcome, Outcome):
        _fail(f"{where} must return a likeme.robot.Outcome, got {type(outcome).__name__}")
    if outcome.final_state not in robot.domain.domain.states:
        _fail(f"{where}: final_state {outcome.final_state!r} is not a state of the domain")
    return outcome, _position(robot, where)


def check_parameterised(robot: Robot, *, seed: int = 0) -> None:
    """Raise ConformanceError naming the first way ``robot``'s parameterised call breaks
    the protocol (see the module docstring)."""
    spec = robot.domain
    actions = {a: s for a, s in spec.actions.items() if s.ranges}
    if not actions:
        return
    act_with = getattr(robot, "act_with", None)   # (the optional ParameterisedRobot's)
    if not callable(act_with):
        _fail(f"the domain declares parameterised actions ({', '.join(actions)}) but "
              f"{type(robot).__name__} has no act_with(name, action, params)")
    dom = spec.domain
    kind = dom.kinds[0]
    state = next((s for s in dom.start_states if spec.regions[s].reachable), dom.start_states[0])
    for action, a in actions.items():
        mid = {p: (lo + hi) / 2 for p, (lo, hi) in a.ranges.items()}
        first, second = (_once(robot, act_with, kind, state, action, mid, seed) for _ in range(2))
        if first[0].final_state != second[0].final_state or first[1] != second[1]:
            _fail(f"act_with({action!r}) after reset(seed={seed}) twice ended differently: "
                  "not deterministic under a seed")
        p, (lo, hi) = next(iter(a.ranges.items()))
        bad = {**mid, p: hi + (hi - lo)}
        robot.reset({_NAME: (kind, state)}, seed=seed)
        try:
            act_with(_NAME, action, bad)
        except LikemeError:
            continue
        _fail(f"act_with({action!r}, {p}={bad[p]:g}) outside its range [{lo:g}, {hi:g}] was "
              "performed: refuse it with a likeme error (likeme.spec.params.check_params)")
