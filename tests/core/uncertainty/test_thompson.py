"""Top-two allocation (likeme.core.uncertainty.thompson): the shares against a simulated top-two
Thompson sampler on the exact Beta posteriors, settled decisions draw nothing, an action
left at one failed trial keeps a share, and the scores depend only on the counts."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core.uncertainty.correct import GRID
from likeme.core.uncertainty.objectives import OBJECTIVES, choose_trials, row_scores
from likeme.core.uncertainty.thompson import best_probabilities, top_two_shares
from tests.one_decision import one_decision

SAMPLES = 50_000  # posterior draws: standard error < 0.0023 on a probability


@pytest.mark.parametrize("seed", [0, 1])
def test_shares_match_a_sampled_top_two_thompson_sampler(seed):
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(0.5, 8.0, size=3), rng.uniform(0.5, 8.0, size=3)
    tau, beta = float(rng.uniform(0.3, 0.6)), 0.25
    exact = top_two_shares(best_probabilities(a, b, tau=tau), beta=beta)
    arms = np.concatenate([rng.beta(a, b, size=(SAMPLES, 3)), np.full((SAMPLES, 1), tau)],
                          axis=1)
    leader = arms.argmax(axis=1)
    # the challenger: the leader of the next posterior draw whose leader differs
    pool = rng.beta(a, b, size=(SAMPLES * 8, 3))
    stream = np.concatenate([pool, np.full((len(pool), 1), tau)], axis=1).argmax(axis=1)
    challenger = np.empty(SAMPLES, dtype=np.int64)
    j = 0
    for i, lead in enumerate(leader):
        while stream[j % len(stream)] == lead:
            j += 1
        challenger[i] = stream[j % len(stream)]
        j += 1
    played = np.where(rng.random(SAMPLES) < beta, leader, challenger)
    sampled = np.bincount(played, minlength=4) / SAMPLES
    assert np.abs(exact - sampled).max() < 5 * 0.0023 + 2.0 / GRID
    assert exact.sum() == pytest.approx(1.0, abs=2.0 / GRID)


def test_an_action_left_at_one_failure_keeps_a_share_and_settled_ones_draw_nothing():
    # goal "right" from "left", tau 0.5: a failed its one trial, b 6 of 10, c 0 of 40
    dom, counts, weights = one_decision([[1, 0], [4, 6], [40, 0]])
    kw = dict(prior=0.5, targets=np.array([1]), tau=0.5, weights=weights)
    score = row_scores(counts, objective="thompson", **kw)
    assert score[0, 0, 0] > 0.05 and score[0, 0, 1] > 0.05
    assert score[0, 0, 2] < 1e-6 and np.all(score[0, 1] == 0)
    _, settled, _ = one_decision([[0, 60], [60, 0], [60, 0]])
    assert np.all(row_scores(settled, objective="thompson", **kw) < 1e-6)
    rows = np.zeros(dom.shape[:3], dtype=bool)
    rows[0, 0] = True
    picks = choose_trials(counts, rows=rows, objective="thompson", batch=2, **kw)
    assert sorted(picks) == [(0, 0, 0), (0, 0, 1)]
    assert choose_trials(counts.copy(), rows=rows, objective="thompson", batch=2, **kw) == picks
    assert "thompson" in OBJECTIVES
