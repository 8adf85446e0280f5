"""A directed exploration's belief: the Dirichlet pseudo-counts its choices are made with,
fitted afresh to the counts before every round.

- a number: that symmetric pseudo-count in every cell;
- ``"aimed"`` (the default): the aimed prior with its stay pool (likeme.core.learning.aimed_prior,
  ``stay=True``), ``base`` where an action aims nowhere;
- ``"shared"``: the shared prior across kinds (likeme.core.learning.shared_prior) on every row
  another kind has tried from the same state with the same action, the aimed belief on
  the rest. A new kind explored next to kinds already known starts from what they did.
- ``"shared-tilt"``: the same with each kind's tilt per motion
  (likeme.core.learning.tilted_prior).
"""

from __future__ import annotations

import numpy as np

from likeme.core.learning.aimed_prior import AIMED, aimed_pseudocounts
from likeme.core.learning.shared_prior import SHARED, shared_pseudocounts
from likeme.core.learning.tilted_prior import SHARED_TILT, tilted_pseudocounts

__all__ = ["belief_pseudocounts"]


def belief_pseudocounts(prior: float | str, counts: np.ndarray, *, aims: np.ndarray,
                        base: float, similarity: np.ndarray | None = None,
                        motions: np.ndarray | None = None) -> float | np.ndarray:
    """The pseudo-counts (a number, or ``(K, S, A, S)``) of belief ``prior`` after
    ``counts`` ``(K, S, A, S)``; ``aims`` ``(A,)`` from likeme.core.learning.aimed_prior.aims;
    ``similarity`` ``(K, K)``: the shared prior's weights (None: all kinds alike);
    ``motions`` ``(A,)`` from likeme.core.learning.tilted_prior.action_motions (read by
    "shared-tilt" only; None: no action has a motion, so no row is tilted)."""
    if prior == AIMED:
        return aimed_pseudocounts(counts, aims, base=base, stay=True)
    if prior == SHARED:
        aimed = aimed_pseudocounts(counts, aims, base=base, stay=True)
        return shared_pseudocounts(counts, base=aimed, similarity=similarity)
    if prior == SHARED_TILT:
        aimed = aimed_pseudocounts(counts, aims, base=base, stay=True)
        motion = np.full(len(aims), -1) if motions is None else motions
        return tilted_pseudocounts(counts, aim=aims, motion=motion, base=aimed,
                                   similarity=similarity)
    return float(prior)
