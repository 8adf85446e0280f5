"""P(mode | start, params) as a smoothed frequency: the mode model of version-1 model files.

Model files of version 2 use ``likeme.continuous.logit``; this estimator reads version 1.

A trial's *mode* is how it ended (completed, or the robot's reason it did not: dropped,
unstable ..., or the object left the table; ``likeme.continuous.trials``). With M modes
seen and the N trials' scaled inputs z_n, the probability of mode m at z is the
kernel-weighted frequency with a symmetric Dirichlet pseudo-count (Nadaraya-Watson):

    w_n(z) = exp(-|z - z_n|^2 / (2 h^2))
    P(m | z) = (sum_n w_n(z) [m_n = m] + PSEUDO / M) / (sum_n w_n(z) + PSEUDO)

The bandwidth h is the one of ``BANDWIDTHS`` with the highest leave-one-out log likelihood
of the trials' own modes (a likelihood choice, as the GP's hyperparameters are). ``h = inf``
is the plain count frequency, the discrete model's answer. ``sum_n w_n(z)`` is the number
of trials the estimate effectively rests on.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["ModeModel", "fit_modes", "BANDWIDTHS", "PSEUDO"]

#: Candidate bandwidths on the scaled inputs [unit range]; inf: no smoothing (counts).
BANDWIDTHS = (0.05, 0.1, 0.2, 0.4, 0.8, float("inf"))
#: Dirichlet pseudo-count spread over the modes seen [trials]: one trial's worth, so a
#: point far from every trial gets the uniform mode distribution, not 0/0.
PSEUDO = 1.0


@dataclass(frozen=True)
class ModeModel:
    """modes_: names (M,); x_ (N, D) scaled inputs; labels_ (N,) mode indices;
    bandwidth_: h (inf: counts)."""

    modes_: tuple[str, ...]
    x_: np.ndarray
    labels_: np.ndarray
    bandwidth_: float

    def weights(self, z: np.ndarray) -> np.ndarray:
        """(Q, N) kernel weights of the trials at scaled inputs z (Q, D)."""
        z = np.asarray(z, dtype=float)
        if not np.isfinite(self.bandwidth_):
            return np.ones((len(z), len(self.x_)))
        d2 = z @ self.x_.T
        d2 *= -2.0
        d2 += (z * z).sum(1)[:, None]
        d2 += (self.x_ * self.x_).sum(1)[None, :]
        np.maximum(d2, 0.0, out=d2)
        d2 *= -0.5 / self.bandwidth_ ** 2
        return np.exp(d2, out=d2)

    def probs(self, z: np.ndarray) -> np.ndarray:
        """(Q, M) mode probabilities at z (Q, D)."""
        return self.predict(z)[0]

    def effective(self, z: np.ndarray) -> np.ndarray:
        """(Q,) effective trial counts at z (Q, D)."""
        return self.predict(z)[1]

    def predict(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Q, M) mode probabilities and (Q,) effective trial counts at z (Q, D)."""
        onehot = np.eye(len(self.modes_))[self.labels_]
        if not np.isfinite(self.bandwidth_):      # the plain counts, the same everywhere
            n = np.full(len(z), float(len(self.x_)))
            counts = np.broadcast_to(onehot.sum(axis=0), (len(z), len(self.modes_)))
        else:
            w = self.weights(z)
            n, counts = w.sum(axis=1), w @ onehot
        p = (counts + PSEUDO / len(self.modes_)) / (n + PSEUDO)[:, None]
        return p, n

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "kernel", "bandwidth": (self.bandwidth_ if
                np.isfinite(self.bandwidth_) else None)}


def _loo(d2: np.ndarray, labels: np.ndarray, m: int, h: float) -> float:
    """Leave-one-out log likelihood of the labels with bandwidth h; d2: (N, N) squared
    distances between the trials' inputs."""
    w = np.exp(-0.5 * d2 / h ** 2) if np.isfinite(h) else np.ones_like(d2)
    np.fill_diagonal(w, 0.0)
    same = (labels[:, None] == labels[None, :])
    p = ((w * same).sum(1) + PSEUDO / m) / (w.sum(1) + PSEUDO)
    return float(np.log(p).sum())


def fit_modes(*, x: np.ndarray, modes: tuple[str, ...], labels: np.ndarray) -> ModeModel:
    """The mode model of trials at scaled inputs x (N, D) with labels (N,) into modes;
    the bandwidth by leave-one-out likelihood (ties: the smoother, later one)."""
    x = np.asarray(x, dtype=float)
    labels = np.asarray(labels, dtype=int)
    sq = (x * x).sum(1)
    d2 = np.maximum(sq[:, None] + sq[None, :] - 2.0 * x @ x.T, 0.0)
    scores = [_loo(d2, labels, len(modes), h) for h in BANDWIDTHS]
    best = max(range(len(BANDWIDTHS)), key=lambda i: (scores[i], i))
    return ModeModel(modes, x, labels, BANDWIDTHS[best])
