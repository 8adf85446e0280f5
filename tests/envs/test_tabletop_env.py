"""likeme/Tabletop-v0: registered on import, passes Gymnasium's env checker, goal-conditioned
(HER-style batched compute_reward), deterministic under a seed, over the simulator."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import likeme.envs
from examples.lab_robot import LabRobot
from likeme.core import Costs, DataError, UnknownNameError
from likeme.envs import ENV_ID, TabletopEnv
from likeme.envs.tabletop import STEPS_PER_MOVE
from likeme.testing import ScriptedRobot

ASK_COST = 0.3


@pytest.fixture(scope="module")
def scripted():
    return ScriptedRobot()


@pytest.fixture(scope="module")
def env(scripted):
    """The quick tests run over the MuJoCo-free ScriptedRobot (its frames still go through
    the real perception); check_env also runs over the simulator."""
    return TabletopEnv(scripted, ask_cost=ASK_COST, render_mode="rgb_array")


def test_registered_on_import(table):
    assert ENV_ID in gym.registry and likeme.envs.TabletopEnv is TabletopEnv
    # gym.make deep-copies its kwargs: give it a robot factory (here: the shared table)
    made = gym.make(ENV_ID, robot=lambda: table, render_mode="rgb_array")
    assert isinstance(made.unwrapped, TabletopEnv) and made.unwrapped.robot.inner is table
    assert made.spec.id == ENV_ID


@pytest.mark.parametrize("robot", ["scripted", "simulator"])
def test_passes_check_env(robot, scripted, table):
    env = TabletopEnv(scripted if robot == "scripted" else table, ask_cost=ASK_COST,
                      render_mode="rgb_array")
    d = env.domain
    assert d == env.robot.domain.domain
    assert env.action_space.n == len(d.actions) + 1 and env.action_names[-1] == "ask"
    assert set(env.observation_space) == {"observation", "achieved_goal", "desired_goal"}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    assert not [w for w in caught if "likeme" in str(w.filename)], caught
    frame = env.render()
    cam = env.robot.camera
    assert frame.dtype == np.uint8 and frame.shape == (cam.height, cam.width, 3)


class _Shifted(gym.Wrapper):
    """check_env resets with its own fixed seeds; this moves them by ``shift``."""

    def __init__(self, env, shift):
        super().__init__(env)
        self.shift = shift

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=None if seed is None else seed + self.shift,
                              options=options)


@pytest.mark.slow
@pytest.mark.parametrize("make", [ScriptedRobot, LabRobot], ids=["scripted", "lab"])
def test_check_env_passes_on_20_seeds_on_every_conforming_robot(make):
    env = TabletopEnv(make, ask_cost=ASK_COST)
    assert env.max_steps == STEPS_PER_MOVE * (len(env.domain.states) - 1)
    for shift in range(20):
        check_env(_Shifted(env, 1000 * shift), skip_render_check=True)


def test_no_reset_starts_solved_and_the_default_horizon_fits_the_domain():
    env = TabletopEnv(LabRobot)
    assert env.max_steps == 8   # five states: four moves, each tried twice
    starts = set()
    for seed in range(30):
        _, info = env.reset(seed=seed)
        assert not info["is_success"] and info["state"] == info["start"]
        starts.add(info["start"])
    assert starts == set(env.domain.start_states)
    with pytest.raises(DataError, match="max_steps must be an integer >= 1, got 0"):
        TabletopEnv(LabRobot, max_steps=0)


def _episode(env, seed, action):
    obs, info = env.reset(seed=seed)
    out = env.step(action)
    return obs, info, out


def test_same_seed_same_episode(env):
    a = _episode(env, 11, 1)
    b = _episode(env, 11, 1)
    for x, y in ((a[0], b[0]), (a[2][0], b[2][0])):
        assert all(np.array_equal(x[k], y[k]) for k in x)
    assert a[1] == b[1] and a[2][1:] == b[2][1:]
    kinds = {env.reset(seed=s)[1]["kind"] for s in range(6)}
    assert len(kinds) > 1  # options not given are drawn from the seed


def test_options_fix_kind_start_goal_and_a_step_reaches_the_goal(env):
    d = env.domain
    obs, info = env.reset(seed=0, options={"kind": d.kinds[0], "start": d.start_states[0],
                                           "goal": d.goal_names[1]})
    assert (info["kind"], info["start"], info["goal"]) == (d.kinds[0], d.start_states[0],
                                                          d.goal_names[1])
    target = d.goals[d.goal_names[1]]
    assert obs["desired_goal"].argmax() == d.states.index(target)
    assert obs["achieved_goal"].argmax() == d.states.index(info["state"])
    ask = env.action_space.n - 1
    obs, reward, terminated, truncated, info = env.step(ask)
    assert info["asked"] and info["action"] == "ask"
    assert info["state"] == target and terminated and not truncated
    assert reward == pytest.approx(1 - ASK_COST)
    with pytest.raises(UnknownNameError, match="unknown kind 'teapot'; valid: "):
        env.reset(options={"kind": "teapot"})
    with pytest.raises(DataError, match="unknown reset option 'colour'; valid: kind, start"):
        env.reset(options={"colour": "red"})


def test_compute_reward_is_batched_as_her_needs(env):
    eye = np.eye(len(env.domain.states), dtype=np.float32)
    achieved = eye[[0, 1, 2, 0]]
    desired = eye[[0, 2, 2, 1]]
    infos = np.array([{"asked": False}, {"asked": True}, {"asked": True}, {"asked": False}])
    np.testing.assert_allclose(env.compute_reward(achieved, desired, infos),
                               [1, -ASK_COST, 1 - ASK_COST, 0])
    for i in range(4):
        assert env.compute_reward(achieved[i], desired[i], infos[i]) == \
            env.compute_reward(achieved, desired, infos)[i]
    assert env.compute_terminated(achieved, desired, infos).tolist() == [True, False, True,
                                                                          False]
    last = env.max_steps
    assert env.compute_truncated(achieved, desired, [{"steps": last}, {"steps": last - 1}] * 2
                                 ).tolist() == [True, False, True, False]


def test_the_reward_is_the_planners_costs(scripted):
    """The env's reward is likeme.core.Costs: reward on success, minus the action's cost or
    the ask's, minus fail when the steps run out unsolved."""
    d = scripted.domain.domain
    act = {d.actions[0]: 0.25}
    costs = Costs(reward=2.0, ask=0.5, fail=1.5, act_default=0.125, act=act)
    env = TabletopEnv(scripted, costs=costs, ask_cost=0.75, max_steps=3)
    assert env.costs.ask == 0.75 and env.costs.act == act and env.costs.fail == 1.5
    eye = np.eye(len(d.states), dtype=np.float32)
    achieved, desired = eye[[0, 1, 1, 0]], eye[[0, 1, 2, 1]]
    infos = [{"action": d.actions[0], "steps": 1}, {"action": "ask", "asked": True, "steps": 3},
             {"action": d.actions[1], "steps": 2}, {"action": d.actions[1], "steps": 3}]
    assert env.compute_reward(achieved, desired, infos).tolist() == [
        2.0 - 0.25, 2.0 - 0.75, -0.125, -0.125 - 1.5]
    assert TabletopEnv(scripted).costs == Costs(reward=1.0, fail=0.0)
    with pytest.raises(DataError, match="ask_cost: costs.ask = 3 exceeds"):
        TabletopEnv(scripted, ask_cost=3.0)


def test_frames_in_the_observation(scripted):
    env = TabletopEnv(scripted, frames=True, max_steps=2)
    obs, _ = env.reset(seed=2)
    assert obs["color"].shape == (scripted.camera.height, scripted.camera.width, 3)
    assert env.observation_space.contains(obs)
    _, _, terminated, truncated, info = env.step(0)
    assert truncated == (not terminated and info["steps"] >= 2)


def test_missing_gymnasium_names_the_extra():
    code = "import sys; sys.modules['gymnasium'] = None; import likeme.envs"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode != 0
    assert "install the 'gym' extra: pip install 'likeme[gym]'" in proc.stderr
