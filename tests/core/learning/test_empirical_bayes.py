"""Empirical Bayes (likeme.core.learning.empirical_bayes): the Dirichlet-multinomial evidence
against an independent derivation (the Polya urn's sequential predictive), and the fitted prior
against a brute-force search."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import DataError
from likeme.core.learning.empirical_bayes import PRIOR_RANGE, fit_prior, log_evidence


def _urn(row: list[int], alpha: float) -> float:
    """log P(one sequence with these counts): trial t lands in s with (c_s + α)/(t + Sα)."""
    seen, total = [0] * len(row), 0.0
    for s, c in enumerate(row):
        for _ in range(c):
            t = sum(seen)
            total += math.log((seen[s] + alpha) / (t + len(row) * alpha))
            seen[s] += 1
    return total


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(st.integers(0, 6), min_size=3, max_size=3), min_size=1,
                max_size=4), st.floats(0.01, 20.0))
def test_evidence_is_the_polya_urn(rows, alpha):
    counts = np.array(rows)
    expected = sum(_urn(r, alpha) for r in rows if sum(r) > 0)
    assert log_evidence(counts, alpha) == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_fit_is_the_maximum_of_a_brute_force_grid():
    rng = np.random.default_rng(3)
    theta = rng.dirichlet([0.7, 0.7, 0.7], size=40)
    counts = np.array([rng.multinomial(10, p) for p in theta])
    fitted = fit_prior(counts)
    grid = np.exp(np.linspace(*np.log(PRIOR_RANGE), 20001))
    brute = grid[int(np.argmax(log_evidence(counts, grid)))]
    assert fitted == pytest.approx(brute, rel=2e-3)
    assert 0.3 < fitted < 1.6  # and near the prior the rows were drawn from
    assert log_evidence(counts, fitted) >= log_evidence(counts, brute) - 1e-9


def test_no_trials_is_refused():
    with pytest.raises(DataError, match="--prior eb needs trials"):
        fit_prior(np.zeros((2, 3)))
