"""The mode model: an L2 softmax regression, against scikit-learn and the data it fits."""

from __future__ import annotations

import json

import numpy as np
import pytest
from sklearn.linear_model import LogisticRegression

from likeme.continuous.logit import (
    L2S,
    SoftmaxModes,
    _hessian,
    _penalty,
    _softmax,
    features,
    fit_softmax,
)
from likeme.continuous.modes import ModeModel
from likeme.continuous.store import KEY, load_continuous


def _reach_data(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Inputs in the unit cube; mode 1 ("dropped") more likely the farther the target."""
    rng = np.random.default_rng(seed)
    x = rng.random((n, 4))
    reach = np.hypot(x[:, 2] - 0.5, x[:, 3])
    labels = (rng.random(n) < 1 / (1 + np.exp(-(-4 + 5 * reach)))).astype(int)
    return x, labels


@pytest.mark.parametrize("l2", [0.1, 1.0, 10.0])
def test_it_is_scikit_learns_penalised_softmax(l2: float) -> None:
    x, labels = _reach_data(150, 1)
    labels = np.where(np.random.default_rng(2).random(150) < 0.1, 2, labels)  # 3 modes
    mine = SoftmaxModes.build(x=x, modes=("a", "b", "c"), labels=labels, l2=l2)
    f = features((x - mine.centre_) / mine.spread_)[:, 1:]
    ref = LogisticRegression(C=1 / l2, tol=1e-12, max_iter=10_000).fit(f, labels)
    np.testing.assert_allclose(mine.plug_in(x), ref.predict_proba(f), atol=1e-5)
    two = SoftmaxModes.build(x=x, modes=("a", "b"), labels=np.minimum(labels, 1), l2=l2)
    # one weight vector for two classes: the symmetric penalty is half as strong
    ref2 = LogisticRegression(C=2 / l2, tol=1e-12, max_iter=10_000).fit(f, np.minimum(labels, 1))
    np.testing.assert_allclose(two.plug_in(x), ref2.predict_proba(f), atol=1e-5)


@pytest.mark.parametrize("n_modes", [2, 3])
def test_the_predictive_integrates_the_softmax_over_the_laplace_posterior(n_modes) -> None:
    x, labels = _reach_data(150, 5)          # an action's trials in the experiment
    labels = np.where(np.random.default_rng(6).random(150) < 0.15, 2, labels) % n_modes
    m = SoftmaxModes.build(x=x, modes=("a", "b", "c")[:n_modes], labels=labels, l2=0.1)
    f = features((x - m.centre_) / m.spread_)
    hess = _hessian(f, _softmax(f @ m.weights_.T), _penalty(n_modes, f.shape[1], 0.1))
    z = np.vstack([x[:5], np.full((1, 4), 0.5), np.full((1, 4), 1.6)])   # inside, outside
    # Monte Carlo over N(W, H^-1), the free shift's variance 1 / RIDGE set to 1 (no
    # softmax sees it): the probit formula's error is about a hundredth
    shift = np.zeros(m.weights_.shape)
    shift[:, 0] = 1 / np.sqrt(n_modes)
    cov = np.linalg.inv(hess + np.outer(shift.ravel(), shift.ravel()))
    draws = np.random.default_rng(7).multivariate_normal(
        m.weights_.ravel(), (cov + cov.T) / 2, size=20000).reshape(-1, *m.weights_.shape)
    fz = features((z - m.centre_) / m.spread_)
    mc = _softmax_rows(np.einsum("qf,smf->sqm", fz, draws)).mean(axis=0)
    np.testing.assert_allclose(m.probs(z), mc, atol=0.02)
    assert np.allclose(m.probs(z).sum(axis=1), 1.0)
    # far from the trials the plug-in is surer than the posterior allows
    top = m.plug_in(z[-1:]).argmax()
    assert m.probs(z[-1:])[0, top] < m.plug_in(z[-1:])[0, top] - 0.05


def _softmax_rows(a: np.ndarray) -> np.ndarray:
    e = np.exp(a - a.max(axis=-1, keepdims=True))
    return e / e.sum(axis=-1, keepdims=True)


def test_it_follows_a_rate_that_depends_on_the_inputs() -> None:
    x, labels = _reach_data(400, 3)
    m = fit_softmax(x=x, modes=("completed", "dropped"), labels=labels)
    assert m.l2_ < L2S[-1]                          # held-out likelihood wants the inputs
    near, far = np.array([[0.5, 0.5, 0.5, 0.0]]), np.array([[0.5, 0.5, 1.0, 1.0]])
    assert m.probs(far)[0, 1] - m.probs(near)[0, 1] > 0.4
    truth = 1 / (1 + np.exp(-(-4 + 5 * np.hypot(x[:, 2] - 0.5, x[:, 3]))))
    counts = np.abs(labels.mean() - truth).mean()          # one rate for every input
    assert np.abs(m.probs(x)[:, 1] - truth).mean() < 0.5 * counts
    again = fit_softmax(x=x, modes=("completed", "dropped"), labels=labels)
    assert np.array_equal(again.weights_, m.weights_)          # deterministic


def test_the_effective_count_is_at_most_the_trials_and_shrinks_away_from_them() -> None:
    x, labels = _reach_data(200, 4)
    m = SoftmaxModes.build(x=x * 0.5, modes=("completed", "dropped"), labels=labels, l2=1.0)
    inside = m.effective(np.full((1, 4), 0.25))[0]
    outside = m.effective(np.full((1, 4), 2.0))[0]
    assert 0 < outside < inside <= 200
    one = SoftmaxModes.build(x=x, modes=("completed",), labels=np.zeros(200, int), l2=1.0)
    assert np.all(one.probs(x[:3]) == 1)
    assert np.all((one.effective(x[:3]) > 1) & (one.effective(x[:3]) <= 200))


def test_a_version_1_model_file_still_loads_as_it_was(tmp_path, small_model) -> None:
    data = small_model.to_dict()
    data["version"] = 1
    for e in data["actions"]:
        del e["mode_model"]
        e["mode_bandwidth"] = 0.2
    path = tmp_path / "v1.json"
    path.write_text(json.dumps({"format": "likeme-model", KEY: data}))
    back = load_continuous(path)
    assert back is not None
    m = back.actions_[("pear", "place_at")]
    assert isinstance(m.modes_, ModeModel) and m.modes_.bandwidth_ == 0.2
    z = m.inputs(np.array([[0.1, 0.2]]), np.array([[0.0, -0.2]]))
    assert np.allclose(m.modes_.probs(z).sum(1), 1.0)
