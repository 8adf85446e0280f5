"""The ECE's sampling noise: the noise floor of a perfectly calibrated predictor and the
debiased calibration error, against brute force and simulation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import binom

from likeme.experiments.calibration import N_BINS, binned
from likeme.experiments.calibration_noise import (
    _eces,
    cell_within,
    debiased_error,
    debiased_squared_error,
    noise_floor,
    within_chance,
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


_cell = st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8).map(np.array)


@settings(max_examples=60, deadline=None)
@given(cells=st.lists(_cell, min_size=1, max_size=3))
def test_within_chance_is_every_outcome_enumerated(cells):
    """Each cell's 2**n outcomes, weighted by their probability under its predictions: the
    chance that all cells are within and the number expected within."""
    inside = []
    for p in cells:
        total = 0.0
        for hits in itertools.product((0, 1), repeat=len(p)):
            h = np.array(hits)
            weight = float(np.prod(np.where(h == 1, p, 1 - p)))
            total += weight * cell_within(float(p.mean()), float(h.mean()), len(p))[1]
        inside.append(total)
    chance = within_chance(cells)
    assert chance.cells == len(cells)
    assert chance.every == pytest.approx(float(np.prod(inside)), abs=1e-12)
    assert chance.expected == pytest.approx(sum(inside), abs=1e-12)


def test_a_cell_is_within_two_standard_errors_of_its_mean_prediction():
    se, within = cell_within(0.5, 0.6, 25)  # se = sqrt(0.25 / 25) = 0.1
    assert se == pytest.approx(0.1) and within
    assert not cell_within(0.5, 0.71, 25)[1]
    assert cell_within(0.0, 0.0, 10)[1] and not cell_within(0.0, 0.1, 10)[1]
    many = within_chance([np.full(20, 0.5)] * 30)  # 30 calibrated cells: rarely all within
    assert 0.0 < many.every < 0.5 and 27 < many.expected < 30
