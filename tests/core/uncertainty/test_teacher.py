"""The teacher's belief: the Dirichlet-multinomial predictive of the next demonstration's
cell, against the ratio of sequence probabilities, and its bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, LikemeError
from likeme.core.uncertainty.teacher import (
    TEACHER_PSEUDO,
    allowed_cells,
    demonstration_counts,
    teacher_weights,
)


def _sequence_log(counts: np.ndarray, alpha: np.ndarray) -> float:
    """log P(one sequence of demonstrations with these counts) under Dirichlet(alpha)."""
    seen, total = np.zeros_like(alpha), 0.0
    for cell in np.repeat(np.arange(counts.size), counts.reshape(-1)):
        total += math.log((alpha.flat[cell] + seen.flat[cell]) / (alpha.sum() + seen.sum()))
        seen.flat[cell] += 1
    return total


@settings(max_examples=30, deadline=None)
@given(st.lists(st.integers(0, 3), min_size=27, max_size=27))
def test_the_weights_are_the_predictive_of_the_next_demonstration(values):
    d = Domain.default()
    allowed = allowed_cells(d)
    counts = np.where(allowed, np.array(values).reshape(allowed.shape), 0)
    w = teacher_weights(counts, allowed)
    alpha = np.where(allowed, TEACHER_PSEUDO, 0.0)
    base = _sequence_log(counts, alpha)
    for cell in np.flatnonzero(allowed):
        more = counts.copy()
        more.flat[cell] += 1
        assert w.flat[cell] == pytest.approx(math.exp(_sequence_log(more, alpha) - base),
                                             rel=1e-9)
    assert w.sum() == pytest.approx(1.0) and (w[~allowed] == 0).all()


def test_cells_are_the_start_states_toward_another_state():
    d = Domain.default()
    allowed = allowed_cells(d)
    assert allowed.sum() == len(d.kinds) * len(d.start_states) * (len(d.states) - 1)
    for s in set(d.states) - set(d.start_states):
        assert not allowed[:, d.index("state", s)].any()


def test_demonstrations_are_counted_and_checked():
    d = Domain.default()
    kind, start, end = d.kinds[1], d.start_states[0], d.states[-1]
    c = demonstration_counts(d, [(kind, start, end)] * 2)
    assert c.sum() == 2 and c[1, d.index("state", start)].sum() == 2
    with pytest.raises(LikemeError, match="unknown kind .mug.; valid: "):
        demonstration_counts(d, [("mug", start, end)])
