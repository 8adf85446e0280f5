"""TransitionModel: maximum likelihood, the Dirichlet prior, unexplored pairs."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core import DataError, Domain, TransitionModel

DOM = Domain(states=["a", "b"], actions=["x", "y"], kinds=["k"])


def _counts():
    c = np.zeros(DOM.shape, dtype=np.int64)
    c[0, 0, 0] = [3, 1]  # (a, x): 3 stay, 1 move
    return c


def test_maximum_likelihood_and_unexplored_rows_are_zero():
    tm = TransitionModel(domain=DOM).fit_counts(_counts())
    assert tm.proba("k", "a", "x") == {"a": 0.75, "b": 0.25}
    assert tm.proba("k", "a", "y") == {"a": 0.0, "b": 0.0}
    np.testing.assert_array_equal(tm.explored_[0], [[True, False], [False, False]])


def test_prior_gives_the_posterior_mean():
    tm = TransitionModel(domain=DOM, prior=1.0).fit_counts(_counts())
    assert tm.proba("k", "a", "x") == pytest.approx({"a": 4 / 6, "b": 2 / 6})
    assert tm.proba("k", "b", "y") == {"a": 0.5, "b": 0.5}
    assert not tm.explored_[0, 1, 1]  # still flagged unexplored


def test_params_stored_untouched_and_validated_on_fit():
    tm = TransitionModel(domain=DOM, prior=-1)
    assert tm.prior == -1
    with pytest.raises(DataError,
                       match="prior must be a number in 0..1000000, aimed, shared or shared-tilt"):
        tm.fit_counts(_counts())
    with pytest.raises(DataError, match="shape"):
        TransitionModel(domain=DOM).fit_counts(np.zeros((1, 2, 2)))
    with pytest.raises(DataError, match="non-negative integers"):
        TransitionModel(domain=DOM).fit_counts(_counts() * -1)
    with pytest.raises(DataError, match="not fitted"):
        TransitionModel(domain=DOM).proba("k", "a", "x")
