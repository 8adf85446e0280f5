"""The shared prior across kinds: its evidence against a direct sum over trial sequences,
its posterior against the evidence ratio and Monte Carlo, its fitted strength against a
grid, and a model with it saved and loaded."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, Model, load_model
from likeme.core.learning.empirical_bayes import PRIOR_RANGE
from likeme.core.learning.shared_prior import (
    MEAN_PSEUDO,
    SHARED,
    fit_shared,
    kind_means,
    shared_log_evidence,
)
from tests.core.learning.polya import polya_log

SMALL = (3, 2, 2, 3)  # kinds, states, actions, next states

def _direct_evidence(counts: np.ndarray, strength: np.ndarray,
                     similarity: np.ndarray | None = None) -> float:
    """The shared evidence written out kind by kind, row by row (``strength`` per action)."""
    k_n, s_n, a_n, t_n = counts.shape
    w = np.ones((k_n, k_n)) if similarity is None else similarity
    total = 0.0
    for k in range(k_n):
        for s in range(s_n):
            for a in range(a_n):
                others = [j for j in range(k_n) if j != k and w[k, j] > 0
                          and counts[j, s, a].sum() > 0]
                if not others or counts[k, s, a].sum() == 0:
                    continue
                pool = sum(w[k, j] * counts[j, s, a] for j in others)
                mean = (pool + MEAN_PSEUDO) / (pool.sum() + t_n * MEAN_PSEUDO)
                total += polya_log(counts[k, s, a], strength[a] * mean)
    return total


tables = st.lists(st.integers(0, 4), min_size=int(np.prod(SMALL)),
                  max_size=int(np.prod(SMALL))).map(lambda v: np.array(v).reshape(SMALL))


strengths = st.lists(st.floats(0.01, 50.0), min_size=SMALL[2],
                     max_size=SMALL[2]).map(np.array)


@settings(max_examples=40, deadline=None)
@given(counts=tables, strength=strengths)
def test_evidence_is_the_direct_sum_over_sequences(counts, strength):
    assert shared_log_evidence(counts, strength) == pytest.approx(
        _direct_evidence(counts, strength), rel=1e-9, abs=1e-9)


@settings(max_examples=30, deadline=None)
@given(counts=tables, strength=strengths,
       weights=st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.0]), min_size=9, max_size=9))
def test_weighted_evidence_is_the_direct_sum(counts, strength, weights):
    w = np.array(weights).reshape(3, 3)
    assert shared_log_evidence(counts, strength, similarity=w) == pytest.approx(
        _direct_evidence(counts, strength, w), rel=1e-9, abs=1e-9)


@settings(max_examples=30, deadline=None)
@given(counts=tables)
def test_posterior_mean_is_the_evidence_ratio(counts):
    """P(next trial reaches t | counts) of the hierarchical model, by enumeration (the
    ratio of sequence probabilities), is the posterior Dirichlet's mean."""
    prior = fit_shared(counts)
    pseudo = prior.pseudocounts(base=0.0)
    for idx in np.argwhere(prior.active_):
        k, s, a = idx
        row, alpha = counts[k, s, a], pseudo[k, s, a]
        base = polya_log(row, alpha)
        for t in range(SMALL[-1]):
            more = row.copy()
            more[t] += 1
            ratio = math.exp(polya_log(more, alpha) - base)
            assert ratio == pytest.approx((row[t] + alpha[t]) / (row.sum() + alpha.sum()),
                                          rel=1e-9)


@settings(max_examples=25, deadline=None)
@given(counts=tables)
def test_fitted_strength_beats_a_grid(counts):
    """Each action's strength against a grid of its own, the others held."""
    prior = fit_shared(counts)
    fitted = np.nan_to_num(prior.strength_, nan=1.0)
    best = shared_log_evidence(counts, fitted)
    for a in range(SMALL[2]):
        for lam in np.geomspace(*PRIOR_RANGE, 121):
            other = fitted.copy()
            other[a] = lam
            assert best >= shared_log_evidence(counts, other) - 1e-6  # TOLERANCE in log λ


def test_a_kinds_mean_ignores_its_own_counts():
    rng = np.random.default_rng(0)
    c = rng.integers(0, 6, size=SMALL)
    changed = c.copy()
    changed[1] = rng.integers(0, 30, size=SMALL[1:])
    m0, _ = kind_means(c)
    m1, _ = kind_means(changed)
    assert np.array_equal(m0[1], m1[1])
    assert not np.array_equal(m0[0], m1[0])


def test_rows_no_other_kind_tried_keep_the_base():
    c = np.zeros(SMALL, dtype=np.int64)
    c[0, 0, 0] = [5, 1, 0]
    c[1, 0, 0] = [4, 0, 1]
    prior = fit_shared(c)
    pseudo = prior.pseudocounts(base=0.25)
    assert prior.informed_[2, 0, 0] and prior.informed_[0, 0, 0]
    assert not prior.informed_[:, 1].any() and not prior.informed_[:, 0, 1].any()
    assert np.all(pseudo[:, 1] == 0.25)
    assert pseudo[2, 0, 0].sum() == pytest.approx(prior.strength_[0])
    assert np.isnan(prior.strength_[1])


def test_kinds_that_agree_share_more_than_kinds_that_differ():
    agree = np.zeros(SMALL, dtype=np.int64)
    agree[:, :, :] = [18, 1, 1]
    differ = agree.copy()
    differ[1, :, :] = [1, 18, 1]
    assert (fit_shared(agree).strength_ > 10 * fit_shared(differ).strength_).all()


def _model(prior: object) -> Model:
    d = Domain.default()
    rng = np.random.default_rng(3)
    c = rng.multinomial(10, [0.7, 0.2, 0.1], size=d.shape[:3])
    c[2] = 0  # a kind never tried: its rows come from the others
    return Model.from_counts(c, d, prior)


def test_a_new_kind_decides_from_the_others():
    model = _model(SHARED)
    tm = model.transitions
    assert tm.explored_[2].all() and tm.counts_[2].sum() == 0
    assert np.allclose(tm.probs_.sum(axis=-1), 1.0)
    alone = _model(0.0)
    assert not alone.transitions.explored_[2].any()


def test_the_credible_bound_is_the_dirichlet_posteriors_quantile():
    """Monte Carlo over the row's Dirichlet posterior against the exact Beta bound."""
    model = _model(SHARED)
    g = model.goals
    tm = model.transitions
    k, s, goal = 2, 0, 1
    a, target = g.plan_action_[k, s, goal], g.targets_[goal]
    alpha = tm.counts_[k, s, a] + tm.pseudo_counts_[k, s, a]
    draws = np.random.default_rng(0).dirichlet(alpha, size=200_000)[:, target]
    assert g.plan_p_lower(0.9)[k, s, goal] == pytest.approx(np.quantile(draws, 0.1),
                                                            abs=0.004)
    assert g.plan_p_success_[k, s, goal] == pytest.approx(draws.mean(), abs=0.002)


def test_a_shared_model_file_is_version_2_and_loads(tmp_path):
    model = _model(SHARED)
    model.save(tmp_path / "m.json")
    again = load_model(tmp_path / "m.json")
    assert model.to_dict()["version"] == 2 and again.prior == SHARED
    assert np.array_equal(again.transitions.probs_, model.transitions.probs_)
    assert _model(0.0).to_dict()["version"] == 1


def test_one_trial_a_row_says_nothing_so_the_prior_stays_out():
    c = np.zeros(SMALL, dtype=np.int64)
    c[:, :, 0, 0] = 1  # every kind one trial of each row of action 0
    prior = fit_shared(c)
    assert prior.informed_[:, :, 0].all() and not prior.active_.any()
    assert np.isnan(prior.strength_).all()
    assert np.all(prior.pseudocounts(base=0.5) == 0.5)
