"""A domain of one decision (goal "right" from "left") over three actions, for the tests of
the value of information (likeme.core.uncertainty.value, likeme.core.uncertainty.correct)."""

from __future__ import annotations

import numpy as np

from likeme.core import Domain


def one_decision(rows: list[list[int]]) -> tuple[Domain, np.ndarray, np.ndarray]:
    """``(domain, counts, weights)``: actions a, b, c from "left" with next-state counts
    ``rows`` ([left, right] each); only the decision toward "right" from "left" matters."""
    dom = Domain(states=["left", "right"], actions=["a", "b", "c"], kinds=["k"],
                 goals={"right": "right"})
    counts = np.zeros(dom.shape, dtype=np.int64)
    counts[0, 0] = rows
    weights = np.zeros((1, 2, 1))
    weights[0, 0] = 1
    return dom, counts, weights
