"""The exact evidence of a Dirichlet-multinomial row, drawn the slow way: the reference the
prior tests hold the closed forms to."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["polya_log"]


def polya_log(row: np.ndarray, alpha: np.ndarray) -> float:
    """log P(one sequence with these counts) under Dirichlet(alpha): the urn, draw by draw."""
    seen = np.zeros_like(alpha)
    total = 0.0
    for s in np.repeat(np.arange(len(row)), row.astype(int)):
        total += math.log((alpha[s] + seen[s]) / (alpha.sum() + seen.sum()))
        seen[s] += 1
    return total
