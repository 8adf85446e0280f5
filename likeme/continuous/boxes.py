"""Where in an action's parameter range an integrand lives: boxes found by a coarse pass.

Parameters are handled in the unit cube u (θ = low + u (high - low)), where the prior is
uniform. A coarse scrambled Sobol pass over the whole cube predicts each mode's outcome;
the box of the points whose mode mean comes within a reach of a point (plus the mean's
own sd times ``EXPLAIN_SD`` and a margin for the pass's spacing), padded by one spacing,
holds all of that mode's non-negligible mass there. Sobol points use fixed seeds, so the
same question gets the same answer every run.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.stats import qmc

from likeme.continuous.model import ActionModel, Prediction

__all__ = ["Box", "sobol_unit", "theta", "sd", "find_box", "refine", "intersect", "sample",
           "EXPLAIN_SD", "N_COARSE", "N_BOX"]

#: A mode's outcome reaches a point when its mean is within this many of its sd [sd]
#: (beyond, a Gaussian's density is below e^-18 of its peak).
EXPLAIN_SD = 6.0
#: Sobol points of the coarse pass over a whole range, and within each box [count].
N_COARSE, N_BOX = 1024, 512

Box = tuple[np.ndarray, np.ndarray]


@lru_cache(maxsize=16)
def sobol_unit(n: int, d: int, seed: int) -> np.ndarray:
    """(n, d) scrambled Sobol points in the unit cube, n a power of 2 (cached, read-only)."""
    pts = qmc.Sobol(d=d, scramble=True, seed=np.random.default_rng(seed)).random_base2(
        int(np.log2(n)))
    pts.setflags(write=False)
    return pts


def theta(m: ActionModel, u: np.ndarray) -> np.ndarray:
    """Parameters (Q, P) of unit-cube points u (Q, P)."""
    return m.low_ + u * (m.high_ - m.low_)


def sd(pred: Prediction) -> np.ndarray:
    """(Q, M) the larger coordinate's predictive sd per mode [m] (NaN: no positions)."""
    return np.sqrt(np.maximum(pred.var[..., 0], pred.var[..., 1]))   # not max(-1): slow


def find_box(u: np.ndarray, box: Box, pred: Prediction, k: int, point: np.ndarray,
             reach: float) -> Box | None:
    """The box (within ``box``, whose points ``u`` gave ``pred``) of the points whose
    mode-k mean is within ``reach`` + ``EXPLAIN_SD`` sd + the spacing's margin of
    ``point`` in both coordinates; None when no point is."""
    pad = (box[1] - box[0]) * len(u) ** (-1.0 / u.shape[1])
    mean = pred.mean[:, k]
    # how far the mean can move between neighbouring points: the means' spread times
    # twice the share of the box a spacing covers
    spread = max(float(np.ptp(mean[:, 0])), float(np.ptp(mean[:, 1])))
    margin = spread * float(np.max(pad / np.maximum(box[1] - box[0], 1e-12))) * 2
    gap = np.maximum(np.abs(mean[:, 0] - point[0]), np.abs(mean[:, 1] - point[1]))
    var = pred.var[:, k]                       # sd(pred)[:, k], for mode k only
    keep = ((gap < reach + EXPLAIN_SD * np.sqrt(np.maximum(var[:, 0], var[:, 1])) + margin)
            & (pred.p_modes[:, k] > 1e-6))
    if not keep.any():
        return None
    return np.clip(u[keep].min(0) - pad, 0, 1), np.clip(u[keep].max(0) + pad, 0, 1)


def sample(box: Box, seed: int) -> tuple[np.ndarray, float]:
    """(N_BOX Sobol points in ``box``, the box's volume in the unit cube)."""
    lo, hi = box
    return lo + sobol_unit(N_BOX, len(lo), seed) * (hi - lo), float(np.prod(hi - lo))


def refine(m: ActionModel, start: np.ndarray, coarse: Prediction, k: int,
           point: np.ndarray, reach: float) -> Box | None:
    """The box of mode k reaching ``point`` from the coarse pass, refined once."""
    d = len(m.names_)
    whole = (np.zeros(d), np.ones(d))
    box = find_box(sobol_unit(N_COARSE, d, 0), whole, coarse, k, point, reach)
    if box is None:
        return None
    u, _ = sample(box, 1)
    return find_box(u, box, m.predict(start, theta(m, u), [k]), k, point, reach)


def intersect(a: Box | None, b: Box | None) -> Box | None:
    """The common box of two (None when they do not overlap)."""
    if a is None or b is None:
        return None
    lo, hi = np.maximum(a[0], b[0]), np.minimum(a[1], b[1])
    return (lo, hi) if np.all(hi > lo) else None
