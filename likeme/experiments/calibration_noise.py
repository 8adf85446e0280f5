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

One more number is for a table of cells (e.g. each (kind, motion)) whose executed rate is
compared with its mean prediction within ``CELL_SDS`` standard errors: the **chance that
a perfectly calibrated predictor has every cell within**, exact (each cell's successes are
Poisson-binomial: one Bernoulli per run, of its own prediction). With many cells it is
well below 1, so a cell or two outside is what calibration looks like.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from likeme.experiments.calibration import N_BINS

__all__ = ["CELL_SDS", "FLOOR_DRAWS", "FLOOR_QUANTILE", "NoiseFloor", "WithinChance",
           "cell_within", "debiased_error", "debiased_squared_error", "noise_floor",
           "within_chance"]

#: Draws of a perfectly calibrated predictor's executions (2000: the floor's mean to about
#: 2e-4 for an ECE whose spread is ~0.01).
FLOOR_DRAWS = 2000
#: The upper quantile of the floor reported (95 %: an ECE above it is unlikely to be noise).
FLOOR_QUANTILE = 0.95
#: A cell's executed rate is "within" when it is this many standard errors of its mean
#: prediction or closer (2: about 95 % for a calibrated predictor and a large cell).
CELL_SDS = 2.0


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


def cell_within(predicted: float, executed: float, runs: int) -> tuple[float, bool]:
    """A cell's standard error ``sqrt(p(1 - p) / n)`` at its mean prediction ``p`` over
    ``runs`` executions, and whether ``executed`` is within ``CELL_SDS`` of them."""
    se = float(np.sqrt(max(predicted * (1 - predicted), 1e-12) / runs))
    return se, bool(abs(executed - predicted) <= CELL_SDS * se)


@dataclass(frozen=True)
class WithinChance:
    """For a perfectly calibrated predictor making these predictions: ``every``, the
    chance that all cells are within (``cell_within``); ``expected``, the number of cells
    within it expects; ``cells``, how many there are."""

    every: float
    expected: float
    cells: int


def within_chance(cells: Sequence[np.ndarray]) -> WithinChance:
    """``cells``: each cell's per-run predicted success ``(n_runs,)`` in [0, 1]; exact."""
    every, expected = 1.0, 0.0
    for pred in cells:
        p = np.clip(np.asarray(pred, float), 0.0, 1.0)
        mass = _poisson_binomial(p)
        n = len(p)
        inside = sum(float(mass[x]) for x in range(n + 1)
                     if cell_within(float(p.mean()), x / n, n)[1])
        every *= inside
        expected += inside
    return WithinChance(every, expected, len(cells))


def _poisson_binomial(p: np.ndarray) -> np.ndarray:
    """``(n + 1,)``: the distribution of the number of successes of independent
    Bernoulli trials of success ``p`` ``(n,)``."""
    mass = np.zeros(len(p) + 1)
    mass[0] = 1.0
    for i, q in enumerate(p, start=1):
        mass[1:i + 1] = mass[1:i + 1] * (1 - q) + mass[:i] * q
        mass[0] *= 1 - q
    return mass
