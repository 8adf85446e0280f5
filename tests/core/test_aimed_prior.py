"""The aimed prior: its pseudo-counts against a brute-force evidence grid, its shape, and
the chooser's Beta fields with row pseudo-counts against the symmetric path."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import gammaln

from likeme.core import Domain
from likeme.core.aimed_prior import aimed_pseudocounts, aims
from likeme.core.empirical_bayes import PRIOR_RANGE
from likeme.core.value import beta_fields, row_values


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


@pytest.mark.parametrize("seed", [0, 1])
def test_strength_maximises_the_exact_evidence_on_a_brute_force_grid(seed):
    d = Domain.default()
    counts, aim = _counts(seed), aims(d)
    prior = aimed_pseudocounts(counts, aim, base=0.5)
    s_dim = counts.shape[-1]
    aimed = np.zeros(counts.shape[:3], dtype=bool)
    for a, t in enumerate(aim):
        aimed[:, :, a] = True
        aimed[:, t, a] = False  # aimed where it already is
    assert np.all(prior[~aimed] == 0.5)
    rows, alpha = counts[aimed].astype(float), prior[aimed]
    strength = alpha.sum(axis=-1)
    assert np.allclose(strength, strength[0])  # one strength for every aimed row
    hits = sum(counts[:, s, a, t].sum() for a, t in enumerate(aim) for s in range(s_dim)
               if s != t)
    mu = (hits + 1) / (counts.sum(axis=-1)[aimed].sum() + 2)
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
    from likeme.core.model import load_model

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
