"""The continuous self-model of one (kind, parameterised action), learned from its trials.

Inputs are the start position and the parameters, scaled to about [0, 1]:
``z = (x_i / R, y_i / R, (theta - low) / (high - low))`` with R the table's radius. The
model is a mixture over how a trial ends (its mode, ``likeme.continuous.trials``):

    P(x_f | x_i, theta) = sum_m P(m | z) N(x_f; mu_m(z), diag(v_m(z)))

with P(m | z) a softmax regression on the inputs (``logit``) and mu_m, v_m one Gaussian process
per mode that has positions (``gp``: SE-ARD kernel plus noise, by marginal likelihood;
both coordinates share its hyperparameters). The mode ``left_table`` has no position.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import ndtr

from likeme.continuous.disc import CUT, DISC_ERROR, disc_probability
from likeme.continuous.gp import GP, fit_gp
from likeme.continuous.logit import SoftmaxModes, fit_softmax
from likeme.continuous.modes import ModeModel
from likeme.continuous.trials import LEFT_TABLE, ActionTrials

__all__ = ["ActionModel", "Prediction", "fit_action", "mode_density"]


@dataclass(frozen=True)
class Prediction:
    """At Q inputs: p_modes (Q, M); mean
    (Q, M, 2) [m] and var (Q, M, 2) [m^2] of the end position per mode (NaN for a mode
    without positions)."""

    p_modes: np.ndarray
    mean: np.ndarray
    var: np.ndarray


def _near(mean: np.ndarray, var: np.ndarray, g: np.ndarray, radius: float) -> np.ndarray:
    """(Q,) the means (Q, 2) within ``radius`` + ``disc.CUT`` sd of g in both coordinates."""
    reach = radius + CUT * np.sqrt(var)
    return ((np.abs(mean[:, 0] - g[0]) < reach[:, 0])
            & (np.abs(mean[:, 1] - g[1]) < reach[:, 1]))


def mode_density(pred: Prediction, m: int, end: np.ndarray) -> np.ndarray:
    """(Q,) p_m N_m(end): mode m's share of the density of x_f = end (2,) [1/m^2].
    (Column by column: numpy's reductions over a last axis of length 2 are slow.)"""
    mean, var = pred.mean[:, m], pred.var[:, m]
    d2 = (end[0] - mean[:, 0]) ** 2 / var[:, 0] + (end[1] - mean[:, 1]) ** 2 / var[:, 1]
    return pred.p_modes[:, m] * np.exp(-0.5 * d2) / (
        2 * np.pi * np.sqrt(var[:, 0] * var[:, 1]))


@dataclass(frozen=True)
class ActionModel:
    """kind, action; names_ (P,) parameter names, low_, high_ (P,) their ranges; radius_
    [m] the position scale; trials_ the training data; modes_ the mode model; gps_ mode ->
    GP of the end position."""

    kind: str
    action: str
    names_: tuple[str, ...]
    low_: np.ndarray
    high_: np.ndarray
    radius_: float
    trials_: ActionTrials
    modes_: SoftmaxModes | ModeModel
    gps_: dict[str, GP]

    def inputs(self, start: np.ndarray, params: np.ndarray) -> np.ndarray:
        """Scaled inputs (Q, 2 + P) of start (Q, 2) [m] and params (Q, P)."""
        start = np.asarray(start, dtype=float).reshape(-1, 2)
        params = np.asarray(params, dtype=float).reshape(-1, len(self.names_))
        out = np.empty((max(len(start), len(params)), 2 + params.shape[1]))
        out[:, :2] = start / self.radius_            # broadcast: one start for all
        out[:, 2:] = (params - self.low_) / (self.high_ - self.low_)
        return out

    def predict(self, start: np.ndarray, params: np.ndarray,
                modes: list[int] | None = None, *, into: Prediction | None = None,
                remember: bool = False) -> Prediction:
        """The mixture at start (Q, 2) or (2,) and params (Q, P); ``modes``: the indices
        of the modes whose positions are wanted (default all; the others' stay NaN).
        ``into``: a prediction at these same inputs, whose positions of ``modes`` are
        filled in (in place; its mode probabilities are kept) and which is returned.
        ``remember``: these params are asked from many starts (``GP.predict``)."""
        z = self.inputs(start, params)
        one = np.asarray(start).size == 2        # one start: the GPs prune (``GP.given``)
        if into is None:
            mean = np.full((len(z), len(self.modes_.modes_), 2), np.nan)
            into = Prediction(self.modes_.probs(z), mean, np.full_like(mean, np.nan))
        for m, mode in enumerate(self.modes_.modes_):
            if mode in self.gps_ and (modes is None or m in modes):
                into.mean[:, m], into.var[:, m] = self.gps_[mode].predict(
                    z, shared=2 * one, remember=remember)
        return into

    def n_eff(self, start: np.ndarray, params: np.ndarray) -> np.ndarray:
        """(Q,) the trials the mode estimate rests on at start (Q, 2) or (2,) and params
        (Q, P)."""
        return self.modes_.effective(self.inputs(start, params))

    def p_near(self, pred: Prediction, goal: np.ndarray, radius: float,
               rows: np.ndarray | None = None) -> np.ndarray:
        """P(|x_f - goal| < radius) at each of the prediction's Q inputs, for goals
        broadcasting against (Q,): goal (..., Q, 2) -> (..., Q). ``rows`` (one goal
        only): the indices of the inputs wanted, the others' entries are 0."""
        shape = np.broadcast_shapes(np.shape(goal)[:-1], pred.p_modes.shape[:1])
        if np.size(goal) != 2:
            out = np.zeros(shape)
            for m, mode in enumerate(self.modes_.modes_):
                if mode in self.gps_:
                    out = out + pred.p_modes[:, m] * disc_probability(
                        mean=pred.mean[:, m], var=pred.var[:, m], goal=goal, radius=radius)
            return out
        # one goal: only the inputs whose mean is within the radius + the disc's own cut
        # (``disc.CUT`` sd) of it in both coordinates; the others' chance is below 1e-9
        g, hits = np.reshape(goal, 2), np.zeros(len(pred.p_modes))
        at = np.arange(len(hits)) if rows is None else np.asarray(rows)
        for m in self._positioned():
            mean, var = pred.mean[at, m], pred.var[at, m]
            near = at[_near(mean, var, g, radius)]
            hits[near] += pred.p_modes[near, m] * disc_probability(
                mean=pred.mean[near, m], var=pred.var[near, m], goal=g, radius=radius)
        return hits.reshape(shape)

    def p_bound(self, pred: Prediction, goal: np.ndarray, radius: float) -> np.ndarray:
        """(Q,) an upper bound of ``p_near`` for one goal (2,), at a 12th of its cost: the
        square of side 2 radius around the goal holds its disc (plus twice the disc
        integral's stated error, ``disc.DISC_ERROR``); 0 where ``p_near`` is."""
        g, out = np.reshape(goal, 2), np.zeros(len(pred.p_modes))
        for m in self._positioned():
            mean, var = pred.mean[:, m], pred.var[:, m]
            near = _near(mean, var, g, radius)
            mu, s = mean[near], np.sqrt(var[near])
            square = ((ndtr((g[0] + radius - mu[:, 0]) / s[:, 0])
                       - ndtr((g[0] - radius - mu[:, 0]) / s[:, 0]))
                      * (ndtr((g[1] + radius - mu[:, 1]) / s[:, 1])
                         - ndtr((g[1] - radius - mu[:, 1]) / s[:, 1])))
            out[near] += pred.p_modes[near, m] * (square + 2 * DISC_ERROR)
        return out

    def _positioned(self) -> list[int]:
        return [m for m, mode in enumerate(self.modes_.modes_) if mode in self.gps_]

    def density(self, pred: Prediction, end: np.ndarray) -> np.ndarray:
        """p(x_f = end | inputs) [1/m^2] at the Q inputs; end (2,)."""
        out = np.zeros(len(pred.p_modes))
        for m, mode in enumerate(self.modes_.modes_):
            if mode in self.gps_:
                out += mode_density(pred, m, end)
        return out

    def to_dict(self) -> dict[str, Any]:
        t = self.trials_
        return {"kind": self.kind, "action": self.action,
                "start": t.start.tolist(), "params": t.params.tolist(),
                "end": [None if np.isnan(e).any() else e.tolist() for e in t.end],
                "modes": list(t.modes), "states": list(t.states),
                "next_states": list(t.next_states),
                "mode_model": self.modes_.to_dict(),
                "gps": {m: {k: g.to_dict()[k] for k in ("signal", "lengths", "noise")}
                        for m, g in self.gps_.items()}}


def fit_action(trials: ActionTrials, *, ranges: dict[str, tuple[float, float]],
               radius: float, hyper: dict[str, dict[str, Any]] | None = None,
               mode_model: dict[str, Any] | None = None) -> ActionModel:
    """Fit the mode model and one GP per mode with positions; ``hyper`` (mode ->
    signal, lengths, noise) and ``mode_model`` (``{"kind": "softmax", "l2": ...}``, or a
    version-1 file's ``{"kind": "kernel", "bandwidth": ...}``) given: rebuild without
    choosing them (a loaded model file)."""
    names = tuple(ranges)
    low = np.array([ranges[p][0] for p in names], dtype=float)
    high = np.array([ranges[p][1] for p in names], dtype=float)
    shell = ActionModel(trials.kind, trials.action, names, low, high, float(radius), trials,
                        ModeModel((), np.zeros((0, 0)), np.zeros(0, int), 1.0), {})
    z = shell.inputs(trials.start, trials.params)
    modes = tuple(dict.fromkeys(trials.modes))
    labels = np.array([modes.index(m) for m in trials.modes], dtype=int)
    chosen: SoftmaxModes | ModeModel
    if mode_model is None:
        chosen = fit_softmax(x=z, modes=modes, labels=labels)
    elif mode_model["kind"] == "kernel":
        bw = mode_model["bandwidth"]
        chosen = ModeModel(modes, z, labels, float("inf") if bw is None else float(bw))
    else:
        chosen = SoftmaxModes.build(x=z, modes=modes, labels=labels, l2=mode_model["l2"])
    gps = {}
    seen = np.isfinite(trials.end).all(axis=1)
    # a mode too rare to tell its own spread borrows that of all the action's outcomes
    scale = trials.end[seen].std(axis=0) if seen.sum() > 1 else None
    for m, mode in enumerate(modes):
        if mode == LEFT_TABLE:
            continue
        rows = labels == m
        if hyper is None:
            gps[mode] = fit_gp(x=z[rows], y=trials.end[rows], scale=scale)
        else:
            h = hyper[mode]
            gps[mode] = GP.build(x=z[rows], y=trials.end[rows], signal=h["signal"],
                                 lengths=np.asarray(h["lengths"], float), noise=h["noise"],
                                 scale=scale)
    return ActionModel(trials.kind, trials.action, names, low, high, float(radius), trials,
                       chosen, gps)
