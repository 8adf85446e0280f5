"""The GP: this package's numpy prediction is scikit-learn's, and the fit finds the noise."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.continuous.gp import GP, PRUNE_ERROR, _basis, _sklearn, fit_gp, linear_mean


def _data(n: int, seed: int, noise: float) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = rng.random((n, 3))
    f = np.stack([np.sin(3 * x[:, 0]) + x[:, 1], np.cos(2 * x[:, 1]) * x[:, 2]], axis=1)
    return x, f + rng.normal(0, noise, f.shape)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_prediction_is_scikit_learns_around_the_linear_mean(seed: int) -> None:
    x, y = _data(60, seed, 0.05)
    gp = fit_gp(x=x, y=y)
    reg = _sklearn(3, fit=False)
    reg.set_params(kernel=reg.kernel.clone_with_theta(np.log(
        [gp.signal_, *gp.lengths_, gp.noise_])))
    beta = linear_mean(x, y)
    reg.fit(x, y - _basis(x) @ beta)                  # the GP of the residuals
    z = np.random.default_rng(9).random((40, 3))
    mean, std = reg.predict(z, return_std=True)
    mean = mean + _basis(z) @ beta
    mine_mean, mine_var = gp.predict(z)
    np.testing.assert_allclose(mine_mean, mean, atol=1e-8)
    np.testing.assert_allclose(np.sqrt(mine_var), std, rtol=1e-6, atol=1e-9)


def test_fit_recovers_the_noise_and_ignores_an_unused_input() -> None:
    x, y = _data(200, 4, 0.05)
    gp = fit_gp(x=x, y=y)
    noise_sd = np.sqrt(gp.noise_) * gp.y_std_
    assert np.all((noise_sd > 0.03) & (noise_sd < 0.08)), noise_sd
    assert gp.lengths_[2] > gp.lengths_[0]      # x2 matters less than x0


def test_rebuilt_from_its_numbers_predicts_the_same() -> None:
    x, y = _data(30, 5, 0.1)
    gp = fit_gp(x=x, y=y)
    d = gp.to_dict()
    again = GP.build(x=np.array(d["x"]), y=np.array(d["y"]), signal=d["signal"],
                     lengths=np.array(d["lengths"]), noise=d["noise"])
    z = np.random.default_rng(1).random((5, 3))
    np.testing.assert_array_equal(gp.predict(z)[0], again.predict(z)[0])


def test_few_points_keep_the_start_hyperparameters() -> None:
    x, y = _data(3, 6, 0.1)
    gp = fit_gp(x=x, y=y)
    assert gp.noise_ == 0.01 and np.all(gp.lengths_ == 0.5)
    assert np.isfinite(gp.predict(x)[1]).all()


def test_a_linear_map_is_kept_at_the_edges_of_the_data() -> None:
    rng = np.random.default_rng(7)
    x = rng.random((30, 2))
    y = np.stack([0.7 * x[:, 0] - 0.35, 0.9 * x[:, 1] - 0.45], axis=1)
    y = y + rng.normal(0, 0.004, y.shape)
    gp = fit_gp(x=x, y=y)
    edge = np.array([[0.99, 0.99], [0.01, 0.02]])
    want = np.stack([0.7 * edge[:, 0] - 0.35, 0.9 * edge[:, 1] - 0.45], axis=1)
    assert np.abs(gp.predict(edge)[0] - want).max() < 0.004


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), length=st.floats(0.01, 3.0))
def test_one_start_prediction_leaves_out_only_what_the_bound_allows(seed, length) -> None:
    """Property: GP.predict(z, shared=2) (training points with a negligible start factor
    left out) is the full prediction within PRUNE_ERROR in standardised units."""
    rng = np.random.default_rng(seed)
    x = rng.random((80, 4))
    y = rng.normal(size=(80, 2))
    gp = GP.build(x=x, y=y, signal=1.3, lengths=np.array([length, length, 0.3, 0.5]),
                  noise=1e-3)
    z = np.hstack([np.broadcast_to(rng.random(2), (50, 2)), rng.random((50, 2))])
    full_mean, full_var = gp.predict(z)
    mean, var = gp.predict(z, shared=2)
    tol = PRUNE_ERROR * 1.0001 + 1e-12
    assert np.all(np.abs(mean - full_mean) <= tol * gp.y_std_)
    assert np.all(np.abs(var - full_var) <= tol * gp.y_std_ ** 2 + 1e-12 * full_var)
    keep, _ = gp.given(z[0, :2])
    if length < 0.03:
        assert len(keep) < len(x)          # a short start length leaves most points out
