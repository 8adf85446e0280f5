"""Tabletop: the Robot protocol end to end, determinism, faults, errors."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pytest

from likeme.base.errors import UnknownNameError, WorldError
from likeme.robot import FAILURES, Demonstrator, Robot
from likeme.spec import load_domain
from likeme.world import Tabletop

PAPER = load_domain(None)
STATES, ACTIONS = PAPER.domain.states, PAPER.domain.actions


@pytest.fixture(scope="module")
def table():
    """Its own Tabletop (not the session's): some tests here break the scene on purpose."""
    t = Tabletop()
    yield t
    t.close()


def test_is_a_robot_and_a_demonstrator(table):
    assert isinstance(table, Robot) and isinstance(table, Demonstrator)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["pear", "lemon", "chicken"])
def test_every_action_from_every_state_runs(table, kind):
    for i, state in enumerate(STATES):
        for j, action in enumerate(ACTIONS):
            table.reset({"o": (kind, state)}, seed=100 * i + j)
            assert table.state("o") == state
            out = table.act("o", action)
            assert out.final_state in STATES
            assert out.reason is None or out.reason in FAILURES
            assert out.completed == (out.reason is None)
            assert out.reason != "unstable"
            assert 0.0 < out.sim_seconds < 30.0 and out.wall_seconds > 0.0
            if state == "off_table":  # cannot pick up or push from off the table
                assert (out.final_state, out.reason) == ("off_table", "ik_failed")


def test_same_seed_same_outcome_bit_for_bit():
    runs = []
    for history in (False, True):
        t = Tabletop()
        if history:  # what ran before on the same instance must not matter
            t.reset({"a": ("lemon", "left"), "b": ("chicken", "right")}, seed=5)
            t.act("b", "push_off_table")
        t.reset({"a": ("lemon", "left"), "b": ("chicken", "right")}, seed=11)
        first = t.act("a", "push_right")
        second = t.act("b", "place_left")
        runs.append((first.final_state, first.reason, first.sim_seconds, second.final_state,
                     second.reason, second.sim_seconds, t.data.qpos.copy(), t.data.qvel.copy()))
    a, b = runs
    assert a[:6] == b[:6]
    assert np.array_equal(a[6], b[6]) and np.array_equal(a[7], b[7])


def test_reset_reuses_the_model_and_restores_nominal_materials(table):
    table.reset({"o": ("chicken", "left")}, seed=1)
    model = table.model
    body = model.body("o").id
    mass1 = model.body_mass[body]
    table.reset({"o": ("chicken", "left")}, seed=2)
    assert table.model is model and model.body_mass[body] != mass1
    table.reset({"o": ("chicken", "left")}, seed=1)
    assert model.body_mass[body] == mass1


def test_broken_scene_is_unstable(table):
    table.reset({"o": ("chicken", "left")}, seed=3)
    adr = table.model.joint("o").dofadr[0]
    table.data.qvel[adr + 3:adr + 6] = 5e3  # a violent spin, as from a penetration blow-up
    out = table.act("o", "push_right")
    assert out.reason == "unstable" and not out.completed


def test_nan_state_is_unstable(table):
    table.reset({"o": ("pear", "right")}, seed=3)
    table.data.qpos[table.model.joint("o").qposadr[0]] = np.nan
    assert table.act("o", "place_left").reason == "unstable"


def test_bad_names_raise_one_line_errors(table):
    with pytest.raises(UnknownNameError, match="banana"):
        table.reset({"o": ("banana", "left")})
    with pytest.raises(UnknownNameError, match="floor"):
        table.reset({"o": ("pear", "floor")})
    table.reset({"o": ("pear", "left")}, seed=0)
    with pytest.raises(UnknownNameError, match="jump"):
        table.act("o", "jump")
    with pytest.raises(UnknownNameError, match="x9"):
        table.act("x9", "push_left")
    with pytest.raises(WorldError):
        Tabletop().act("o", "push_left")


def test_frames_show_objects_in_depth(table):
    table.reset({"o": ("chicken", "left"), "p": ("pear", "right")}, seed=5)
    frame, background = table.observe(), table.observe_background()
    assert frame.color.shape == (480, 640, 3) and frame.color.dtype == np.uint8
    assert frame.depth.shape == (480, 640) and frame.depth.dtype == np.uint16
    both = (frame.depth > 0) & (background.depth > 0)
    nearer = both & (background.depth.astype(int) - frame.depth.astype(int) > 15)
    assert nearer.sum() > 300  # two objects, each well over 0.3 % of the table
    assert table.camera.width == 640


def test_demonstration_moves_the_object(table):
    table.reset({"o": ("pear", "left")}, seed=4)
    frames = table.demonstrate("o", motion="push", target="right")
    assert len(frames) > 3 and table.state("o") == "right"
    with pytest.raises(UnknownNameError):
        table.demonstrate("o", motion="throw", target="left")
