"""P(mode | start, params) that depends on where and how: an L2-regularised softmax regression.

The outcome modes of a trial (``likeme.continuous.trials``) depend on the inputs: a place
far from the robot drops more often than one near it. On the scaled inputs z (D,), each
standardised by the training trials' mean and sd, the features are

    f(z) = [1, s_1 .. s_D, s_i s_j (i <= j)]        (F = 1 + D + D (D + 1) / 2)

(linear and quadratic: a rate that rises with the distance from the robot's base is a
quadratic in the position), and with weights W (M, F)

    P(m | z) = exp(W_m f(z)) / sum_m' exp(W_m' f(z))

maximise sum_n log P(m_n | z_n) - l2 / 2 * |W without the intercepts|^2 (- ``RIDGE`` / 2
|intercepts|^2, which only pins the softmax's free shift): a convex problem, solved by
Newton's method to ``TOL`` (exact and deterministic). ``l2`` is the one of ``L2S`` with the
highest held-out log likelihood over ``FOLDS`` folds of the training trials (trial n in
fold n mod FOLDS; ties: the larger, smoother l2).

The mode probabilities the self-model uses are the predictive ones, the softmax
integrated over the weights' Laplace posterior N(W, H^-1) (H the penalised Hessian at
the weights), not the plug-in softmax at W (``plug_in``, scikit-learn's): the plug-in is
over-confident where the trials are few, and the action chosen as the most likely to
succeed is the one whose estimate is luckiest. With a_m = W_m f(z) and v_mm' the
posterior variance of a_m - a_m' at z, the probit (mean-field) approximation

    P(m | z) ∝ 1 / (1 + sum_m' exp(-(a_m - a_m') / sqrt(1 + pi v_mm' / 8)))

(MacKay 1992 for two modes, where it is exact up to the probit's error; Lu et al. 2020
for more), normalised. The effective number of trials the
estimate rests on at z, for the act-or-ask rule and the success interval, is the inverse
of z's leverage in the linear design of the trials, 1 / ([1, s]' (X'X)^-1 [1, s]) =
N / (1 + d^2) with d the Mahalanobis distance of z from the trials' inputs (a linear fit's
variance at z is sigma^2 / n_eff): N at their centre, falling outside where they were.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

__all__ = ["SoftmaxModes", "fit_softmax", "L2S", "FOLDS", "RIDGE", "TOL"]

#: Candidate L2 penalties on the standardised features' weights [1 / weight^2].
L2S = (0.01, 0.1, 1.0, 10.0, 100.0)
#: Folds of the held-out likelihood that chooses l2 [count].
FOLDS = 5
#: Penalty on the intercepts: fixes the softmax's shift, nothing else [1 / weight^2].
RIDGE = 1e-6
#: Newton stops when the step's largest weight change is below this [weight units].
TOL = 1e-10
_MAX_NEWTON = 100
_FLOOR = 1e-12   # the smallest probability a held-out trial's mode gets in its log
_EXP_MAX = 700.0   # |scaled activation difference| beyond which exp would overflow


def features(s: np.ndarray) -> np.ndarray:
    """(Q, F) features of standardised inputs s (Q, D)."""
    q, d = s.shape
    i, j = _upper(d)
    out = np.empty((q, 1 + d + len(i)))
    out[:, 0] = 1.0
    out[:, 1:1 + d] = s
    np.multiply(s[:, i], s[:, j], out=out[:, 1 + d:])
    return out


@lru_cache(maxsize=8)
def _upper(d: int) -> tuple[np.ndarray, np.ndarray]:
    """np.triu_indices(d), kept (read-only)."""
    i, j = np.triu_indices(d)
    i.setflags(write=False)
    j.setflags(write=False)
    return i, j


def _softmax(a: np.ndarray) -> np.ndarray:
    # column by column (the same sums): numpy's reductions over a few columns are slow
    top = a[:, 0].copy()
    for m in range(1, a.shape[1]):
        np.maximum(top, a[:, m], out=top)
    e = np.exp(a - top[:, None])
    total = e[:, 0].copy()
    for m in range(1, a.shape[1]):
        total += e[:, m]
    return e / total[:, None]


def _penalty(m: int, f: int, l2: float) -> np.ndarray:
    pen = np.full((m, f), l2)
    pen[:, 0] = RIDGE
    return pen.ravel()


def _hessian(x: np.ndarray, p: np.ndarray, pen: np.ndarray) -> np.ndarray:
    """(M F, M F) the penalised negative log likelihood's Hessian at probabilities p."""
    m, f = p.shape[1], x.shape[1]
    h = np.empty((m, f, m, f))
    for a in range(m):
        for b in range(a, m):
            w = p[:, a] * ((a == b) - p[:, b])
            h[a, :, b, :] = (x * w[:, None]).T @ x
            h[b, :, a, :] = h[a, :, b, :].T
    flat = h.reshape(m * f, m * f)
    flat[np.diag_indices_from(flat)] += pen
    return flat


def _newton(x: np.ndarray, y: np.ndarray, l2: float,
            start: np.ndarray | None = None) -> np.ndarray:
    """(M, F) the penalised maximum-likelihood weights; y (N, M) one-hot; ``start``: the
    weights to start from (default 0; the problem is convex, so only the steps differ)."""
    m, f = y.shape[1], x.shape[1]
    pen = _penalty(m, f, l2)
    w = np.zeros(m * f) if start is None else start.ravel().copy()

    def loss(v: np.ndarray) -> float:
        a = x @ v.reshape(m, f).T
        a -= a.max(axis=1, keepdims=True)
        ll = (y * (a - np.log(np.exp(a).sum(axis=1, keepdims=True)))).sum()
        return float(-ll + 0.5 * (pen * v * v).sum())

    current = loss(w)
    for _ in range(_MAX_NEWTON):
        p = _softmax(x @ w.reshape(m, f).T)
        grad = ((p - y).T @ x).ravel() + pen * w
        step = np.linalg.solve(_hessian(x, p, pen), grad)
        t = 1.0
        while t > 1e-8:                       # backtracking: the loss never rises
            trial = loss(w - t * step)
            if trial <= current:
                break
            t *= 0.5
        w, current = w - t * step, trial
        if np.abs(t * step).max() < TOL:
            break
    return w.reshape(m, f)


@dataclass(frozen=True)
class SoftmaxModes:
    """modes_: names (M,); x_ (N, D) scaled inputs; labels_ (N,) mode indices; l2_ the
    penalty; centre_, spread_ (D,) the standardisation; weights_ (M, F); design_
    (1 + D, 1 + D) the inverse of the linear design matrix X'X (the effective counts)."""

    modes_: tuple[str, ...]
    x_: np.ndarray
    labels_: np.ndarray
    l2_: float
    centre_: np.ndarray
    spread_: np.ndarray
    weights_: np.ndarray
    design_: np.ndarray
    #: (P, 2) the pairs of modes m < m', (P, F, F) the posterior covariance of the
    #: weights of a_m - a_m'
    pairs_: np.ndarray
    pair_cov_: np.ndarray

    @classmethod
    def build(cls, *, x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray,
              l2: float) -> SoftmaxModes:
        """Fit the weights for this penalty (no choice of it)."""
        x = np.asarray(x, dtype=float)
        labels = np.asarray(labels, dtype=int)
        centre, spread = x.mean(axis=0), x.std(axis=0)
        spread = np.where(spread > 0, spread, 1.0)
        f = features((x - centre) / spread)
        w = (np.zeros((len(modes), f.shape[1])) if len(modes) < 2 else
             _newton(f, np.eye(len(modes))[labels], l2))
        lin = f[:, :1 + x.shape[1]]
        gram = lin.T @ lin
        gram[np.diag_indices_from(gram)] += RIDGE        # a constant input: still finite
        pairs, pair_cov = _pair_covariances(f, w, l2)
        return cls(modes, x, labels, float(l2), centre, spread, w, np.linalg.inv(gram),
                   pairs, pair_cov)

    def plug_in(self, z: np.ndarray) -> np.ndarray:
        """(Q, M) the softmax at the fitted weights, at scaled inputs z (Q, D)."""
        z = np.asarray(z, dtype=float)
        if len(self.modes_) < 2:
            return np.ones((len(z), len(self.modes_)))
        return _softmax(features((z - self.centre_) / self.spread_) @ self.weights_.T)

    def probs(self, z: np.ndarray) -> np.ndarray:
        """(Q, M) the predictive mode probabilities at scaled inputs z (Q, D): the
        softmax integrated over the weights' posterior (the module's probit formula)."""
        z = np.asarray(z, dtype=float)
        if len(self.modes_) < 2:
            return np.ones((len(z), len(self.modes_)))
        f = features((z - self.centre_) / self.spread_)
        a = f @ self.weights_.T
        odds = np.ones_like(a)             # 1 + sum_m' exp(-t_mm') per mode m
        for (m, n), cov in zip(self.pairs_, self.pair_cov_, strict=True):
            # the same operations as (a_m - a_n) / sqrt(1 + pi/8 max(f cov f, 0)), clipped
            # to +-_EXP_MAX, in place
            g = f @ cov
            g *= f
            var = g.sum(axis=1)
            np.maximum(var, 0.0, out=var)
            var *= np.pi / 8
            var += 1.0
            t = a[:, m] - a[:, n]
            t /= np.sqrt(var, out=var)
            np.minimum(np.maximum(t, -_EXP_MAX, out=t), _EXP_MAX, out=t)
            odds[:, n] += np.exp(t)
            odds[:, m] += np.exp(np.negative(t, out=t))
        p = np.divide(1.0, odds, out=odds)
        if p.shape[1] >= 8:                # numpy sums 8 columns or more pairwise
            return p / p.sum(axis=1, keepdims=True)
        total = p[:, 0].copy()
        for m in range(1, p.shape[1]):     # p.sum(1)'s sums: in order, column by column
            total += p[:, m]
        p /= total[:, None]
        return p

    def effective(self, z: np.ndarray) -> np.ndarray:
        """(Q,) effective trial counts at z (Q, D): 1 / leverage, at most N."""
        s = (np.asarray(z, dtype=float) - self.centre_) / self.spread_
        lin = np.hstack([np.ones((len(s), 1)), s])
        leverage = ((lin @ self.design_) * lin).sum(axis=1)
        return np.minimum(1.0 / np.maximum(leverage, 1e-300), float(len(self.x_)))

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "softmax", "l2": self.l2_}


def _pair_covariances(f: np.ndarray, w: np.ndarray, l2: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The pairs of modes (P, 2) and the Laplace posterior covariance (P, F, F) of the
    weights of each pair's activation difference, at the fitted weights w (M, F) on the
    features f (N, F). The softmax's free shift of the intercepts u is an eigenvector
    of H with the eigenvalue ``RIDGE`` only; it cancels in the differences, so H + u u'
    (the same differences, well conditioned) is inverted."""
    m, nf = w.shape
    pairs = np.array([(a, b) for a in range(m) for b in range(a + 1, m)], dtype=int)
    if m < 2:
        return pairs.reshape(0, 2), np.zeros((0, nf, nf))
    hess = _hessian(f, _softmax(f @ w.T), _penalty(m, nf, l2))
    shift = np.zeros((m, nf))
    shift[:, 0] = 1.0 / np.sqrt(m)
    cov = np.linalg.inv(hess + np.outer(shift.ravel(), shift.ravel()))
    cov = cov.reshape(m, nf, m, nf)
    out = np.stack([cov[a, :, a] + cov[b, :, b] - cov[a, :, b] - cov[b, :, a]
                    for a, b in pairs])
    return pairs, out


def _held_out(x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray) -> list[float]:
    """The held-out log likelihood of each of ``L2S``: per fold, standardised by its
    training trials, the penalties from the largest down, each fit starting from the
    last one's weights."""
    fold = np.arange(len(x)) % FOLDS
    total = np.zeros(len(L2S))
    onehot = np.eye(len(modes))[labels]
    for k in range(FOLDS):
        test, train = fold == k, fold != k
        if not test.any() or len(set(labels[train])) < 2:
            continue
        centre, spread = x[train].mean(axis=0), x[train].std(axis=0)
        spread = np.where(spread > 0, spread, 1.0)
        f_train = features((x[train] - centre) / spread)
        f_test = features((x[test] - centre) / spread)
        w = None
        for i in reversed(range(len(L2S))):
            w = _newton(f_train, onehot[train], L2S[i], start=w)
            p = _softmax(f_test @ w.T)[np.arange(test.sum()), labels[test]]
            total[i] += float(np.log(np.maximum(p, _FLOOR)).sum())
    return total.tolist()


def fit_softmax(*, x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray
                ) -> SoftmaxModes:
    """The mode model of trials at scaled inputs x (N, D) with labels (N,) into modes,
    l2 by held-out likelihood (ties: the larger)."""
    x = np.asarray(x, dtype=float)
    labels = np.asarray(labels, dtype=int)
    if len(modes) < 2:
        return SoftmaxModes.build(x=x, modes=modes, labels=labels, l2=L2S[-1])
    scores = _held_out(x, modes, labels)
    best = max(range(len(L2S)), key=lambda i: (scores[i], i))
    return SoftmaxModes.build(x=x, modes=modes, labels=labels, l2=L2S[best])
