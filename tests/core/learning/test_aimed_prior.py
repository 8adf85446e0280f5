"""The aimed prior: its pseudo-counts against a brute-force evidence grid, its shape, and
the chooser's Beta fields with row pseudo-counts against the symmetric path."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import gammaln

from likeme.core import Domain
from likeme.core.learning.aimed_prior import aimed_pseudocounts, aims
from likeme.core.learning.empirical_bayes import PRIOR_RANGE
from likeme.core.uncertainty.value import beta_fields, row_values


def _counts(seed: int) -> np.ndarray:
    d = Domain.default()
    rng = np.random.default_rng(seed)
    c = rng.multinomial(6, [0.5, 0.3, 0.2], size=d.shape[:3])
    c[:, :, 0] = 0  # an action never tried
    return c


def test_aims_follow_the_mimic_table():
    d = Domain.default()
    aim = aims(d)
    for motion in d.motions:
        for final in d.states:
            assert aim[d.index("action", d.mimic(motion=motion, final=final))] == \
                d.index("state", final)


def _pools(aim: np.ndarray, n_states: int) -> tuple[np.ndarray, np.ndarray]:
    """(K, S, A) masks of the rows aiming elsewhere and of those aiming at their own state,
    written out cell by cell."""
    shape = (len(Domain.default().kinds), n_states, len(aim))
    elsewhere, here = np.zeros(shape, dtype=bool), np.zeros(shape, dtype=bool)
    for a, t in enumerate(aim):
        for s in range(n_states):
            (here if s == t else elsewhere)[:, s, a] = t >= 0
    return elsewhere, here


def _check_pool(counts, prior, rows_mask, aim, own: bool) -> None:
    """One strength for the pool, the Laplace rate of reaching the aim as its shape, and
    the strength of highest exact evidence on a brute-force grid."""
    s_dim = counts.shape[-1]
    rows, alpha = counts[rows_mask].astype(float), prior[rows_mask]
    strength = alpha.sum(axis=-1)
    assert np.allclose(strength, strength[0])  # one strength for every row of the pool
    hits = sum(counts[:, s, a, t].sum() for a, t in enumerate(aim) for s in range(s_dim)
               if (s == t) == own)
    mu = (hits + 1) / (counts.sum(axis=-1)[rows_mask].sum() + 2)
    shape = alpha / strength[:, None]
    assert np.allclose(np.sort(np.unique(np.round(shape, 12))),
                       np.sort([mu, (1 - mu) / (s_dim - 1)]))

    def evidence(lam):  # the Dirichlet-multinomial evidence, written out row by row
        a = lam * shape
        return sum(gammaln(a_r.sum()) - gammaln(c_r.sum() + a_r.sum())
                   + np.sum(gammaln(c_r + a_r) - gammaln(a_r))
                   for c_r, a_r in zip(rows, a, strict=True) if c_r.sum())

    grid = np.exp(np.linspace(np.log(PRIOR_RANGE[0]), np.log(PRIOR_RANGE[1]), 400))
    best = max(evidence(v) for v in grid)
    assert evidence(strength[0]) >= best - 1e-9


@pytest.mark.parametrize("seed", [0, 1])
def test_strength_maximises_the_exact_evidence_on_a_brute_force_grid(seed):
    counts, aim = _counts(seed), aims(Domain.default())
    prior = aimed_pseudocounts(counts, aim, base=0.5)
    elsewhere, _ = _pools(aim, counts.shape[-1])
    assert np.all(prior[~elsewhere] == 0.5)
    _check_pool(counts, prior, elsewhere, aim, own=False)


def test_the_stay_pool_is_fitted_on_its_own_and_leaves_the_other_rows_alone():
    counts, aim = _counts(4), aims(Domain.default())
    elsewhere, here = _pools(aim, counts.shape[-1])
    without = aimed_pseudocounts(counts, aim, base=0.5)
    prior = aimed_pseudocounts(counts, aim, base=0.5, stay=True)
    assert np.array_equal(prior[elsewhere], without[elsewhere])
    assert np.all(prior[~(elsewhere | here)] == 0.5)
    _check_pool(counts, prior, here, aim, own=True)
    assert not np.allclose(prior[here], 0.5)
    # rows that always stay: the pool puts nearly all their belief on staying
    stays = counts.copy()
    stays[here] = 0
    for a, t in enumerate(aim):
        stays[:, t, a, t] = 3 if t >= 0 else 0
    pseudo = aimed_pseudocounts(stays, aim, base=0.5, stay=True)[here]
    assert np.array_equal(pseudo.argmax(axis=-1), np.argwhere(here)[:, 1])  # its own state
    assert np.all(pseudo.max(axis=-1) > 10 * (pseudo.sum(axis=-1) - pseudo.max(axis=-1)))


def test_no_aimed_trial_keeps_the_base_prior():
    counts = np.zeros(Domain.default().shape, dtype=np.int64)
    assert np.all(aimed_pseudocounts(counts, aims(Domain.default()), base=0.5) == 0.5)


def test_row_pseudo_counts_equal_to_a_scalar_give_the_scalar_numbers():
    counts = _counts(2)
    targets = np.arange(counts.shape[-1])
    weights = np.ones(counts.shape[:2] + (len(targets),))
    for got, want in zip(beta_fields(counts, prior=np.full(counts.shape, 0.5), targets=targets),
                         beta_fields(counts, prior=0.5, targets=targets), strict=True):
        assert np.array_equal(got, want)
    a = row_values(counts, prior=np.full(counts.shape, 0.5), targets=targets, tau=0.5,
                   weights=weights)
    b = row_values(counts, prior=0.5, targets=targets, tau=0.5, weights=weights)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_a_model_with_the_aimed_prior_is_the_posterior_mean_of_its_pseudo_counts(tmp_path):
    from scipy.special import betaincinv

    from likeme.core import Model
    from likeme.core.learning.model import load_model

    d = Domain.default()
    counts = _counts(3)
    model = Model.from_counts(counts, d, "aimed")
    pseudo = aimed_pseudocounts(counts, aims(d), base=0.0)
    assert np.array_equal(model.transitions.pseudo_counts_, pseudo)
    total = counts.sum(axis=-1, keepdims=True) + pseudo.sum(axis=-1, keepdims=True)
    want = np.where(total > 0, (counts + pseudo) / np.where(total > 0, total, 1), 0.0)
    assert np.allclose(model.transitions.probs_, want, rtol=0, atol=1e-15)
    assert Model.from_counts(counts, d, 0.0).transitions.pseudo_counts_ is None
    # the credible bound is the Beta quantile of the plan action's own row
    goals, lower = model.goals, model.goals.plan_p_lower(0.9)
    targets = goals.targets_
    for k, s, g in [(0, 0, 1), (1, 1, 2), (2, 0, 2)]:
        a = goals.plan_action_[k, s, g]
        if a < 0 or not goals.reachable_[k, s, g]:
            continue
        row = counts[k, s, a] + pseudo[k, s, a]
        t = targets[g]
        assert lower[k, s, g] == pytest.approx(betaincinv(row[t], row.sum() - row[t], 0.1),
                                               abs=1e-9)
    model.save(tmp_path / "m.json")
    again = load_model(tmp_path / "m.json")
    assert again.prior == "aimed"
    assert np.array_equal(again.transitions.probs_, model.transitions.probs_)


def test_one_trial_per_row_says_nothing_about_the_strength_so_the_pool_is_trusted():
    d = Domain.default()
    counts, aim = _counts(5), aims(d)
    counts = (counts > 0).astype(np.int64) * np.eye(counts.shape[-1], dtype=np.int64)[
        np.argmax(counts, axis=-1)]  # at most one trial per row
    prior = aimed_pseudocounts(counts, aim, base=0.5, stay=True)
    for pool in _pools(aim, counts.shape[-1]):
        assert np.allclose(prior[pool].sum(axis=-1), PRIOR_RANGE[1])
