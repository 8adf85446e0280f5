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
               mode: int, seen: dict[int, tuple[np.ndarray, ...]] | None = None
               ) -> np.ndarray:
    """(C, C): sum_j weight_j p_j * mass of N(mu_j, var_j) per cell, for the mode ``mode``
    of the prediction's Q inputs. edges: the cells' x and y edges (C + 1,) each [m].
    ``seen``: mode -> (rows, their x and y cell masses (R, C) each) of earlier terms at
    the same inputs, used when they hold this term's rows and else extended: terms that
    share their inputs share the normal CDFs (the same values)."""
    out = np.zeros((len(edges[0]) - 1, len(edges[1]) - 1))
    lo = np.array([e[0] for e in edges])
    hi = np.array([e[-1] for e in edges])
    w = weight * pred.p_modes[:, mode]
    s = np.sqrt(pred.var[:, mode])
    mu = pred.mean[:, mode]
    keep = w > PRUNE * max(float(w.max(initial=0.0)), 1e-300)
    for k in range(2):    # not .all(-1): numpy's reductions over 2 columns are slow
        keep &= (mu[:, k] > lo[k] - CUT_SD * s[:, k]) & (mu[:, k] < hi[k] + CUT_SD * s[:, k])
    rows = np.flatnonzero(keep)
    if not len(rows):
        return out
    old = None if seen is None else seen.get(mode)
    at = None if old is None else np.minimum(np.searchsorted(old[0], rows), len(old[0]) - 1)
    if old is not None and at is not None and np.array_equal(old[0][at], rows):
        a, b = (old[1], old[2]) if len(at) == len(old[0]) else (old[1][at], old[2][at])
    else:
        a, b = (np.diff(ndtr((e[None, :] - mu[rows, k, None]) / s[rows, k, None]), axis=1)
                for k, e in enumerate(edges))                    # (R, C) each
        if seen is not None and (old is None or len(rows) > len(old[0])):
            seen[mode] = (rows, a, b)
    out += a.T @ (w[rows, None] * b)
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
