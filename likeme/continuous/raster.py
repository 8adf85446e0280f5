"""Outcome densities on a raster, and their mass within a tolerance of every raster point.

A mixture of axis-aligned Gaussians, sum_j w_j N(mu_j, diag(v_j)), is put on a C x C
raster of cells as each cell's exact mass (differences of the normal CDF at the cell
edges; the Gaussian is separable, so the sum over j is one matrix product). Its mass
within r of each cell centre is then one convolution with a disc stencil (the share of
each cell inside the disc, from ``SUPER`` x ``SUPER`` sub-samples): for every candidate
goal at once, the hit probabilities the goal posterior integrates.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from scipy.signal import fftconvolve
from scipy.special import ndtr

from likeme.continuous.model import Prediction

__all__ = ["bin_masses", "within", "SUPER", "PRUNE", "CUT_SD"]

#: Sub-samples per cell side for the disc's coverage of a cell [count].
SUPER = 4
#: Mixture terms lighter than this share of the heaviest are left out [share].
PRUNE = 1e-9
#: A Gaussian this many sd outside the raster puts nothing in it [sd].
CUT_SD = 6.0


def bin_masses(pred: Prediction, edges: Sequence[np.ndarray], weight: np.ndarray,
               modes: Sequence[int]) -> np.ndarray:
    """(C, C): sum_j weight_j sum_{m in modes} p_jm * mass of N(mu_jm, var_jm) per cell.
    edges: the cells' x and y edges (C + 1,) each [m]."""
    out = np.zeros((len(edges[0]) - 1, len(edges[1]) - 1))
    lo = np.array([e[0] for e in edges])
    hi = np.array([e[-1] for e in edges])
    for m in modes:
        w = weight * pred.p_modes[:, m]
        s = np.sqrt(pred.var[:, m])
        mu = pred.mean[:, m]
        keep = w > PRUNE * max(float(w.max(initial=0.0)), 1e-300)
        for k in range(2):    # not .all(-1): numpy's reductions over 2 columns are slow
            keep &= (mu[:, k] > lo[k] - CUT_SD * s[:, k]) & (mu[:, k] < hi[k] + CUT_SD * s[:, k])
        if not keep.any():
            continue
        mu, s, w = mu[keep], s[keep], w[keep]
        a, b = (np.diff(ndtr((e[None, :] - mu[:, k, None]) / s[:, k, None]), axis=1)
                for k, e in enumerate(edges))                    # (J, C) each
        out += a.T @ (w[:, None] * b)
    return out


@lru_cache(maxsize=4)   # the numerator's and the denominator's of one inference
def _stencil(radius: float, cell: float) -> np.ndarray:
    n = int(np.ceil(radius / cell)) + 1
    sub = (np.arange(SUPER) + 0.5) / SUPER - 0.5
    c = np.arange(-n, n + 1)[:, None] + sub[None, :]           # (2n+1, SUPER) [cells]
    d2 = (c[:, None, :, None] ** 2 + c[None, :, None, :] ** 2) * cell ** 2
    return (d2 < radius ** 2).mean(axis=(2, 3))


def within(masses: np.ndarray, *, radius: float, cell: float) -> np.ndarray:
    """(C, C) the mass within ``radius`` [m] of each cell centre (cells ``cell`` [m])."""
    return np.maximum(fftconvolve(masses, _stencil(radius, cell), mode="same"), 0.0)
