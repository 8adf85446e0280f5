"""The model's own uncertainty: exact Beta marginals of the Dirichlet row posteriors,
checked against Monte Carlo sampling of the Dirichlet, and the prior-0 path against the
paper's numbers."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import DataError, Model, decide, evaluate, learn
from likeme.core.uncertainty.posterior import beta_lower, beta_mean, beta_params, check_confidence
from tests.core.core_strategies import models

MC_SAMPLES = 200_000  # Dirichlet draws per row: the CDF at the bound has s.e. <= 0.0011
MC_MARGIN = 0.006     # > 5 standard errors: never flickers, still catches a wrong quantile


@pytest.mark.parametrize("bad", [0, 1, 1.5, -0.1, "x", float("nan")])
def test_confidence_outside_the_open_interval_is_refused(bad):
    with pytest.raises(DataError, match="--confidence"):
        check_confidence(bad, flag="--confidence")


@pytest.mark.parametrize(("counts", "prior"), [
    ([7, 3, 0], 1.0), ([10, 0, 0], 1.0), ([1, 0, 0], 0.5), ([24, 16, 0], 0.0),
    ([2, 5, 9, 1], 2.0), ([0, 0, 0], 1.0)])
@pytest.mark.parametrize("confidence", [0.8, 0.95])
def test_lower_bound_matches_monte_carlo_of_the_dirichlet(counts, prior, confidence):
    alpha = np.asarray(counts, float) + prior
    rng = np.random.default_rng(12)
    positive = alpha > 0
    draws = np.zeros((MC_SAMPLES, len(alpha)))
    draws[:, positive] = rng.dirichlet(alpha[positive], size=MC_SAMPLES)
    a, b = beta_params(np.asarray(counts), prior)
    lower = beta_lower(a, b, confidence)
    mean = beta_mean(a, b)
    for s in range(len(alpha)):
        theta = draws[:, s]
        if 0 < a[s] and 0 < b[s]:
            assert abs(np.mean(theta <= lower[s]) - (1 - confidence)) < MC_MARGIN
        assert abs(theta.mean() - mean[s]) < MC_MARGIN
        assert lower[s] <= mean[s] + 1e-12  # a level >= 0.5 bound never exceeds the mean


def test_point_masses_and_missing_posteriors_are_exact():
    a, b = beta_params(np.array([[10, 0, 0], [0, 0, 0]]), 0.0)
    lower = beta_lower(a, b, 0.9)
    assert lower.tolist() == [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    assert beta_mean(a, b).tolist() == [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]


@settings(max_examples=40, deadline=None)
@given(models(), st.sampled_from([0.9, 0.99]))
def test_plan_beta_mean_is_the_models_success_and_bounds_sit_below(model, confidence):
    # at a low level the bound (a high quantile) may pass the mean of a skewed Beta, e.g.
    # Beta(6, 1) at 0.6; at 0.9 it stays below for the priors the models use (0, 0.5, 2)
    gm = model.goals
    a, b = gm.plan_beta_
    assert np.array_equal(beta_mean(a, b), gm.plan_p_success_) or np.allclose(
        beta_mean(a, b), gm.plan_p_success_, rtol=1e-12, atol=0)
    lower = gm.plan_p_lower(confidence)
    assert np.all(lower <= gm.plan_p_success_ + 1e-12)
    assert np.all(lower[~gm.reachable_] == 0)


def test_plan_bound_of_a_decision_matches_monte_carlo():
    model = learn("gambit", prior=1.0)
    d = decide(model, kind="lemon", initial="left", final="off_table", confidence=0.9)
    k, s, a = (model.domain.index("kind", "lemon"), model.domain.index("state", "left"),
               model.domain.index("action", d.action))
    alpha = model.counts[k, s, a] + 1.0
    draws = np.random.default_rng(3).dirichlet(alpha, size=MC_SAMPLES)
    theta = draws[:, model.domain.index("state", "off_table")]
    assert abs(np.mean(theta <= d.p_lower) - 0.1) < MC_MARGIN
    assert d.p_success == pytest.approx(theta.mean(), abs=MC_MARGIN)


def test_prior_zero_without_confidence_is_todays_numbers():
    model = learn("gambit")
    rates = evaluate(model)
    assert rates["pear"]["place"]["goal_based"] == pytest.approx(0.675)
    assert rates["pear"]["push"]["interactive"] == pytest.approx(0.825)
    assert evaluate(model, confidence=None) == rates
    d = decide(model, kind="pear", initial="right", final="left")
    assert (d.action, d.p_success, d.reason, d.p_lower, d.confidence) == (
        "push_left", pytest.approx(0.4), "uncertain", None, None)
    batch = model.goals.decide_all(tau=0.5)
    assert batch.p_lower is None and batch.at_initial("p_lower") is None
    assert not np.any(batch.reason == 4)  # no "unsure" without a confidence


def test_unsure_separates_from_uncertain():
    # 3/3 successes: mean (3+1)/(3+3) = 0.67 clears 0.5; its 90 % lower bound does not
    dom_model = learn("gambit", prior=1.0)
    counts = np.zeros_like(dom_model.counts)
    d = dom_model.domain
    k, s = d.index("kind", "pear"), d.index("state", "left")
    counts[k, s, :, d.index("state", "left")] = 4  # every action tried: the object stays
    counts[k, s, d.index("action", "push_right")] = 0
    counts[k, s, d.index("action", "push_right"), d.index("state", "right")] = 3
    counts[k, s, d.index("action", "push_left"), d.index("state", "off_table")] = 1
    counts[k, s, d.index("action", "push_left"), d.index("state", "left")] = 4
    model = Model.from_counts(counts, d, prior=1.0)
    unsure = decide(model, kind="pear", initial="left", final="right", confidence=0.9)
    assert unsure.reason == "unsure" and unsure.ask_human
    assert unsure.p_success >= 0.5 > unsure.p_lower
    plain = decide(model, kind="pear", initial="left", final="right")
    assert plain.reason == "confident" and plain.p_success == unsure.p_success
    risky = decide(model, kind="pear", initial="left", final="off_table", confidence=0.9)
    assert risky.reason == "uncertain" and risky.p_success < 0.5


@settings(max_examples=40, deadline=None)
@given(models(), st.sampled_from([0.0, 0.3, 0.5, 0.8]), st.sampled_from([0.7, 0.95]))
def test_single_and_batched_decisions_agree_with_confidence(model, tau, confidence):
    batch = model.goals.decide_all(tau=tau, confidence=confidence)
    dom = model.domain
    reasons = batch.at_initial("reason")
    lowers = batch.at_initial("p_lower")
    for k, kind in enumerate(dom.kinds):
        for i, initial in enumerate(dom.states):
            for f, final in enumerate(dom.states):
                d = decide(model, kind=kind, initial=initial, final=final, tau=tau,
                           confidence=confidence)
                assert d.reason == batch.reasons[reasons[k, i, f]]
                assert d.p_lower == pytest.approx(lowers[k, i, f], abs=1e-12)
                if d.reason in ("confident", "unsure"):
                    assert d.p_success >= tau
                    assert (d.reason == "unsure") == (d.p_lower < tau)


@given(st.floats(0, 1), st.floats(0, 1), st.floats(0, 1), st.booleans(), st.booleans())
def test_the_act_or_ask_seam_takes_the_bound(p, lower, tau, reachable, explored):
    from likeme.core import REASONS, act_or_ask

    code = act_or_ask(p, tau=tau, reachable=reachable, explored=explored, lower=lower)
    plain = act_or_ask(p, tau=tau, reachable=reachable, explored=explored)
    expected = "unsure" if REASONS[plain] == "confident" and lower < tau else REASONS[plain]
    assert isinstance(code, int) and REASONS[code] == expected
    arr = act_or_ask(np.array([p, p]), tau=tau, reachable=np.array([reachable] * 2),
                     explored=np.array([explored] * 2), lower=np.array([lower, 1.0]))
    assert REASONS[int(arr[0])] == expected and REASONS[int(arr[1])] == REASONS[plain]
