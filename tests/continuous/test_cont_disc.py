"""The disc probability against scipy's adaptive double integral."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from likeme.continuous.disc import DISC_ERROR, disc_probability


def _reference(mu, s, r):
    def f(y, x):
        return np.exp(-0.5 * ((x - mu[0]) / s[0]) ** 2 - 0.5 * ((y - mu[1]) / s[1]) ** 2) / (
            2 * np.pi * s[0] * s[1])

    def lo(x):
        return -np.sqrt(max(r * r - x * x, 0.0))

    def hi(x):
        return np.sqrt(max(r * r - x * x, 0.0))

    return integrate.dblquad(f, -r, r, lo, hi, epsabs=1e-11, epsrel=1e-11)[0]


@pytest.mark.slow
def test_within_the_stated_error_over_sigma_from_r_over_50_to_20_r() -> None:
    rng = np.random.default_rng(0)
    r = 0.03
    for _ in range(40):
        s = r * np.exp(rng.uniform(np.log(1 / 50), np.log(20), 2))
        mu = rng.normal(0, 1, 2) * (r + 2 * s)
        got = disc_probability(mean=mu, var=s ** 2, goal=np.zeros(2), radius=r)
        assert abs(got - _reference(mu, s, r)) < DISC_ERROR, (s / r, mu / r)


def test_broadcasts_and_limits() -> None:
    mean = np.zeros((4, 1, 2))
    goal = np.array([[0.0, 0.0], [0.5, 0.0], [0.0, 0.01]])
    p = disc_probability(mean=mean, var=np.full(2, 1e-6), goal=goal, radius=0.03)
    assert p.shape == (4, 3)
    np.testing.assert_allclose(p[:, 0], 1.0, atol=1e-9)     # a point mass at the goal
    np.testing.assert_allclose(p[:, 1], 0.0, atol=1e-12)    # far away
    assert np.all(p[:, 2] > 0.999)


def test_one_goal_skips_only_means_too_far_to_matter(small_model) -> None:
    """p_near for one goal (means beyond the radius + CUT sd skipped) is the full sum."""
    m = small_model.actions_[("pear", "place_at")]
    rng = np.random.default_rng(5)
    params = m.low_ + rng.random((400, 2)) * (m.high_ - m.low_)
    pred = m.predict(np.array([0.1, 0.2]), params)
    goal = pred.mean[7, 0]                  # some means near it, most far
    fast = m.p_near(pred, goal, 0.03)
    full = sum(pred.p_modes[:, k] * disc_probability(mean=pred.mean[:, k],
                                                     var=pred.var[:, k], goal=goal,
                                                     radius=0.03)
               for k, mode in enumerate(m.modes_.modes_) if mode in m.gps_)
    assert np.abs(fast - full).max() < 2e-9 and (fast > 0.1).any() and (full < 1e-9).any()
