"""The value of information for right decisions (likeme.core.uncertainty.correct) and the batch rule
(likeme.core.uncertainty.objectives): P(choice right up to the tie) against Monte Carlo sampling of
the Beta posteriors, the close call targeted, and batches of distinct rows."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core import DataError
from likeme.core.uncertainty.correct import GRID, p_right
from likeme.core.uncertainty.objectives import check_objective, choose_trials, row_scores
from tests.one_decision import one_decision

SAMPLES = 200_000  # Monte Carlo draws: standard error < 0.0012 on a probability


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_p_right_matches_monte_carlo(seed):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.3, 12.0, size=4)
    b = rng.uniform(0.3, 12.0, size=4)
    tau, tie = float(rng.uniform(0.2, 0.8)), 0.05
    exact = p_right(a, b, tau=tau, tie=tie)
    theta = rng.beta(a, b, size=(SAMPLES, 4))
    best = np.maximum(theta.max(axis=1), tau)
    sampled = [*((theta[:, i] >= best - tie).mean() for i in range(4)),
               (tau >= best - tie).mean()]
    # Monte Carlo error (5 s.e.) plus the quadrature's (below one cell in x)
    assert np.abs(exact - sampled).max() < 5 * 0.0012 + 2.0 / GRID


def test_value_targets_the_close_call_and_batches_spread():
    # goal "right" from "left", tau 0.5: rows a and b both near the line, c certain to fail
    dom, counts, weights = one_decision([[5, 5], [6, 4], [40, 0]])
    kw = dict(prior=0.5, targets=np.array([1]), tau=0.5, weights=weights)
    score = row_scores(counts, objective="correct", **kw)
    assert score[0, 0, 0] > score[0, 0, 2] >= 0 and score[0, 0, 1] > score[0, 0, 2]
    assert score[0, 0, 2] < 1e-6 and np.all(score[0, 1] == 0)
    rows = np.zeros(dom.shape[:3], dtype=bool)
    rows[0, 0] = True
    two = choose_trials(counts, rows=rows, batch=2, **kw)
    assert sorted(two) == [(0, 0, 0), (0, 0, 1)]  # two rows, not one row twice
    assert choose_trials(counts, rows=rows, batch=4, **kw)[2:] == two  # round again
    fresh = counts.copy()
    fresh[0, 0, 2] = 0
    assert choose_trials(fresh, rows=rows, batch=4, **kw) == [(0, 0, 2)]  # first trials first


def test_objective_is_checked():
    assert check_objective("success") == "success"
    with pytest.raises(DataError, match="--objective must be one of success, correct"):
        check_objective("accuracy")
