"""Objects laid by the robot's own actions (``[scene] lay_with``): every object ends in the
state asked for, where the robot's pushes leave objects (not only where the spawn area
puts them), seeded bit for bit; without the key, reset spawns exactly as before."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import tomllib
from pathlib import Path

import numpy as np
import pytest

from likeme.spec import parse_domain
from likeme.world import Tabletop

FOUR = Path(__file__).resolve().parents[2] / "examples" / "domains" / "four-regions.toml"
SEEDS = (0, 1, 2)
STATE = "centre"  # a band 0.2 m wide whose spawn area is its middle 6 cm


def _spec(lay: bool):
    d = tomllib.loads(FOUR.read_text())
    if not lay:
        d.pop("scene")
    return parse_domain(d, where="laid" if lay else "spawned")


@pytest.fixture(scope="module")
def scenes():
    """(laid, seed) -> (state, qpos, (x, y, upright)) of a pear put in STATE; seed "again"
    repeats the first seed."""
    out = {}
    for lay in (True, False):
        table = Tabletop(domain=_spec(lay))
        for seed in (*SEEDS, "again"):
            table.reset({"o": ("pear", STATE)}, seed=SEEDS[0] if seed == "again" else seed)
            body = table.model.body("o").id
            upright = float(table.data.xmat[body][8])  # the body's z axis, up
            out[lay, seed] = (table.state("o"), table.data.qpos.copy(),
                              (*table.data.xipos[body][:2], upright))
        table.close()
    return out


def test_the_domain_file_names_the_pushes():
    assert _spec(True).lay_with == ("push_left", "push_centre", "push_right")
    assert _spec(False).lay_with == ()


def test_a_laid_object_is_in_its_state(scenes):
    assert all(state == STATE for state, _, _ in scenes.values())


def test_laid_objects_lie_where_pushes_leave_them(scenes):
    span = _spec(False).regions[STATE].spawn.y

    def outside(pose):  # fallen over, or beyond the spawn area by more than settling moves it
        x, y, upright = pose
        return upright < 0.5 or y < min(span) - 0.02 or y > max(span) + 0.02

    assert not any(outside(scenes[False, s][2]) for s in SEEDS)
    assert any(outside(scenes[True, s][2]) for s in SEEDS)


def test_seeded_bit_for_bit(scenes):
    for lay in (True, False):
        assert np.array_equal(scenes[lay, SEEDS[0]][1], scenes[lay, "again"][1])
    assert not np.array_equal(scenes[True, SEEDS[0]][1], scenes[False, SEEDS[0]][1])
