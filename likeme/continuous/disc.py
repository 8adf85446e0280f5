"""P(|X - g| < r) for a Gaussian X ~ N(mu, diag(s1^2, s2^2)): the chance of landing near g.

Exactly, P = int_{g1-r}^{g1+r} phi1(x) [Phi2(g2 + w(x)) - Phi2(g2 - w(x))] dx with
w(x) = sqrt(r^2 - (x - g1)^2). With x = g1 + r sin t the integrand is smooth in t (the
square root's kink at the circle's ends goes away); the outer axis is the one with the
smaller standard deviation (the inner one's step across the circle's edge is then the
softer); the range is cut to where phi1 is not negligible (mu1 +- ``CUT`` s1, dropping
< 2e-9 of its mass) and integrated by Gauss-Legendre with ``NODES`` nodes. Its error,
measured against scipy's adaptive ``dblquad`` over sigma/r from 1/50 to 20
(tests/continuous/test_disc.py): below ``DISC_ERROR``.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

__all__ = ["disc_probability", "NODES", "CUT", "DISC_ERROR"]

#: Gauss-Legendre nodes over the cut range [count].
NODES = 24
#: The x range kept: mu1 +- CUT standard deviations [sd].
CUT = 6.0
#: The stated absolute error of :func:`disc_probability` (what its test asserts).
DISC_ERROR = 1e-6
_T, _W = np.polynomial.legendre.leggauss(NODES)
# the nodes' sin and cos over the whole circle, computed as for any row: (t_lo + half)
# is 0 there and t = half * _T
_HALF = 0.5 * (np.arcsin(np.ones(1)) - np.arcsin(-np.ones(1)))
_WHOLE = np.sin(_HALF[:, None] * _T)[0], np.cos(_HALF[:, None] * _T)[0]


def disc_probability(*, mean: np.ndarray, var: np.ndarray, goal: np.ndarray,
                     radius: float) -> np.ndarray:
    """P(|X - goal| < radius) for X ~ N(mean, diag(var)), elementwise over broadcast
    shapes. mean, goal: (..., 2) [m]; var: (..., 2) [m^2]; radius [m]. Returns (...)."""
    mean, var, goal = (np.asarray(a, float) for a in (mean, var, goal))
    s = np.sqrt(np.maximum(var, 1e-30))
    flip = s[..., 0] > s[..., 1]          # the outer axis is the narrower one
    # (np.where on the two columns, not a broadcast and take_along_axis: the same values,
    # a fifth of the fixed cost of a call)
    m1, m2 = np.where(flip, mean[..., 1], mean[..., 0]), np.where(flip, mean[..., 0],
                                                                  mean[..., 1])
    s1, s2 = np.where(flip, s[..., 1], s[..., 0]), np.where(flip, s[..., 0], s[..., 1])
    g1, g2 = np.where(flip, goal[..., 1], goal[..., 0]), np.where(flip, goal[..., 0],
                                                                  goal[..., 1])
    # (np.minimum of np.maximum: np.clip's values, without its overhead)
    lo = np.minimum(np.maximum((np.maximum(g1 - radius, m1 - CUT * s1) - g1) / radius,
                               -1.0), 1.0)
    hi = np.minimum(np.maximum((np.minimum(g1 + radius, m1 + CUT * s1) - g1) / radius,
                               -1.0), 1.0)
    t_lo, t_hi = np.arcsin(lo), np.arcsin(np.maximum(hi, lo))
    half = 0.5 * (t_hi - t_lo)
    t = (t_lo + half)[..., None] + half[..., None] * _T           # (..., NODES)
    sin, cos = _sin_cos(t, (lo == -1.0) & (hi == 1.0))
    x = g1[..., None] + radius * sin
    w = radius * cos
    pdf = np.exp(-0.5 * ((x - m1[..., None]) / s1[..., None]) ** 2) / (
        np.sqrt(2 * np.pi) * s1[..., None])
    band = (ndtr((g2[..., None] + w - m2[..., None]) / s2[..., None])
            - ndtr((g2[..., None] - w - m2[..., None]) / s2[..., None]))
    return np.minimum(np.maximum((pdf * band * w * _W).sum(-1) * half, 0.0), 1.0)


def _sin_cos(t: np.ndarray, whole: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sin and cos of the nodes t (..., NODES); ``whole`` (...): the rows whose range is
    the whole circle (t_lo = -pi/2, t_hi = pi/2), whose nodes are ``_WHOLE`` exactly."""
    if t.ndim != 2 or not whole.any():
        return np.sin(t), np.cos(t)
    if whole.all():
        return np.broadcast_to(_WHOLE[0], t.shape), np.broadcast_to(_WHOLE[1], t.shape)
    sin, cos = np.empty_like(t), np.empty_like(t)
    sin[whole], cos[whole] = _WHOLE
    part = ~whole
    sin[part], cos[part] = np.sin(t[part]), np.cos(t[part])
    return sin, cos

