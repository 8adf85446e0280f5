"""Goals that are places: which point the person meant, from where the object went.

A goal is a point g with a tolerance r (the object within r of g reaches it). The paper's
goal inference, made continuous: for a demonstration from x_i to x_f,

    P(g | x_i, x_f) ∝ P(g) ∫ P(x_f | x_i, θ) π(θ | x_i, g) dθ,
    π(θ | x_i, g) ∝ P(|X_f - g| < r | x_i, θ) p(θ)

with θ = (action, parameters), a uniform prior over the actions and over each action's
parameter ranges, P(x_f | x_i, θ) the self-model's density (``model``) and the hit
probability its disc integral (``disc``). So

    L(g) = Σ_a ∫ hit_g(θ) lik(θ) du  /  Σ_a ∫ hit_g(θ) du       (u: θ in the unit cube)

over a grid of ``GRID`` x ``GRID`` candidate goals on the table, in a window around x_f
of half-width r + ``WINDOW_SD`` predictive standard deviations (farther goals could only
have been reached by outcomes the self-model gives less than e^-8 of its density).
The integrals are quasi-Monte-Carlo (scrambled Sobol, fixed seeds: the same answer every
run) over boxes of θ found by a coarse pass over each action's whole range: the sharp
likelihood over a box refined twice around the parameters that explain x_f, the smooth hit
probability over the box whose outcomes can land in the window. Their error against a
brute-force tensor-grid integration over the whole ranges is tested
(tests/continuous/test_goals.py): total variation below ``STATED_TV``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.signal import fftconvolve
from scipy.special import ndtr
from scipy.stats import qmc

from likeme.continuous.model import ActionModel, Prediction
from likeme.continuous.store import ContinuousModel
from likeme.core.errors import UnknownNameError

__all__ = ["GoalPosterior", "infer_place", "GOAL_TOLERANCE", "GRID", "WINDOW_SD", "STATED_TV",
           "sobol_unit"]

#: The default tolerance of a goal point [m]: 3 cm, what a person sees as "there".
GOAL_TOLERANCE = 0.03
#: Candidate goals per axis of the window [count].
GRID = 21
#: The window's half-width beyond the tolerance [predictive standard deviations].
WINDOW_SD = 4.0
#: A parameter explains x_f when a mode's mean is within this many sd of it [sd].
EXPLAIN_SD = 6.0
#: Sobol points: the coarse pass over a whole range, and each refined box [count].
N_COARSE, N_BOX = 1024, 512
#: Raster cells per axis over the window plus the tolerance [count].
RASTER = 128
#: Sub-samples per cell side for the disc's coverage of a cell [count].
SUPER = 4
#: A goal no parameter reaches with more than this share of the best one's chance has no
#: likelihood (0/0 otherwise) [share].
DEN_FLOOR = 1e-9
#: Mixture terms lighter than this share of the heaviest are left out [share].
PRUNE = 1e-9
#: A Gaussian this many sd outside the raster puts nothing in it [sd].
CUT_SD = 6.0
#: The stated error of the posterior (total variation against brute force).
STATED_TV = 0.03


@dataclass(frozen=True)
class GoalPosterior:
    """points (G, 2) [m] candidate goals, probs (G,) their posterior; map_ (2,) the most
    probable, mean_ (2,) and cov_ (2, 2) [m^2] the posterior's; tolerance [m]."""

    points: np.ndarray
    probs: np.ndarray
    map_: np.ndarray
    mean_: np.ndarray
    cov_: np.ndarray
    tolerance: float


@lru_cache(maxsize=16)
def sobol_unit(n: int, d: int, seed: int) -> np.ndarray:
    """(n, d) scrambled Sobol points in the unit cube (cached: the same for every call)."""
    pts = qmc.Sobol(d=d, scramble=True, seed=np.random.default_rng(seed)).random_base2(
        int(np.log2(n)))
    pts.setflags(write=False)
    return pts


def _theta(m: ActionModel, u: np.ndarray) -> np.ndarray:
    return m.low_ + u * (m.high_ - m.low_)


def _sd(pred: Prediction) -> np.ndarray:
    """(Q, M) the larger coordinate's predictive sd per mode (NaN: no positions)."""
    return np.sqrt(np.nanmax(pred.var, axis=-1)) if pred.var.size else pred.var[..., 0]


def _near(pred: Prediction, point: np.ndarray, reach: np.ndarray | float) -> np.ndarray:
    """(Q,) whether some likely mode's mean is within ``reach`` (per mode (Q, M), or a
    number) of ``point`` in both coordinates."""
    gap = np.abs(pred.mean - point).max(-1)
    with np.errstate(invalid="ignore"):
        return ((gap < reach) & (pred.p_modes > 1e-6)).any(-1)


def _box(u: np.ndarray, keep: np.ndarray, pad: float) -> tuple[np.ndarray, np.ndarray] | None:
    if not keep.any():
        return None
    return (np.clip(u[keep].min(0) - pad, 0, 1), np.clip(u[keep].max(0) + pad, 0, 1))


def _in_box(box: tuple[np.ndarray, np.ndarray], n: int, seed: int) -> tuple[np.ndarray, float]:
    lo, hi = box
    return lo + sobol_unit(n, len(lo), seed) * (hi - lo), float(np.prod(hi - lo))


def _explaining(m: ActionModel, start: np.ndarray, end: np.ndarray, coarse: Prediction
                ) -> tuple[np.ndarray, float]:
    """(u (N_BOX, P), volume): parameters in a box around those whose outcomes explain
    ``end``, found by the coarse pass over the whole range (``coarse``: the prediction at
    ``sobol_unit(N_COARSE, P, 0)``) refined once; (empty, 0) when none does."""
    d = len(m.names_)
    u, box = sobol_unit(N_COARSE, d, 0), (np.zeros(d), np.ones(d))
    for seed in (1, 2):
        pred = coarse if seed == 1 else m.predict(start, _theta(m, u))
        pad = (box[1] - box[0]) * len(u) ** (-1.0 / d)
        found = _box(u, _near(pred, end, EXPLAIN_SD * _sd(pred) + _spread(pred, pad)), pad)
        if found is None:
            return np.zeros((0, d)), 0.0
        box = found
        u, vol = _in_box(box, N_BOX, seed)
    return u, vol


def _reaching(m: ActionModel, coarse: Prediction, centre: np.ndarray, half: float
              ) -> tuple[np.ndarray, float]:
    """(u, volume): parameters in a box around those whose outcomes can land within
    ``half`` of ``centre`` (both coordinates)."""
    d = len(m.names_)
    u0, pred = sobol_unit(N_COARSE, d, 0), coarse
    pad = N_COARSE ** (-1.0 / d)
    box = _box(u0, _near(pred, centre, half + EXPLAIN_SD * _sd(pred) + _spread(pred, pad)),
               pad)
    return (np.zeros((0, d)), 0.0) if box is None else _in_box(box, N_BOX, 3)


def _bin_masses(pred: Prediction, edges: tuple[np.ndarray, np.ndarray], weight: np.ndarray
                ) -> np.ndarray:
    """(C, C) sum_j weight_j sum_m p_jm * (mass of N(mu_jm, var_jm) in each raster cell):
    exact per cell (differences of the normal CDF at the edges; the Gaussian is
    separable, so the sum is one matrix product per mode). Terms whose weight is below
    ``PRUNE`` of the largest or whose mean lies ``CUT_SD`` sd outside the raster are left
    out (they add less than that share)."""
    out = np.zeros((len(edges[0]) - 1, len(edges[1]) - 1))
    lo = np.array([e[0] for e in edges])
    hi = np.array([e[-1] for e in edges])
    for m in range(pred.p_modes.shape[1]):
        if not np.isfinite(pred.mean[:, m]).all():
            continue
        w = weight * pred.p_modes[:, m]
        s = np.sqrt(pred.var[:, m])
        mu = pred.mean[:, m]
        keep = ((w > PRUNE * max(float(w.max(initial=0.0)), 1e-300))
                & ((mu > lo - CUT_SD * s) & (mu < hi + CUT_SD * s)).all(-1))
        if not keep.any():
            continue
        mu, s, w = mu[keep], s[keep], w[keep]
        a, b = (np.diff(ndtr((e[None, :] - mu[:, k, None]) / s[:, k, None]), axis=1)
                for k, e in enumerate(edges))                    # (J, C) each
        out += a.T @ (w[:, None] * b)
    return out


def _disc_stencil(radius: float, cell: float) -> np.ndarray:
    """The share of each raster cell inside a disc of ``radius`` around a cell centre
    (``SUPER`` x ``SUPER`` sub-samples per cell)."""
    n = int(np.ceil(radius / cell)) + 1
    sub = (np.arange(SUPER) + 0.5) / SUPER - 0.5
    c = np.arange(-n, n + 1)[:, None] + sub[None, :]           # (2n+1, SUPER) [cells]
    d2 = (c[:, None, :, None] ** 2 + c[None, :, None, :] ** 2) * cell ** 2
    return (d2 < radius ** 2).mean(axis=(2, 3))


def _mode_sd(pred: Prediction) -> np.ndarray:
    """(Q,) the mode-weighted predictive sd [m] over the modes with positions."""
    sd = _sd(pred)
    w = np.where(np.isfinite(sd), pred.p_modes, 0.0)
    return np.nansum(w * sd, axis=-1) / np.maximum(w.sum(-1), 1e-12)


def _spread(pred: Prediction, pad: float | np.ndarray) -> float:
    """How far a mode's mean can move between neighbouring points ``pad`` apart [m]: the
    spread of the means over the points times twice the share a step covers (a margin so
    that a coarse pass does not step over a sharp likelihood)."""
    mean = pred.mean[np.isfinite(pred.mean).all(-1)]
    return float(np.ptp(mean, axis=0).max() * np.max(pad) * 2) if len(mean) else 0.0


def infer_place(model: ContinuousModel, *, kind: str, start: np.ndarray, end: np.ndarray,
                tolerance: float = GOAL_TOLERANCE) -> GoalPosterior:
    """The posterior over goal points of a demonstration of a ``kind`` object from
    ``start`` to ``end`` ((2,) [m], table frame)."""
    actions = model.for_kind(kind)
    if not actions:
        raise UnknownNameError("kind with a continuous model", kind,
                               sorted({k for k, _ in model.actions_}), where="infer")
    start, end = np.asarray(start, float), np.asarray(end, float)
    coarse = [m.predict(start, _theta(m, sobol_unit(N_COARSE, len(m.names_), 0)))
              for m in actions]
    explain = []
    for m, c in zip(actions, coarse, strict=True):
        u, vol = _explaining(m, start, end, c)
        if len(u):
            pred = m.predict(start, _theta(m, u))
            explain.append((pred, m.density(pred, end) * vol / len(u)))
    total = sum(float(w.sum()) for _, w in explain)
    sd = (sum(float(w @ _mode_sd(p)) for p, w in explain) / total if total > 0
          else float(np.nanmedian(np.concatenate([_mode_sd(c) for c in coarse]))))
    half = tolerance + WINDOW_SD * sd
    reach = half + tolerance
    cell = 2 * reach / RASTER
    edges = tuple(end[k] - reach + cell * np.arange(RASTER + 1) for k in range(2))
    num = sum((_bin_masses(p, edges, w) for p, w in explain), np.zeros((RASTER, RASTER)))
    den = np.zeros((RASTER, RASTER))
    for m, c in zip(actions, coarse, strict=True):
        u, vol = _reaching(m, c, end, reach)
        if len(u):
            den += _bin_masses(m.predict(start, _theta(m, u)), edges,
                               np.full(len(u), vol / len(u)))
    stencil = _disc_stencil(tolerance, cell)
    num = np.maximum(fftconvolve(num, stencil, mode="same"), 0.0)
    den = np.maximum(fftconvolve(den, stencil, mode="same"), 0.0)
    centres = [e[:-1] + cell / 2 for e in edges]
    gx, gy = np.meshgrid(*centres, indexing="ij")
    goals = np.stack([gx.ravel(), gy.ravel()], axis=1)
    keep = (np.abs(goals - end).max(1) <= half) & np.asarray(
        model.spec.table.contains(goals), bool)
    num, den, goals = num.ravel()[keep], den.ravel()[keep], goals[keep]
    ok = den > DEN_FLOOR * max(float(den.max(initial=0.0)), 1e-300)
    like = np.where(ok, num / np.where(ok, den, 1.0), 0.0)
    probs = like / like.sum() if like.sum() > 0 else np.full(len(goals), 1.0 / len(goals))
    mean = probs @ goals
    diff = goals - mean
    return GoalPosterior(goals, probs, goals[int(np.argmax(probs))], mean,
                         (probs[:, None] * diff).T @ diff, float(tolerance))
