"""How much of a reliability diagram's ECE is sampling noise of the executed outcomes.

A group of ``n`` executions of one (kind, start, action, final) has executed frequency
``q̂ = x / n`` with ``x ~ Binomial(n, q)``: even a perfectly calibrated model
(``q = p``, its prediction) shows ``|q̂ - p| > 0`` and a positive ECE. Two numbers say how
large that is for the diagram at hand, next to the plain ECE (likeme.experiments.calibration):

- the **noise floor**: the ECE of a perfectly calibrated predictor with these very
  predictions and group sizes, drawn ``draws`` times (executions ``Binomial(n, p)``,
  binned the same way): its mean, its ``FLOOR_QUANTILE`` quantile, and the share of draws
  at least as large as the measured ECE (a calibration test: small means the measured
  miscalibration is real);
- the **debiased calibration error** (Kumar, Liang and Ma, "Verified uncertainty
  calibration", NeurIPS 2019): in each bin ``b`` the squared gap ``(ȳ_b - p̄_b)²`` minus
  an unbiased estimate of its sampling variance ``Var(ȳ_b) = Σ_g (n_g / n_b)² q_g (1 - q_g)
  / n_g`` (``q̂_g (1 - q̂_g) / (n_g - 1)`` per group), weighted by ``n_b / N`` and summed:
  an unbiased estimate of the binned squared calibration error, reported as its square
  root (0 when the estimate is negative) on the scale of an ECE.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.experiments.calibration import N_BINS

__all__ = ["FLOOR_DRAWS", "FLOOR_QUANTILE", "NoiseFloor", "noise_floor", "debiased_error",
           "debiased_squared_error"]

#: Draws of a perfectly calibrated predictor's executions (2000: the floor's mean to about
#: 2e-4 for an ECE whose spread is ~0.01).
FLOOR_DRAWS = 2000
#: The upper quantile of the floor reported (95 %: an ECE above it is unlikely to be noise).
FLOOR_QUANTILE = 0.95


@dataclass(frozen=True)
class NoiseFloor:
    """The ECE of a perfectly calibrated predictor: ``mean`` and ``upper`` (the
    FLOOR_QUANTILE quantile) over ``draws``; ``p_value``: the share of draws >= the
    measured ECE (None when none was given)."""

    mean: float
    upper: float
    draws: int
    p_value: float | None


def noise_floor(pred: np.ndarray, runs: np.ndarray, *, seed: int = 0,
                draws: int = FLOOR_DRAWS, measured: float | None = None) -> NoiseFloor:
    """The noise floor of a diagram with groups of ``runs`` executions predicted ``pred``
    (same shapes); ``seed`` makes the draws reproducible bit for bit."""
    pred = np.clip(np.asarray(pred, float), 0.0, 1.0)
    runs = np.asarray(runs, np.int64)
    if draws < 1:
        raise ValueError(f"draws must be >= 1, got {draws}")
    rng = np.random.default_rng(seed)
    freq = rng.binomial(runs, pred, size=(draws, *pred.shape)) / np.maximum(runs, 1)
    eces = _eces(pred, freq, runs)
    p = None if measured is None else float(np.mean(eces >= measured - 1e-12))
    return NoiseFloor(float(eces.mean()), float(np.quantile(eces, FLOOR_QUANTILE)), draws, p)


def _eces(pred: np.ndarray, freq: np.ndarray, runs: np.ndarray) -> np.ndarray:
    """``(D,)``: likeme.experiments.calibration.binned's ECE of each of ``D`` rows of
    executed frequencies ``freq`` ``(D, G)`` (the bins are the predictions', fixed)."""
    b = np.minimum((pred * N_BINS).astype(int), N_BINS - 1)
    onehot = (b[:, None] == np.arange(N_BINS)) * runs[:, None].astype(float)  # (G, B)
    n = onehot.sum(axis=0)
    full = n > 0
    mean_pred = (pred @ onehot)[full] / n[full]
    mean_freq = (freq @ onehot)[:, full] / n[full]
    total = n.sum()
    return np.abs(mean_freq - mean_pred) @ n[full] / total if total else np.zeros(len(freq))


def debiased_error(pred: np.ndarray, freq: np.ndarray, runs: np.ndarray) -> float:
    """``sqrt(max(0, debiased_squared_error(...)))``: on the scale of an ECE."""
    return float(np.sqrt(max(debiased_squared_error(pred, freq, runs), 0.0)))


def debiased_squared_error(pred: np.ndarray, freq: np.ndarray, runs: np.ndarray) -> float:
    """The unbiased estimate (see the module; it can be negative) of the binned squared
    calibration error of groups predicted ``pred`` with executed frequency ``freq`` over
    ``runs`` executions each (a group of one run has no variance estimate: 0)."""
    pred, freq = np.asarray(pred, float), np.asarray(freq, float)
    runs = np.asarray(runs, float)
    b = np.minimum((pred * N_BINS).astype(int), N_BINS - 1)
    n = np.bincount(b, runs, N_BINS)
    full = n > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        gap = (np.bincount(b, freq * runs, N_BINS) - np.bincount(b, pred * runs, N_BINS)) / n
        var_g = np.where(runs > 1, freq * (1 - freq) / np.maximum(runs - 1, 1), 0.0)
        var_b = np.bincount(b, runs**2 * var_g, N_BINS) / n**2
    total = n.sum()
    if not total:
        return 0.0
    return float(np.sum((n * (gap**2 - var_b))[full]) / total)
