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
fold n mod FOLDS; ties: the larger, smoother l2). The effective number of trials the
estimate rests on at z, for the act-or-ask rule and the success interval, is the delta
method's: the Beta count whose variance equals the Laplace posterior variance of the least
certain mode's probability, at most N.
"""

from __future__ import annotations

from dataclasses import dataclass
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


def features(s: np.ndarray) -> np.ndarray:
    """(Q, F) features of standardised inputs s (Q, D)."""
    q, d = s.shape
    i, j = np.triu_indices(d)
    out = np.empty((q, 1 + d + len(i)))
    out[:, 0] = 1.0
    out[:, 1:1 + d] = s
    np.multiply(s[:, i], s[:, j], out=out[:, 1 + d:])
    return out


def _softmax(a: np.ndarray) -> np.ndarray:
    a = a - a.max(axis=1, keepdims=True)
    e = np.exp(a)
    return e / e.sum(axis=1, keepdims=True)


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


def _newton(x: np.ndarray, y: np.ndarray, l2: float) -> np.ndarray:
    """(M, F) the penalised maximum-likelihood weights; y (N, M) one-hot."""
    m, f = y.shape[1], x.shape[1]
    pen = _penalty(m, f, l2)
    w = np.zeros(m * f)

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
    penalty; centre_, spread_ (D,) the standardisation; weights_ (M, F); cov_ (M F, M F)
    the Laplace posterior covariance of the weights."""

    modes_: tuple[str, ...]
    x_: np.ndarray
    labels_: np.ndarray
    l2_: float
    centre_: np.ndarray
    spread_: np.ndarray
    weights_: np.ndarray
    cov_: np.ndarray

    @classmethod
    def build(cls, *, x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray,
              l2: float) -> SoftmaxModes:
        """Fit the weights for this penalty (no choice of it)."""
        x = np.asarray(x, dtype=float)
        labels = np.asarray(labels, dtype=int)
        centre, spread = x.mean(axis=0), x.std(axis=0)
        spread = np.where(spread > 0, spread, 1.0)
        f = features((x - centre) / spread)
        if len(modes) < 2:
            w, cov = np.zeros((len(modes), f.shape[1])), np.zeros((0, 0))
        else:
            w = _newton(f, np.eye(len(modes))[labels], l2)
            p = _softmax(f @ w.T)
            cov = np.linalg.inv(_hessian(f, p, _penalty(len(modes), f.shape[1], l2)))
        return cls(modes, x, labels, float(l2), centre, spread, w, cov)

    def probs(self, z: np.ndarray) -> np.ndarray:
        """(Q, M) mode probabilities at scaled inputs z (Q, D)."""
        z = np.asarray(z, dtype=float)
        if len(self.modes_) < 2:
            return np.ones((len(z), len(self.modes_)))
        return _softmax(features((z - self.centre_) / self.spread_) @ self.weights_.T)

    def effective(self, z: np.ndarray) -> np.ndarray:
        """(Q,) effective trial counts at z (Q, D): min over the modes of p (1 - p) /
        var(p), var by the delta method on the weights' Laplace covariance; at most N."""
        z = np.asarray(z, dtype=float)
        n_all = float(len(self.x_))
        if len(self.modes_) < 2:
            return np.full(len(z), n_all)
        f = features((z - self.centre_) / self.spread_)
        p = _softmax(f @ self.weights_.T)
        m, nf = self.weights_.shape
        # var(p_a) = sum_bc J_ab J_ac f' C_bc f with J_ab = p_a (d_ab - p_b)
        c = self.cov_.reshape(m, nf, m, nf).transpose(1, 0, 2, 3).reshape(nf, -1)
        quad = ((f @ c).reshape(len(z), m, m, nf) * f[:, None, None, :]).sum(-1)
        jac = p[:, :, None] * (np.eye(m)[None] - p[:, None, :])             # (Q, M, M)
        var = np.einsum("qab,qbc,qac->qa", jac, quad, jac)
        binom = p * (1 - p)
        n = np.where(var > 0, binom / np.maximum(var, 1e-300), n_all)
        n = np.where(binom > 1e-12, n, n_all).min(axis=1)
        return np.minimum(n, n_all)

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "softmax", "l2": self.l2_}


def _held_out(x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray, l2: float) -> float:
    fold = np.arange(len(x)) % FOLDS
    total = 0.0
    for k in range(FOLDS):
        test, train = fold == k, fold != k
        if not test.any() or len(set(labels[train])) < 2:
            continue
        fit = SoftmaxModes.build(x=x[train], modes=modes, labels=labels[train], l2=l2)
        p = fit.probs(x[test])
        total += float(np.log(np.maximum(p[np.arange(test.sum()), labels[test]],
                                         _FLOOR)).sum())
    return total


def fit_softmax(*, x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray
                ) -> SoftmaxModes:
    """The mode model of trials at scaled inputs x (N, D) with labels (N,) into modes,
    l2 by held-out likelihood (ties: the larger)."""
    x = np.asarray(x, dtype=float)
    labels = np.asarray(labels, dtype=int)
    if len(modes) < 2:
        return SoftmaxModes.build(x=x, modes=modes, labels=labels, l2=L2S[-1])
    scores = [_held_out(x, modes, labels, l2) for l2 in L2S]
    best = max(range(len(L2S)), key=lambda i: (scores[i], i))
    return SoftmaxModes.build(x=x, modes=modes, labels=labels, l2=L2S[best])
