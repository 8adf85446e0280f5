"""The ECE's sampling noise: the noise floor of a perfectly calibrated predictor and the
debiased calibration error, against brute force and simulation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.stats import binom

from likeme.experiments.calibration import N_BINS, binned
from likeme.experiments.calibration_noise import (
    _eces,
    debiased_error,
    debiased_squared_error,
    noise_floor,
)


def test_noise_floor_is_the_mean_ece_of_a_calibrated_predictor_by_enumeration():
    # two groups in one bin and one in another: every outcome enumerated exactly
    pred, runs = np.array([0.31, 0.38, 0.72]), np.array([3, 4, 2])
    exact = 0.0
    for x in itertools.product(*(range(n + 1) for n in runs)):
        weight = np.prod([binom.pmf(xi, n, p) for xi, n, p in zip(x, runs, pred, strict=True)])
        exact += weight * binned(pred, np.array(x) / runs, runs).ece
    floor = noise_floor(pred, runs, seed=3, draws=20000)
    assert floor.mean == pytest.approx(exact, abs=0.004)  # ~5 s.e. of 20000 draws
    assert floor.upper >= floor.mean and floor.p_value is None
    again = noise_floor(pred, runs, seed=3, draws=20000)
    assert again == floor  # seeded: bit for bit
    freq = np.random.default_rng(1).binomial(runs, pred, size=(50, 3)) / runs
    assert np.allclose(_eces(pred, freq, runs), [binned(pred, f, runs).ece for f in freq],
                       rtol=0, atol=1e-12)  # the vectorised ECE is binned's


def test_noise_floor_tests_calibration():
    pred, runs = np.linspace(0.05, 0.95, 24), np.full(24, 40)
    off = binned(pred, np.clip(pred - 0.15, 0, 1), runs).ece
    assert noise_floor(pred, runs, measured=off).p_value < 0.01  # a real bias is not noise
    assert noise_floor(pred, runs, measured=0.0).p_value == 1.0
    with pytest.raises(ValueError, match="draws"):
        noise_floor(pred, runs, draws=0)


def test_debiased_squared_error_is_unbiased():
    rng = np.random.default_rng(0)
    pred = np.array([0.05, 0.12, 0.35, 0.38, 0.55, 0.81, 0.86, 0.97])
    truth = np.array([0.15, 0.10, 0.45, 0.30, 0.55, 0.70, 0.90, 0.97])
    runs = np.array([40, 10, 40, 25, 40, 40, 5, 40])
    b = np.minimum((pred * N_BINS).astype(int), N_BINS - 1)
    n = np.bincount(b, runs, N_BINS)
    with np.errstate(invalid="ignore"):
        gap = (np.bincount(b, truth * runs, N_BINS) - np.bincount(b, pred * runs, N_BINS)) / n
    target = float(np.nansum(n * gap**2) / n.sum())  # the binned squared error of the truth
    draws = rng.binomial(runs, truth, size=(10000, len(runs))) / runs
    est = np.array([debiased_squared_error(pred, f, runs) for f in draws])
    assert est.mean() == pytest.approx(target, abs=5 * est.std() / np.sqrt(len(est)))

    def plain(f):  # the squared gaps without the variance term
        with np.errstate(invalid="ignore"):
            g = (np.bincount(b, f * runs, N_BINS) - np.bincount(b, pred * runs, N_BINS)) / n
        return float(np.nansum(n * g**2) / n.sum())

    # the plain squared gaps overestimate by more than 5 s.e.: the bias that is removed
    bias = np.mean([plain(f) for f in draws]) - est.mean()
    assert bias > 5 * est.std() / np.sqrt(len(est))
    assert debiased_error(pred, truth, runs) >= 0.0
    assert debiased_error(pred, pred, runs) == 0.0  # no gap, variance estimate subtracted
