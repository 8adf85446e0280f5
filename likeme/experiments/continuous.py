"""The experiment "put it where I put it": imitating a place, not a region.

N seeded demonstrations per (kind, motion): the scripted human moves the object from a
seeded start to a random spot of a reachable region of the table (``demonstrate_at``);
the camera sees where it started and ended. The robot, facing its own object at its own
seeded start in the same state, then tries three ways to put it there:

- ``continuous``: the GP self-model's goal inference and best action + parameters
  (``likeme.continuous.decide_place``);
- ``region``: today's model: the goal is the end's region and the count model's best
  discrete action for it (``likeme.core.decide``);
- ``copy``: trajectory copying: the seen displacement repeated from the robot's start
  (the motion's parameterised action aimed at start + displacement).

Every method executes (so its error and success are measured every time); the
continuous model also says whether it would have asked (help requests). The error is
the true final position's distance from where the human put the object [cm]; success is
an error within the tolerance. Positions the robot uses are perceived (its camera); the
errors are measured with its ground truth.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from likeme.base.seeds import trial_seed
from likeme.continuous import ContinuousModel, choose, decide_place, parameterised
from likeme.core import Model, decide
from likeme.loops.param_trials import _look
from likeme.loops.trial import OBJECT, PlacingDemonstrator, start_scene

__all__ = ["Trial", "run_demos", "METHODS", "DEMO_TAG"]

METHODS = ("continuous", "region", "copy")
#: The seed tag of a demonstration: ``trial_seed(seed, DEMO_TAG, kind, motion, i)``.
DEMO_TAG = "continuous-demo"


@dataclass(frozen=True)
class Trial:
    """One demonstration and the three imitations: goal (2,) where the human put it
    (truth) [m]; error [m] and predicted success (NaN if none) per method; asked: the
    continuous model would have asked."""

    kind: str
    motion: str
    goal: tuple[float, float]
    error: dict[str, float] = field(default_factory=dict)
    predicted: dict[str, float] = field(default_factory=dict)
    asked: bool = False


def _spot(spec: Any, rng: np.random.Generator) -> np.ndarray:
    """A random point of a reachable region on the table (its spawn area)."""
    states = [s for s in spec.domain.states
              if spec.regions[s].reachable and spec.regions[s].on_table]
    return np.asarray(spec.regions[states[int(rng.integers(len(states)))]].sample(rng), float)


def _demo(robot: PlacingDemonstrator, kind: str, motion: str, seed: int) -> tuple[str, np.ndarray,
                                                                   np.ndarray, np.ndarray]:
    """(start state, seen start, seen end, true end) of one demonstration."""
    spec = robot.domain
    rng = np.random.default_rng(seed)
    state = spec.domain.start_states[int(rng.integers(len(spec.domain.start_states)))]
    background = start_scene(robot, kind, state, seed=seed)
    _, start = _look(robot, background)
    robot.demonstrate_at(OBJECT, motion=motion, point=tuple(_spot(spec, rng)))
    _, end = _look(robot, background)
    return state, np.asarray(start), np.asarray(end), np.asarray(robot.position(OBJECT))


def _execute(robot: PlacingDemonstrator, kind: str, state: str, seed: int,
             act: Callable[[np.ndarray], tuple[str, dict[str, float] | None]]) -> np.ndarray:
    """Lay the robot's own object (seeded), choose from its seen position, act; the true
    final position."""
    background = start_scene(robot, kind, state, seed=seed)
    _, own = _look(robot, background)
    action, params = act(np.asarray(own))
    if params is None:
        robot.act(OBJECT, action)
    else:
        robot.act_with(OBJECT, action, params)
    return np.asarray(robot.position(OBJECT))


def run_demos(robot: PlacingDemonstrator, *, model: ContinuousModel, counts: Model,
              demos: int, seed: int,
              tau: float, tolerance: float, kinds: Sequence[str] | None = None,
              methods: Sequence[str] = METHODS) -> list[Trial]:
    """``demos`` demonstrations per (kind, motion with a parameterised action)."""
    spec = robot.domain
    params = parameterised(spec)
    motions = {m: [a for a, s in params.items() if s.skill == ms.skill]
               for m, ms in spec.motions.items()}
    out = []
    for kind in kinds or spec.domain.kinds:
        for motion, acts in motions.items():
            if not acts:
                continue
            for i in range(demos):
                base = trial_seed(seed, DEMO_TAG, kind, motion, i)
                state, x_i, x_f, goal = _demo(robot, kind, motion, base)
                t = Trial(kind, motion, (float(goal[0]), float(goal[1])))
                own_seed = trial_seed(base, "robot")
                for method in methods:
                    holder: dict[str, Any] = {}
                    act = functools.partial(_choose, method, model=model, counts=counts,
                                            kind=kind, x_i=x_i, x_f=x_f, tau=tau,
                                            tolerance=tolerance, acts=acts, holder=holder)
                    end = _execute(robot, kind, state, own_seed, act)
                    t.error[method] = float(np.hypot(*(end - goal)))
                    t.predicted[method] = holder.get("p", float("nan"))
                    if "asked" in holder:
                        object.__setattr__(t, "asked", holder["asked"])
                out.append(t)
    return out


def _choose(method: str, own: np.ndarray, *, model: ContinuousModel, counts: Model, kind: str,
            x_i: np.ndarray, x_f: np.ndarray, tau: float, tolerance: float,
            acts: list[str], holder: dict[str, Any]) -> tuple[str, dict[str, float] | None]:
    spec = model.spec
    if method == "continuous":
        d = decide_place(model, kind=kind, start=x_i, end=x_f, robot_start=own,
                         tolerance=tolerance, tau=tau)
        holder.update(p=d.choice.p_success, asked=d.ask_human)
        return d.choice.action, d.choice.params
    if method == "copy":
        c = choose(model, kind=kind, start=own, goal=own + (x_f - x_i), tolerance=tolerance,
                   actions=acts)
        return c.action, c.params
    x = decide(counts, kind=kind, initial=spec.state_of(x_i), final=spec.state_of(x_f),
               tau=tau, current=spec.state_of(own))
    return str(x.action), None
