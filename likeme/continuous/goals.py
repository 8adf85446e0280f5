"""Goals that are places: which point the person meant, from where the object went.

A goal is a point g with a tolerance r (the object within r of g reaches it). The paper's
goal inference, made continuous: for a demonstration from x_i to x_f,

    P(g | x_i, x_f) ∝ P(g) ∫ P(x_f | x_i, θ) π(θ | x_i, g) dθ,
    π(θ | x_i, g) ∝ P(|X_f - g| < r | x_i, θ) p(θ)

with θ = (action, parameters), a uniform prior over the actions and over each action's
parameter ranges (u: θ in the unit cube), P(x_f | x_i, θ) = Σ_k lik_k(θ) the self-model's
mixture density (``model``) and hit_g(θ) = Σ_k' P(mode k', within r of g) its mass near g:

    L(g) = Σ_a Σ_k Σ_k' ∫ lik_k(u) hit_{g,k'}(u) du  /  Σ_a Σ_k' ∫ hit_{g,k'}(u) du

on a grid of candidate goals: the cell centres of a ``RASTER`` x ``RASTER`` raster around
x_f whose inner window (half-width r + ``WINDOW_SD`` sd of the mode that explains x_f
best) holds the goals, with a uniform prior over those on the table. Each term is
integrated by quasi-Monte-Carlo over the box of parameters where it lives (``boxes``:
mode k explains x_f, mode k' reaches the window; a sharp mode gets a tight box, a broad
one a wide one), and its hit masses for every goal at once on the raster (``raster``).
Its error against a brute-force tensor-grid integration over the whole ranges is tested
(tests/continuous/test_cont_goals.py): total variation below ``STATED_TV``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.base.errors import DataError, UnknownNameError
from likeme.continuous import boxes as bx
from likeme.continuous.boxes import sobol_unit
from likeme.continuous.model import ActionModel, Prediction, mode_density
from likeme.continuous.raster import bin_masses, within
from likeme.continuous.store import ContinuousModel, as_point

__all__ = ["GoalPosterior", "infer_place", "GOAL_TOLERANCE", "WINDOW_SD", "RASTER",
           "STATED_TV", "sobol_unit"]

#: The default tolerance of a goal point [m]: 3 cm, what a person sees as "there".
GOAL_TOLERANCE = 0.03
#: The window's half-width beyond the tolerance [predictive standard deviations].
WINDOW_SD = 4.0
#: Raster cells per axis over the window plus the tolerance [count].
RASTER = 128
#: A goal no parameter reaches with more than this share of the best one's chance has no
#: likelihood (0/0 otherwise) [share].
DEN_FLOOR = 1e-9
#: The top of the posterior: goals at least this share as probable as the mode [share].
TOP = 0.5
#: The stated error of the posterior (total variation against brute force).
STATED_TV = 0.04
#: The Sobol seed of the points every term is integrated on (and the window's sd
#: estimated on), shared so that terms over the same box share one prediction and its
#: cell masses: a numerator's term and the denominator's over the same box then use the
#: same points (common random numbers): part of their errors cancels in the ratio.
INTEGRAND_SEED = 4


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

    @property
    def aim_(self) -> np.ndarray:
        """(2,) [m] the point the robot aims for: the posterior's mean over its top (the
        goals at least ``TOP`` times as probable as the mode). A tolerance gives the
        posterior a top about its size around x_f, on which the mode alone is
        ill-determined (it drifts to the top's edge nearest the limits of what the body can
        reach, where fewer parameters compete); a broad, poorly known mode would pull the
        global mean away."""
        w = self.probs * (self.probs >= TOP * self.probs.max())
        return w @ self.points / w.sum()


class _Samples:
    """The box samples of one inference, each mode predicted once, when first wanted: the
    terms of the mixture that integrate over the same box share its points
    (``INTEGRAND_SEED``), their predictions and their cell masses (``bin_masses``)."""

    def __init__(self, start: np.ndarray) -> None:
        self.start = start
        self.seen: dict[tuple, tuple[np.ndarray, float, Prediction, set[int], dict]] = {}

    def get(self, m: ActionModel, box: bx.Box, modes: list[int]
            ) -> tuple[np.ndarray, float, Prediction, dict]:
        """(the box's points u (Q, P), its volume, the prediction there with the positions
        of ``modes`` at least, the cell masses computed there so far)."""
        key = (m.kind, m.action, box[0].tobytes(), box[1].tobytes())
        if key not in self.seen:
            u, vol = bx.sample(box, INTEGRAND_SEED)
            pred = m.predict(self.start, bx.theta(m, u), modes)
            self.seen[key] = (u, vol, pred, set(modes), {})
        u, vol, pred, have, masses = self.seen[key]
        missing = [k for k in modes if k not in have]
        if missing:
            m.predict(self.start, bx.theta(m, u), missing, into=pred)
            have.update(missing)
        return u, vol, pred, masses


def _modes(m: ActionModel) -> list[int]:
    return [k for k, mode in enumerate(m.modes_.modes_) if mode in m.gps_]


def _lik(m: ActionModel, pred, k: int, end: np.ndarray) -> np.ndarray:
    """(Q,) p_k N_k(end): mode k's share of the density of x_f [1/m^2]."""
    return mode_density(pred, k, end)


def _window_sd(actions, samples: _Samples, end, explain, tolerance) -> float:
    """The predictive sd [m] of the mode that explains x_f best, likelihood-weighted."""
    best, out = 0.0, tolerance
    for m in actions:
        for k in _modes(m):
            box = explain[(m.action, k)]
            if box is None:
                continue
            _, vol, pred, _ = samples.get(m, box, [k])
            w = _lik(m, pred, k, end) * vol
            if w.sum() > best:
                best, out = float(w.sum()), float(w @ bx.sd(pred)[:, k] / w.sum())
    return out


def infer_place(model: ContinuousModel, *, kind: str, start: np.ndarray, end: np.ndarray,
                tolerance: float = GOAL_TOLERANCE,
                coarse_out: dict[str, Prediction] | None = None) -> GoalPosterior:
    """The posterior over goal points of a demonstration of a ``kind`` object from
    ``start`` to ``end`` ((2,) [m], table frame). ``coarse_out``: filled with each
    action's coarse pass (its prediction at ``boxes.sobol_unit(N_COARSE, P, 0)`` from
    ``start``), which an action search from the same start reuses."""
    actions = model.for_kind(kind)
    if not actions:
        raise UnknownNameError("kind with a continuous model", kind,
                               sorted({k for k, _ in model.actions_}), where="infer")
    start, end = as_point(start, name="start"), model.on_table(end, name="end")
    coarse = [m.predict(start, bx.theta(m, sobol_unit(bx.N_COARSE, len(m.names_), 0)),
                        remember=True) for m in actions]
    if coarse_out is not None:
        coarse_out.update((m.action, c) for m, c in zip(actions, coarse, strict=True))
    explain = {(m.action, k): bx.refine(m, start, c, k, end, 0.0)
               for m, c in zip(actions, coarse, strict=True) for k in _modes(m)}
    samples = _Samples(start)
    half = tolerance + WINDOW_SD * _window_sd(actions, samples, end, explain, tolerance)
    reach = half + tolerance
    cell = 2 * reach / RASTER
    edges = [end[k] - reach + cell * np.arange(RASTER + 1) for k in range(2)]
    num, den = np.zeros((RASTER, RASTER)), np.zeros((RASTER, RASTER))
    for m, c in zip(actions, coarse, strict=True):
        modes = _modes(m)
        d = len(m.names_)
        whole = (np.zeros(d), np.ones(d))
        reaching = {k: bx.find_box(sobol_unit(bx.N_COARSE, d, 0), whole, c, k, end, reach)
                    for k in modes}
        for k2 in modes:
            rbox = reaching[k2]
            if rbox is None:
                continue
            u, vol, pred, masses = samples.get(m, rbox, [k2])
            den += bin_masses(pred, edges, np.full(len(u), vol / len(u)), k2, masses)
            for k in modes:
                box = bx.intersect(explain[(m.action, k)], rbox)
                if box is None:
                    continue
                u, vol, pred, masses = samples.get(m, box, [k, k2])
                num += bin_masses(pred, edges, _lik(m, pred, k, end) * vol / len(u), k2,
                                  masses)
    return _posterior(model, within(num, radius=tolerance, cell=cell),
                      within(den, radius=tolerance, cell=cell), edges, cell, end, half,
                      tolerance)


def _posterior(model: ContinuousModel, num: np.ndarray, den: np.ndarray, edges, cell: float,
               end: np.ndarray, half: float, tolerance: float) -> GoalPosterior:
    centres = [e[:-1] + cell / 2 for e in edges]
    gx, gy = np.meshgrid(*centres, indexing="ij")
    goals = np.stack([gx.ravel(), gy.ravel()], axis=1)
    # the window, one axis at a time, then the table only there (the same goals)
    keep = ((np.abs(centres[0] - end[0]) <= half)[:, None]
            & (np.abs(centres[1] - end[1]) <= half)[None, :]).ravel()
    goals = goals[keep]
    on = np.asarray(model.spec.geometry.contains(goals), bool)
    if not on.any():
        raise DataError(f"end ({end[0]:g}, {end[1]:g}): no goal point within "
                        f"{half * 100:.1f} cm of it lies on the table")
    num, den, goals = num.ravel()[keep][on], den.ravel()[keep][on], goals[on]
    ok = den > DEN_FLOOR * max(float(den.max(initial=0.0)), 1e-300)
    like = np.where(ok, num / np.where(ok, den, 1.0), 0.0)
    probs = like / like.sum() if like.sum() > 0 else np.full(len(goals), 1.0 / len(goals))
    mean = probs @ goals
    diff = goals - mean
    return GoalPosterior(goals, probs, goals[int(np.argmax(probs))], mean,
                         (probs[:, None] * diff).T @ diff, float(tolerance))
