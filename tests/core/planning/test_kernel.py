"""The planner's sparse transitions: its backup is the dense product, rows with more
successors than the common width included, and the target's indicator gives the very bits
of ``P(target | s, a)``."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core.planning.kernel import Kernel


def _probs(seed: int, n_kinds: int, n_states: int, n_actions: int) -> np.ndarray:
    """Sparse rows of varied width: most with 1-3 successors, a few with every state."""
    rng = np.random.default_rng(seed)
    probs = np.zeros((n_kinds, n_states, n_actions, n_states))
    for idx in np.ndindex(n_kinds, n_states, n_actions):
        width = n_states if rng.random() < 0.1 else int(rng.integers(1, 4))
        succ = rng.choice(n_states, size=min(width, n_states), replace=False)
        probs[idx][succ] = rng.dirichlet(np.ones(len(succ)))
    return probs


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 2), st.integers(6, 12), st.integers(1, 5),
       st.integers(1, 3))
def test_backup_is_the_dense_product(seed, n_kinds, n_states, n_actions, n_goals):
    probs = _probs(seed, n_kinds, n_states, n_actions)
    kernel = Kernel.from_probs(probs)
    w = np.random.default_rng(seed + 1).random((n_goals, n_kinds * n_states))
    out = kernel.backup(w, out=np.empty((n_goals, probs[..., 0].size)))
    for g in range(n_goals):
        want = np.einsum("ksat,kt->ksa", probs, w[g].reshape(n_kinds, n_states))
        np.testing.assert_allclose(out[g], want.reshape(-1), rtol=1e-13, atol=1e-15)


def test_rows_wider_than_the_common_width_are_added_back():
    probs = _probs(0, 1, 12, 5)
    kernel = Kernel.from_probs(probs)
    main, _, rows, _, _ = kernel._split
    assert 0 < len(rows) < probs[..., 0].size and len(main) < kernel.data.shape[0]
    for t in range(12):  # the target's indicator: one nonzero term per row, exact
        w = (np.arange(12) == t).astype(float)[None]
        out = kernel.backup(w, out=np.empty((1, probs[..., 0].size)))
        np.testing.assert_array_equal(out[0], probs[..., t].reshape(-1))
