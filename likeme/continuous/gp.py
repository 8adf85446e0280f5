"""A Gaussian process with a squared-exponential ARD kernel plus noise (the journal version's).

    k(z, z') = s2 * exp(-1/2 * sum_d ((z_d - z'_d) / l_d)^2) + n2 * [z == z']

on inputs scaled to about [0, 1], around a linear mean m(z) = [1, z] beta fitted by least
squares (Rasmussen & Williams 2006, section 2.7, with beta at its estimate: a place at a
point and a push from a start are nearly linear, and the SE kernel alone would shrink them
toward a constant at the edges of the data), the residuals standardised per column.
Hyperparameters ``(s2, l_1..l_D, n2)`` maximise the log
marginal likelihood; scikit-learn's ``GaussianProcessRegressor`` (L-BFGS-B, shared
hyperparameters over the output columns) fits them. Prediction is this module's own exact
numpy code from the stored training data and hyperparameters, so a model file needs no
pickle and no refit; a test pins it to scikit-learn's ``predict``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.linalg import cho_solve

__all__ = ["GP", "fit_gp", "linear_mean", "LENGTH_BOUNDS", "NOISE_BOUNDS", "MIN_FIT_POINTS",
           "PRUNE_ERROR"]

#: Length-scale search range on the scaled inputs [unit range]: from 1/100 of a range (a
#: centimetre on a metre-wide table) to 100 ranges (the output ignores that input).
LENGTH_BOUNDS = (1e-2, 1e2)
#: Noise-variance search range [standardised output variance]: 1e-5 (0.3 % of the spread)
#: keeps a few points from being fitted exactly and the Cholesky factor well conditioned;
#: 1 means all of the output is noise.
NOISE_BOUNDS = (1e-5, 1.0)
#: Signal-variance search range [standardised output variance].
SIGNAL_BOUNDS = (1e-3, 1e3)
#: Fewer training points than this: the hyperparameters stay at their start values (a
#: marginal likelihood of one or two points does not determine D + 2 numbers) [count].
MIN_FIT_POINTS = 5
_START = {"signal": 1.0, "length": 0.5, "noise": 0.01}   # start values (standardised units)
#: Points per coefficient the linear mean needs, else it is a constant [count].
LINEAR_PER_INPUT = 2
_JITTER = 1e-10   # [standardised variance] added to the diagonal before the Cholesky
#: The largest change of a prediction's standardised mean or variance from leaving out
#: training points whose kernel factor is negligible (``GP.given``) [standardised units].
PRUNE_ERROR = 1e-9
_GIVEN_CACHE = 64   # starts whose kept training points a GP remembers [count]
_REST_CACHE = 2     # other inputs whose kernel factor a GP remembers [count]


@dataclass(frozen=True)
class GP:
    """A fitted GP: x_ (N, D) scaled inputs, y_ (N, P) targets; signal_, lengths_ (D,),
    noise_ (standardised units); beta_ (D + 1, P) the linear mean, y_std_ (P,) the
    residuals' standardisation. ``beta_``, ``alpha_``, ``chol_`` and ``kinv_`` (the
    inverse of the noisy kernel matrix, so a prediction's variance is one matrix product)
    are derived."""

    x_: np.ndarray
    y_: np.ndarray
    signal_: float
    lengths_: np.ndarray
    noise_: float
    beta_: np.ndarray
    y_std_: np.ndarray
    chol_: np.ndarray
    alpha_: np.ndarray
    kinv_: np.ndarray
    #: given(part) -> (the kept points' factors, K^-1 on them, their other inputs over
    #: the length-scales, those rows' squared norms, alpha on them): a start is asked
    #: many times
    _given: dict[bytes, tuple[Any, ...]] = field(
        default_factory=dict, compare=False, repr=False)
    #: (other inputs, kept points) -> the rest's kernel factor, for inputs asked from
    #: every start (an inference's coarse pass)
    _rest: dict[bytes, np.ndarray] = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def build(cls, *, x: np.ndarray, y: np.ndarray, signal: float, lengths: np.ndarray,
              noise: float, scale: np.ndarray | None = None) -> GP:
        """The GP on (x, y) with these hyperparameters (no fitting). ``scale`` (P,): the
        targets' standard deviation to use when fewer than ``MIN_FIT_POINTS`` cannot
        tell it (default 1)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        lengths = np.asarray(lengths, dtype=float)
        beta = linear_mean(x, y)
        resid = y - _basis(x) @ beta
        std = resid.std(axis=0)
        if len(y) < MIN_FIT_POINTS:
            std = np.ones(y.shape[1]) if scale is None else np.asarray(scale, dtype=float)
        std = np.where(std > 0, std, 1.0)
        k = _kernel(x, x, signal, lengths)
        k[np.diag_indices_from(k)] += noise + _JITTER
        chol = np.linalg.cholesky(k)
        alpha = _solve(chol, resid / std)
        kinv = _solve(chol, np.eye(len(x)))
        return cls(x, y, float(signal), lengths, float(noise), beta, std, chol, alpha, kinv)

    def predict(self, z: np.ndarray, *, shared: int = 0, remember: bool = False
                ) -> tuple[np.ndarray, np.ndarray]:
        """Predictive mean (M, P) and variance (M, P) of a new observation (noise
        included) at scaled inputs z (M, D), in the targets' units. ``shared``: the first
        ``shared`` columns of z are the same in every row (one start position): the
        kernel factors into that part and the rest, and the training points whose factor
        is negligible are left out (``given``; error at most ``PRUNE_ERROR``).
        ``remember`` (with ``shared``): keep the rest's kernel factor, for the same other
        inputs asked again from another start (the same values)."""
        z = np.asarray(z, dtype=float)
        if shared and len(z):
            part = np.ascontiguousarray(z[0, :shared])
            if part.tobytes() not in self._given:
                if len(self._given) >= _GIVEN_CACHE:
                    self._given.clear()
                keep, factor = self.given(part)
                rest = self.x_[keep, shared:] / self.lengths_[shared:]
                self._given[part.tobytes()] = (factor, self.kinv_[np.ix_(keep, keep)],
                                               rest, _row_sq(rest), self.alpha_[keep],
                                               keep.tobytes())
            factor, kinv, rest, rest_sq, alpha, kept = self._given[part.tobytes()]
            other = z[:, shared:]
            key = np.ascontiguousarray(other).tobytes() + kept if remember else b""
            known = self._rest.get(key) if remember else None
            if known is None:
                ks = _scaled_kernel(other / self.lengths_[shared:], rest, rest_sq,
                                    self.signal_)
                if remember:
                    if len(self._rest) >= _REST_CACHE:
                        self._rest.clear()
                    self._rest[key] = ks.copy()
                ks *= factor
            else:
                ks = known * factor
            mean = ks @ alpha
            quad = np.einsum("ij,ij->i", ks @ kinv, ks)
        else:
            ks = _kernel(z, self.x_, self.signal_, self.lengths_)
            mean = ks @ self.alpha_
            quad = np.einsum("ij,ij->i", ks @ self.kinv_, ks)
        var = np.maximum(self.signal_ - quad, 0.0) + self.noise_
        return (mean * self.y_std_ + _basis(z) @ self.beta_,
                var[:, None] * self.y_std_[None, :] ** 2)

    def given(self, part: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The training points that matter when the first len(part) scaled inputs are
        ``part`` (S,): (their indices (K,), their kernel factors a_n (K,)).

        With k(z, x_n) = s2 a_n k'(rest, rest_n), a_n = exp(-1/2 sum_{d<S} ((part_d -
        x_nd) / l_d)^2) and k' <= 1, leaving out a set L of points changes the mean by at
        most s2 sum_L a_n |alpha_n| and the quadratic form of the variance by at most
        |K^-1| (2 |k_kept| |k_L| + |k_L|^2), |k_L| <= s2 sqrt(sum_L a_n^2) and |K^-1| <=
        1 / (noise + jitter); the smallest a_n are left out while both bounds stay below
        ``PRUNE_ERROR`` (standardised units)."""
        d = (np.asarray(part, float) - self.x_[:, :len(part)]) / self.lengths_[:len(part)]
        a = np.exp(-0.5 * (d * d).sum(axis=1))
        order = np.argsort(a, kind="stable")
        s2 = self.signal_
        mean_err = s2 * np.cumsum(a[order] * np.abs(self.alpha_[order]).max(axis=1))
        sq = np.cumsum(a[order] ** 2)
        dropped, kept = s2 * np.sqrt(sq), s2 * np.sqrt(np.maximum(sq[-1] - sq, 0.0))
        var_err = (2 * kept * dropped + dropped ** 2) / (self.noise_ + _JITTER)
        over = np.maximum(mean_err, var_err) > PRUNE_ERROR
        n_drop = int(np.argmax(over)) if over.any() else len(a)   # the first that is not
        keep = np.sort(order[n_drop:])
        return keep, a[keep]

    def to_dict(self) -> dict[str, Any]:
        return {"x": self.x_.tolist(), "y": self.y_.tolist(), "signal": self.signal_,
                "lengths": self.lengths_.tolist(), "noise": self.noise_}


def _basis(x: np.ndarray) -> np.ndarray:
    out = np.empty((len(x), 1 + x.shape[1]))    # np.hstack's values, without its overhead
    out[:, 0] = 1.0
    out[:, 1:] = x
    return out


def linear_mean(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(D + 1, P) least-squares beta of y ~ [1, x] beta; a constant (the mean) when fewer
    than ``LINEAR_PER_INPUT`` points per coefficient would fit it."""
    d = x.shape[1]
    beta = np.zeros((d + 1, y.shape[1]))
    if len(x) < LINEAR_PER_INPUT * (d + 1):
        beta[0] = y.mean(axis=0) if len(y) else 0.0
        return beta
    return np.linalg.lstsq(_basis(x), y, rcond=None)[0]


def _kernel(a: np.ndarray, b: np.ndarray, signal: float, lengths: np.ndarray) -> np.ndarray:
    sb = b / lengths
    return _scaled_kernel(a / lengths, sb, _row_sq(sb), signal)


def _scaled_kernel(sa: np.ndarray, sb: np.ndarray, sb_sq: np.ndarray, signal: float
                   ) -> np.ndarray:
    """The kernel of inputs already divided by the length-scales; sb_sq: sb's rows'
    squared norms."""
    d2 = sa @ sb.T
    d2 *= -2.0
    d2 += _row_sq(sa)[:, None]
    d2 += sb_sq[None, :]
    np.maximum(d2, 0.0, out=d2)
    d2 *= -0.5
    np.exp(d2, out=d2)
    d2 *= signal
    return d2


def _row_sq(a: np.ndarray) -> np.ndarray:
    """(N,) the rows' squared norms of a (N, D), column by column (the same sums as
    ``(a * a).sum(1)``; numpy's reductions over a few columns are slow)."""
    out = a[:, 0] * a[:, 0]
    for d in range(1, a.shape[1]):
        out += a[:, d] * a[:, d]
    return out


def _solve(chol: np.ndarray, y: np.ndarray) -> np.ndarray:
    return cho_solve((chol, True), y)


def fit_gp(*, x: np.ndarray, y: np.ndarray, scale: np.ndarray | None = None) -> GP:
    """Fit the hyperparameters by maximum marginal likelihood (scikit-learn, its default
    L-BFGS-B from the start values, no restarts: deterministic) and return the GP.
    x: (N, D) scaled inputs; y: (N, P) targets; scale: see :meth:`GP.build`."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    d = x.shape[1]
    lengths = np.full(d, _START["length"])
    if len(x) < MIN_FIT_POINTS:
        return GP.build(x=x, y=y, signal=_START["signal"], lengths=lengths,
                        noise=_START["noise"], scale=scale)
    from threadpoolctl import threadpool_limits
    reg = _sklearn(d, fit=True)
    resid = y - _basis(x) @ linear_mean(x, y)
    # One BLAS thread: N x N factorisations this small only lose time to threads (5x on a
    # busy 2-core machine, measured).
    with warnings.catch_warnings(), threadpool_limits(limits=1):
        warnings.simplefilter("ignore")   # a bound reached is an answer, not a fault
        reg.fit(x, resid)
    k = reg.kernel_
    return GP.build(x=x, y=y, signal=float(k.k1.k1.constant_value),
                    lengths=np.atleast_1d(k.k1.k2.length_scale).astype(float),
                    noise=float(k.k2.noise_level))


def _sklearn(d: int, *, fit: bool) -> Any:
    """scikit-learn's regressor with this module's kernel, start values and bounds."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    kernel = (ConstantKernel(_START["signal"], SIGNAL_BOUNDS)
              * RBF(np.full(d, _START["length"]), LENGTH_BOUNDS)
              + WhiteKernel(_START["noise"], NOISE_BOUNDS))
    return GaussianProcessRegressor(kernel=kernel, normalize_y=True, alpha=_JITTER,
                                    optimizer="fmin_l_bfgs_b" if fit else None,
                                    n_restarts_optimizer=0)
