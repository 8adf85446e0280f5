"""``likeme/Tabletop-v0``: one object on the table, a goal state to bring it to, the
domain's actions to do it with (and optionally "ask" the human), over any Robot.

Goal-conditioned, as SB3's HER and gymnasium-robotics expect: a Dict observation with

- ``observation``   (n_kinds + n_states,) float32: one-hot kind, one-hot perceived state
- ``achieved_goal`` (n_states,) float32: one-hot perceived state (what perception sees)
- ``desired_goal``  (n_states,) float32: one-hot target state of the episode's goal
- ``color`` (H, W, 3) uint8 / ``depth`` (H, W) uint16 [mm]: the RGB-D frame, with ``frames=True``

Actions: ``Discrete(n_actions [+ 1])`` in domain order, the last one "ask" when
``ask_cost`` is given: the human (the robot's Demonstrator) moves the object to the
target and the step's reward is lowered by ``ask_cost``. Reward: the planner's own
``likeme.core.Costs`` (``costs``; ``ask_cost`` is its ``ask``): ``costs.reward`` when the
achieved goal equals the desired one, minus the step's cost (``costs.act`` of the action,
or ``ask`` for an ask), minus ``costs.fail`` when the episode runs out of steps unsolved.
By default (reward 1, free actions, fail 0) that is 1 when the achieved goal equals the
desired one, else 0 (minus ``ask_cost`` for an ask). An episode
terminates on success and is truncated after ``max_steps`` steps (default
``STEPS_PER_MOVE`` per state but one: room to pass through every state and retry each
move once; ``max_steps=1`` is one attempt per demonstration, as in the paper's Table I).
A goal drawn at reset is never the state the object starts in: no episode starts solved.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from numbers import Integral
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from likeme.base.errors import DataError
from likeme.core import Costs, Domain
from likeme.loops.explore import simulated_robot
from likeme.loops.trial import OBJECT, perceive_state, start_scene
from likeme.robot import Robot, true_state
from likeme.robot.boundary import CheckedRobot, checked

__all__ = ["ENV_ID", "TabletopEnv", "register", "STEPS_PER_MOVE"]

ENV_ID = "likeme/Tabletop-v0"
SEED_SPAN = 2**31  # robot reset seeds are drawn from [0, SEED_SPAN) by the env's generator
#: Default steps per episode, per state of the domain but one: every state on the way
#: to the goal, each move tried twice.
STEPS_PER_MOVE = 2


def register() -> None:
    """Register ``likeme/Tabletop-v0`` with Gymnasium (once)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="likeme.envs.tabletop:TabletopEnv")


def _domain(robot: CheckedRobot, domain: Domain | None) -> Domain:
    if domain is not None:
        return domain
    spec = getattr(robot, "domain", None)  # Robot.domain -> DomainSpec (likeme.spec)
    return getattr(spec, "domain", spec) if spec is not None else Domain.default()


def _each(info: Any, n: int, of: Callable[[Mapping[str, Any]], Any]) -> np.ndarray:
    """``of(info)`` of one info dict (``n`` times, or a 0-d array for n = 0) or of each
    of a batch (array/list of dicts)."""
    if isinstance(info, Mapping):
        return np.full(n, of(info)) if n else np.array(of(info))
    return np.array([of(i) for i in info])


def _env_costs(costs: Costs | None, ask_cost: float | None) -> Costs:
    """``costs`` (default: reward 1, free actions, fail 0) with ``ask_cost`` as its ask."""
    base = Costs(reward=1.0, fail=0.0) if costs is None else costs
    if ask_cost is None:
        return base
    try:
        return dataclasses.replace(base, ask=ask_cost, tau=math.nan)
    except DataError as exc:
        raise DataError(f"ask_cost: {exc}") from None


class TabletopEnv(gym.Env):
    """See the module docstring. ``robot``: a Robot (and Demonstrator, for asking) or a
    factory of one (``gym.make`` deep-copies its keyword arguments, so give it a factory,
    e.g. a class); default the MuJoCo simulator. A robot the env made is closed with it.
    ``domain``: the robot's (``robot.domain``) or the paper's."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 15}

    def __init__(self, robot: Robot | Callable[[], Robot] | None = None, *,
                 domain: Domain | None = None, costs: Costs | None = None,
                 ask_cost: float | None = None, max_steps: int | None = None,
                 frames: bool = False,
                 render_mode: str | None = None) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise DataError(f"unknown render_mode {render_mode!r}; valid: rgb_array, None")
        if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(
                max_steps, Integral) or max_steps < 1):
            raise DataError(f"max_steps must be an integer >= 1, got {max_steps!r}")
        factory: Callable[[], Any] = robot if callable(robot) else (lambda: robot)
        if costs is not None and not isinstance(costs, Costs):
            raise DataError(f"costs must be a likeme.core.Costs, got {type(costs).__name__}")
        self._own_robot = robot is None or callable(robot)
        self.robot = checked(simulated_robot() if robot is None else factory())
        self.domain = _domain(self.robot, domain)
        if ask_cost is not None and not self.domain.motions:
            raise DataError("ask_cost given but the domain has no demonstration motions for "
                            "the human to help with")
        self.ask_cost = ask_cost
        self.costs = _env_costs(costs, ask_cost)
        self._act_costs = dict(zip(self.domain.actions,
                                   self.costs.action_costs(self.domain.actions), strict=True))
        self.max_steps = (int(max_steps) if max_steps is not None
                          else STEPS_PER_MOVE * max(len(self.domain.states) - 1, 1))
        self.frames = bool(frames)
        self.render_mode = render_mode
        d = self.domain
        n_s, n_k = len(d.states), len(d.kinds)
        self.action_names = d.actions + (("ask",) if ask_cost is not None else ())
        self.action_space = spaces.Discrete(len(self.action_names))
        onehot = spaces.Box(0.0, 1.0, (n_s,), np.float32)
        obs: dict[str, spaces.Space[Any]] = {
            "observation": spaces.Box(0.0, 1.0, (n_k + n_s,), np.float32),
            "achieved_goal": onehot, "desired_goal": onehot}
        if self.frames:
            cam = self.robot.camera
            obs["color"] = spaces.Box(0, 255, (cam.height, cam.width, 3), np.uint8)
            obs["depth"] = spaces.Box(0, 65535, (cam.height, cam.width), np.uint16)
        self.observation_space = spaces.Dict(obs)
        self._episode: dict[str, Any] = {}

    # ------------------------------------------------------------------ goal-env API
    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray,
                       info: Any) -> Any:
        """``costs.reward`` where achieved equals desired, else 0; minus the step's cost
        (``info["action"]``'s ``costs.act``, or ``ask_cost`` where the step asked), minus
        ``costs.fail`` where it is unsolved at ``max_steps`` (module docstring). Works on
        one pair or a batch (leading axes), as HER relabelling needs."""
        a, g = np.asarray(achieved_goal), np.asarray(desired_goal)
        success = np.all(a == g, axis=-1)
        reward = self.costs.reward * success.astype(np.float64)
        n = reward.size if reward.ndim else 0
        reward = reward - _each(info, n, self._step_cost)
        out = ~success & _each(info, n, lambda i: i.get("steps", 0) >= self.max_steps)
        reward = reward - self.costs.fail * out
        return float(reward) if reward.ndim == 0 else reward

    def _step_cost(self, info: Mapping[str, Any]) -> float:
        """What the step of ``info`` cost: ``ask`` for an ask, else its action's ``act``."""
        if self.ask_cost is not None and info.get("asked", False):
            return self.costs.ask
        return self._act_costs.get(info.get("action", ""), self.costs.act_default)

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray,
                           info: Any) -> Any:
        """Success: the achieved goal is the desired one."""
        done = np.all(np.asarray(achieved_goal) == np.asarray(desired_goal), axis=-1)
        return bool(done) if done.ndim == 0 else done

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray,
                          info: Any) -> Any:
        """Out of steps: ``info["steps"] >= max_steps``."""
        if isinstance(info, Mapping):
            return bool(info.get("steps", 0) >= self.max_steps)
        return np.array([i.get("steps", 0) >= self.max_steps for i in info])

    # ------------------------------------------------------------------ gymnasium API
    def _option(self, options: Mapping[str, Any], key: str, axis: str,
                choices: tuple[str, ...]) -> str:
        if key in options and options[key] is not None:
            name = options[key]
            self.domain.index(axis, name, where=f"reset options[{key!r}]")
            return str(name)
        return choices[int(self.np_random.integers(len(choices)))]

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, np.ndarray], dict]:
        """A new scene: ``options`` may give ``kind``, ``start`` (a state) and ``goal`` (a
        goal name); the rest is drawn from the env's generator (``seed``)."""
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = sorted(set(options) - {"kind", "start", "goal"})
        if unknown:
            raise DataError(f"unknown reset option {unknown[0]!r}; valid: kind, start, goal")
        d = self.domain
        kind = self._option(options, "kind", "kind", d.kinds)
        start = self._option(options, "start", "state", d.start_states)
        unsolved = tuple(g for g in d.goal_names if d.goals[g] != start) or d.goal_names
        goal = self._option(options, "goal", "goal", unsolved)
        scene_seed = int(self.np_random.integers(SEED_SPAN))
        background = start_scene(self.robot, kind, start, seed=scene_seed)
        self._episode = {"kind": kind, "start": start, "goal": goal, "target": d.goals[goal],
                         "background": background, "steps": 0, "seed": scene_seed}
        return self._observe(asked=False, outcome=None)

    def step(self, action: Any) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        if not self._episode:
            raise DataError("call reset() before step()")
        if not self.action_space.contains(action):
            raise DataError(f"action {action!r} is not in {self.action_space}; valid: "
                            f"0..{len(self.action_names) - 1} = {', '.join(self.action_names)}")
        name = self.action_names[int(action)]
        ep = self._episode
        ep["steps"] += 1
        asked = self.ask_cost is not None and int(action) == len(self.domain.actions)
        if asked:
            self.robot.demonstrate(OBJECT, motion=self.domain.motions[0], target=ep["target"])
            outcome = None
        else:
            outcome = self.robot.act(OBJECT, name)
        obs, info = self._observe(asked=asked, outcome=outcome)
        info["action"] = name
        reward = self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        terminated = self.compute_terminated(obs["achieved_goal"], obs["desired_goal"], info)
        truncated = not terminated and self.compute_truncated(
            obs["achieved_goal"], obs["desired_goal"], info)
        return obs, reward, terminated, truncated, info

    def _observe(self, *, asked: bool, outcome: Any) -> tuple[dict[str, np.ndarray], dict]:
        d, ep = self.domain, self._episode
        if self.frames:
            frame = self.robot.observe()
        state = perceive_state(self.robot, ep["background"])
        eye_s, eye_k = np.eye(len(d.states), dtype=np.float32), np.eye(len(d.kinds),
                                                                        dtype=np.float32)
        achieved = eye_s[d.index("state", state)]
        obs = {"observation": np.concatenate([eye_k[d.index("kind", ep["kind"])], achieved]),
               "achieved_goal": achieved.copy(),
               "desired_goal": eye_s[d.index("state", ep["target"])]}
        if self.frames:
            obs["color"], obs["depth"] = frame.color, frame.depth
        info = {"kind": ep["kind"], "start": ep["start"], "goal": ep["goal"], "state": state,
                "true_state": true_state(self.robot, OBJECT), "steps": ep["steps"], "asked": asked,
                "completed": None if outcome is None else bool(outcome.completed),
                "reason": None if outcome is None else outcome.reason,
                "is_success": state == ep["target"]}
        return obs, info

    def render(self) -> np.ndarray | None:
        """The camera's current colour image (H, W, 3) uint8 with ``render_mode="rgb_array"``."""
        if self.render_mode != "rgb_array":
            return None
        return self.robot.observe().color

    def close(self) -> None:
        close = getattr(self.robot, "close", None)
        if self._own_robot and callable(close):
            close()
        super().close()
