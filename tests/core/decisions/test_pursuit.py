"""Goal inference over plans: at H = 1 the paper's likelihood; at H > 1 equal to enumerating
every trajectory of the robot pursuing the goal; a two-region demonstration is explained."""

from __future__ import annotations

import functools
import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, Model, learn
from likeme.core.decisions.pursuit import pursuit_likelihood
from tests.core.core_strategies import models

FAST = settings(max_examples=40, deadline=None, derandomize=True)


def _brute(p: np.ndarray, t: int, horizon: int, i: int) -> np.ndarray:
    """P(end state | start i) by walking every action and outcome sequence."""
    n_s, n_a = p.shape[0], p.shape[1]

    @functools.cache
    def r(s: int, h: int) -> float:  # P(reach t within h | s, the pursuit policy)
        if s == t:
            return 1.0
        if h == 0:
            return 0.0
        reach = [sum(p[s, a, j] * r(j, h - 1) for j in range(n_s)) for a in range(n_a)]
        z = sum(reach)
        return sum(x * x for x in reach) / z if z > 0 else 0.0

    def step(s: int, h: int) -> list[float]:  # P(action) with h steps left
        reach = [sum(p[s, a, j] * r(j, h - 1) for j in range(n_s)) for a in range(n_a)]
        z = sum(reach)
        return [x / z if z > 0 else 0.0 for x in reach]

    def end(s: int, h: int, first: bool) -> np.ndarray:
        out = np.zeros(n_s)
        if not first and (s == t or h == 0 or r(s, h) == 0):
            out[s] = 1.0
            return out
        for a, pa in enumerate(step(s, h)):
            for j in range(n_s):
                if pa * p[s, a, j] > 0:
                    out += pa * p[s, a, j] * end(j, h - 1, False)
        return out

    return end(i, horizon, True)


@FAST
@given(models(max_states=3, max_actions=3))
def test_one_step_is_the_papers_likelihood(model):
    probs = model.transitions.probs_
    got = pursuit_likelihood(probs, np.array(model.domain.targets()), 1)
    np.testing.assert_allclose(got, model.goals.goal_likelihoods(), rtol=1e-12, atol=1e-15)


@FAST
@given(models(max_states=3, max_actions=2), st.integers(2, 3))
def test_several_steps_equal_enumeration(model, horizon):
    probs = model.transitions.probs_
    targets = model.domain.targets()
    got = pursuit_likelihood(probs, np.array(targets), horizon)
    for k, i, g in itertools.product(range(probs.shape[0]), range(probs.shape[1]),
                                     range(len(targets))):
        np.testing.assert_allclose(got[k, i, :, g], _brute(probs[k], targets[g], horizon, i),
                                   atol=1e-12)


def test_paper_data_one_step_exact_goal_posterior():
    model = learn("gambit")
    lik = pursuit_likelihood(model.transitions.probs_, np.array(model.domain.targets()), 1)
    np.testing.assert_allclose(lik, model.goals.goal_likelihoods(), rtol=1e-12)


def test_two_region_demonstration_is_explained_with_two_steps():
    # Pushes stop at the next region: left -> centre -> right. A human who slid the object
    # from left to right in one motion is explained by goal "right" only with H >= 2.
    dom = Domain(states=["left", "centre", "right"], actions=["push_left", "push_right"],
                 kinds=["box"])
    counts = np.zeros(dom.shape, dtype=np.int64)
    counts[0, 0, 1, 1] = 8   # left, push_right -> centre
    counts[0, 0, 1, 0] = 2
    counts[0, 1, 1, 2] = 9   # centre, push_right -> right
    counts[0, 1, 1, 1] = 1
    counts[0, 1, 0, 0] = 10  # centre, push_left -> left
    counts[0, 2, 0, 1] = 10  # right, push_left -> centre
    model = Model.from_counts(counts, dom)
    targets = np.array(dom.targets())
    one = pursuit_likelihood(model.transitions.probs_, targets, 1)
    two = pursuit_likelihood(model.transitions.probs_, targets, 2)
    assert one[0, 0, 2].sum() == 0  # nothing in one step ends in right
    assert two[0, 0, 2].argmax() == 2 and two[0, 0, 2, 2] == np.float64(0.8 * 0.9)
