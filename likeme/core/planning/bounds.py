"""Action elimination for the planner's backward induction: back up only the (state, action)
rows that may still be a state's best, with the same bits as backing up every row.

With ``h`` steps left, ``Q_h(s, a) = -kappa(a) + sum_s' P(s' | s, a) W_{h-1}(s')``. Two facts
bound it without computing it:

- **an upper bound.** From one step to the next, ``Q`` of a row grows by at most the largest
  growth of ``W`` over all states (its probabilities sum to at most 1). So a row last
  computed ``t`` steps ago is at most its value then plus the growths since (plus
  ``SLACK`` for rounding).
- **a lower bound.** ``W`` never decreases from one step to the next (more steps left never
  hurt: the robot can always ask), and a float sum of non-negative terms in a fixed order
  does not decrease when its terms do not. So every value computed at an earlier step is
  at most today's, and the largest of a state's last computed values is at most its best
  today. The step checks that ``W`` did not decrease, exactly; where it did (it cannot,
  but a caller's costs might find a way), every row is backed up.

A row whose upper bound is below the tie cut of its state's lower bound can be neither the
best action nor tied with it (:func:`likeme.core.planning.dp.first_max`), so it keeps its stale,
lower value, which no comparison of the step can pick. The rows that may be best are
backed up by :meth:`likeme.core.planning.kernel.Kernel.backup_rows`, the same bits as the full
backup; when they are more than ``FULL_SHARE`` of all rows, the full backup is cheaper.
Late in a long horizon the values settle (the growth shrinks geometrically), and a few
rows per state remain: on the planning benchmark (100 states x 60 actions, H = 10) the
last steps back up about a hundred rows of 6000.
"""

from __future__ import annotations

import numpy as np

from likeme.core.planning.kernel import Kernel

__all__ = ["SLACK", "FULL_SHARE", "Pruned"]

#: Rounding allowance of the bounds [normalised utility]: a backup's float error is below
#: width * 2**-53 of its terms (about 1e-14 for a hundred successors), so 1e-9 covers it
#: many times over and is still far below the gaps that leave rows out.
SLACK = 1e-9
#: Back up every row when more than this share of them may be best: a chosen row costs
#: about seven rows of the full backup (three gathers of every entry of the widest row
#: instead of one of the common width), measured on the planning benchmark.
FULL_SHARE = 0.125


class Pruned:
    """The backups of one solve: ``n`` (goal, kind, state) pairs x ``a`` actions, goal
    first, for ``n_goals`` goals; ``kappa`` (a,) the normalised action costs; ``live``
    (n,) bool, the pairs from which the goal can still be reached; ``prune``
    False backs up every row at every step (the reference the tests compare with)."""

    def __init__(self, kernel: Kernel, kappa: np.ndarray, n_goals: int, live: np.ndarray, *,
                 prune: bool = True) -> None:
        self.kernel, self.kappa, self.n_goals = kernel, kappa, n_goals
        # a dead pair's successors are dead (W = 0 for good): its Q is -kappa at every
        # step, exact since the first backup, so it never needs another
        self.dead = np.where(live, 0.0, np.inf)
        self.prune = prune
        # (n, a) the bounds of Q less each goal's growth of W since the first backup
        # (exact less it where computed), so that the growth is added once per goal
        self.upper: np.ndarray | None = None
        self.grown = np.zeros(n_goals)  # that growth, per goal

    def backup(self, w: np.ndarray, before: np.ndarray | None, qv: np.ndarray,
               floor: np.ndarray) -> None:
        """``qv`` (n, a) becomes ``Q`` of the next step for ``W = w`` (n,): exact on every
        row that may be best or tie with it, a lower bound elsewhere. ``before`` (n,): the
        W of the last call (None on the first); ``floor`` (n,): the tie cut of each
        pair's best value of the last step (at most today's cut)."""
        index = self._rows(w, before, floor) if self.prune and before is not None else None
        if index is None:
            ks = self.kernel.n_kinds * self.kernel.n_states
            self.kernel.backup(w.reshape(self.n_goals, ks), out=qv.reshape(self.n_goals, -1))
            qv -= self.kappa
            if self.upper is None:
                self.upper = np.empty_like(qv)
            np.copyto(self.upper, qv)
            self.grown[:] = 0.0
        else:
            values = self.kernel.backup_rows(w, index)
            values -= self.kappa.take(index % qv.shape[1])
            qv.put(index, values)
            shift = self.grown[0] if self.n_goals == 1 else self.grown.take(
                index // (qv.size // self.n_goals))
            assert self.upper is not None  # set with the first full backup
            self.upper.put(index, values - shift)

    def _rows(self, w: np.ndarray, before: np.ndarray, floor: np.ndarray) -> np.ndarray | None:
        """Flat indices of the rows that may be best now; None where W decreased or when
        they are more than ``FULL_SHARE`` of all rows."""
        growth = np.subtract(w, before)
        if growth.min() < 0:
            return None
        if self.n_goals == 1:
            self.grown += growth.max() + 2 * SLACK  # one for the bound, one for the floor
            floor = floor - self.grown[0]
        else:
            self.grown += growth.reshape(self.n_goals, -1).max(axis=1) + 2 * SLACK
            floor = floor - np.repeat(self.grown, len(w) // self.n_goals)
        floor += self.dead
        may = self.upper >= floor[:, None]
        if np.count_nonzero(may) > FULL_SHARE * may.size:
            return None  # too many: the full backup is cheaper
        return np.flatnonzero(may)
