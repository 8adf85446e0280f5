"""Seeded statistics of the six skills: physics, not dice, makes the paper's behaviour.

Each rate pools both directions (left -> right and right -> left), 30 trials a direction.
Measured on these seeds: chicken place 0.87, push 0.92; pear place 0.22, push 0.75; lemon
place 0.58, push 0.55. Every threshold (and every lemon-chicken gap) is at least 3 binomial
standard deviations from the measured rate.
"""

import numpy as np
import pytest

from likeme.world import Tabletop
from likeme.world.skills import SIGMA_XY, perceive, state_of

TRIALS = {"place": 30, "push": 30}  # per direction


def _rate(table: Tabletop, kind: str, motion: str, seed: int) -> float:
    wins = 0
    for d, (src, dst) in enumerate((("left", "right"), ("right", "left"))):
        for t in range(TRIALS[motion]):
            table.reset({"o": (kind, src)}, seed=seed + 1000 * d + t)
            wins += table.act("o", f"{motion}_{dst}").final_state == dst
    return wins / (2 * TRIALS[motion])


@pytest.fixture(scope="module")
def rates():
    table = Tabletop()
    return {(k, m): _rate(table, k, m, seed=900_000 + 10_000 * i)
            for i, (k, m) in enumerate((k, m) for k in ("pear", "lemon", "chicken")
                                       for m in ("place", "push"))}


@pytest.mark.slow
def test_chicken_place_and_push_mostly_succeed(rates):
    assert rates["chicken", "place"] >= 0.6
    assert rates["chicken", "push"] >= 0.7


@pytest.mark.slow
def test_pear_place_rarely_succeeds_but_push_usually_does(rates):
    assert rates["pear", "place"] <= 0.4
    assert rates["pear", "push"] >= 0.5


@pytest.mark.slow
def test_lemon_is_worse_than_chicken_at_both(rates):
    assert rates["lemon", "place"] < rates["chicken", "place"]
    assert rates["lemon", "push"] < rates["chicken", "push"]


def test_perceived_pose_is_noisy_around_the_truth():
    table = Tabletop()
    table.reset({"o": ("chicken", "left")}, seed=1)
    body = table.model.body("o").id
    rng = np.random.default_rng(0)
    centres = np.array([perceive(table.model, table.data, body, rng)[0] for _ in range(400)])
    err = centres - table.data.xpos[body][:2]
    assert np.all(np.abs(err.mean(axis=0)) < 0.003)
    assert np.all(np.abs(err.std(axis=0) - SIGMA_XY) < 0.002)
    assert state_of(table.data, body, table.domain) == "left"
