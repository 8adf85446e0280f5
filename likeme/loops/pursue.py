"""The closed loop of imitation: pursue a goal step by step with the planner's policy.

The robot plans from the state it perceives, executes the policy's action, perceives the
state after it, and re-plans from what it sees with the steps it has left; it asks the
human when the policy says so (then the human finishes). It stops when the object is at
the goal's target, when an action left it where none of the robot's actions can reach the
target (the task failed, as the plan counted it: ``fail``), or when the horizon is used up.
At H = 1 this is Algorithm 2's act-or-ask once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from typing import Any

from likeme.core import Costs, Plan, Planner
from likeme.loops.trial import OBJECT, perceive_state
from likeme.perception import Background
from likeme.robot import Robot
from likeme.robot.boundary import checked

__all__ = ["Move", "Pursuit", "pursue", "ENDINGS"]

#: How a pursuit ends: at the target, by asking, in a dead state, or out of steps.
ENDINGS = ("done", "asked", "failed", "horizon")


@dataclass(frozen=True)
class Move:
    """One step: with ``steps_left``, in the perceived ``state``, the policy's ``do``
    (``act`` with ``action``, or ``ask``) for ``reason``, predicting ``p_self`` (P(the robot
    reaches the target by itself from here)); then the camera saw ``seen`` and the ground
    truth was ``truth`` (None if the robot has none); ``outcome`` the action's, as a dict."""

    steps_left: int
    state: str
    do: str
    action: str | None
    reason: str
    p_self: float
    seen: str
    truth: str | None
    outcome: dict[str, Any] | None


@dataclass(frozen=True)
class Pursuit:
    """A whole pursuit: the ``plan`` made at the start, every ``moves``, how it ``ended``
    (one of ENDINGS) and who did the last move (``performer``: robot, human, or nobody
    when nothing was done)."""

    plan: Plan
    moves: tuple[Move, ...]
    ended: str
    performer: str

    def to_dict(self) -> dict[str, Any]:
        return {"plan": self.plan.to_dict(), "moves": [asdict(m) for m in self.moves],
                "ended": self.ended, "performer": self.performer}


def pursue(robot: Robot, planner: Planner, *, kind: str, goal: str, costs: Costs,
           background: Background, current: str, human: Callable[[str, str], None],
           truth: Callable[[], str | None]) -> Pursuit:
    """Pursue ``goal`` for the object (``OBJECT``) the robot perceives in ``current``.

    ``human(state, target)`` asks the human to move the object from ``state`` to
    ``target``; ``truth()`` is the robot's ground truth for the object (or None)."""
    robot = checked(robot)
    d = planner.domain
    k, g = d.index("kind", kind), d.index("goal", goal)
    first = planner.plan(kind=kind, current=current, goal=goal, costs=costs)
    moves: list[Move] = []
    state, plan = current, first
    for h in range(costs.horizon, 0, -1):
        if h != costs.horizon:  # re-plan from what it sees, with the steps left
            plan = planner.plan(kind=kind, current=state, goal=goal,
                                costs=replace(costs, horizon=h))
        if plan.done:
            return Pursuit(first, tuple(moves), "done", "robot" if moves else "nobody")
        if plan.ask:
            human(state, plan.target)
            seen = perceive_state(robot, background)
            moves.append(Move(h, state, "ask", None, plan.reason, plan.p_self, seen, truth(),
                              None))
            return Pursuit(first, tuple(moves), "asked", "human")
        assert plan.action is not None  # a plan neither done nor asking acts
        outcome = robot.act(OBJECT, plan.action)
        seen = perceive_state(robot, background)
        moves.append(Move(h, state, "act", plan.action, plan.reason, plan.p_self, seen,
                          outcome.final_state, asdict(outcome)))
        state = seen
        if state == plan.target:
            return Pursuit(first, tuple(moves), "done", "robot")
        if not planner.alive_[k, d.index("state", state), g]:
            return Pursuit(first, tuple(moves), "failed", "robot")
    return Pursuit(first, tuple(moves), "horizon", "robot" if moves else "nobody")
