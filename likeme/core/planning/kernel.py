"""The planner's transitions as sparse rows: ``P(s' | s, a)`` of every (kind, state, action)
by its nonzero entries only, for the backup of :mod:`likeme.core.planning.dp`.

A learned model has few successors per (state, action), and most rows have about as many
as the others: the backup gathers over a table of a common width ``main`` (rows with fewer
successors padded with probability 0), and the few rows with more add the rest of their
entries from a small second table. ``main`` is the width that makes the two tables
smallest together (the gather's work), so a handful of rows with many successors do not
pad every row to their width.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["Kernel"]

_SCATTER = 2  # entries of gather work one overflow row's add-back costs (measured ~2)


def _column_sums(p: np.ndarray, v: np.ndarray, *, out: np.ndarray | None = None) -> np.ndarray:
    """``sum_w p[w, r] * v[w, r]`` of each column r of (width, m) tables, term by term in
    order whatever m: a single column is padded to two, since einsum would sum one column
    by its other (unrolled) loop and give other bits."""
    if p.shape[1] != 1:
        return np.einsum("wr,wr->r", p, v, out=out)
    two = np.einsum("wr,wr->r", np.repeat(p, 2, axis=1), np.repeat(v, 2, axis=1))
    if out is None:
        return two[:1]
    out[:] = two[:1]
    return out


@dataclass(frozen=True)
class Kernel:
    """``P(s' | s, a)`` of ``n_kinds`` kinds as padded sparse rows.

    ``data``/``cols`` (width, K * S * A): the nonzero entries of each row (kind, s, a),
    first, as columns of a fixed-width table (width = most successors of any row; padding
    has probability 0), ``cols`` indexing ``kind * S + s'``.
    """

    n_kinds: int
    n_states: int
    n_actions: int
    data: np.ndarray
    cols: np.ndarray

    @classmethod
    def from_probs(cls, probs: np.ndarray) -> Kernel:
        """From dense ``(n_kinds, n_states, n_actions, n_states)`` probabilities."""
        k, s, a, _ = probs.shape
        flat = probs.reshape(k * s * a, s)
        nz = flat > 0
        width = max(1, int(nz.sum(axis=1).max(initial=0)))
        order = np.argsort(~nz, axis=1, kind="stable")[:, :width]  # nonzero columns first
        data = np.take_along_axis(flat, order, axis=1)
        cols = order + (np.arange(k * s * a) // (s * a))[:, None] * s
        return cls(k, s, a, np.ascontiguousarray(data.T),
                   np.ascontiguousarray(cols.T.astype(np.intp)))

    def backup(self, w: np.ndarray, *, out: np.ndarray,
               scratch: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        """``sum_s' P(s' | s, a) w[g, kind * S + s']`` for every row: ``w`` (G, K * S) ->
        ``out`` (G, K * S * A). One goal at a time, the same calls for one goal or many (the
        same bits); a row's sum is its ``main`` entries in order, plus, for a row with
        more successors, the sum of the rest. (Where ``w`` has one nonzero entry per row,
        e.g. the target's indicator, every order gives the same bits.) ``scratch``: from
        :meth:`scratch`, to reuse across calls."""
        main_data, main_cols, rows, data, cols = self._split
        part, extra = self.scratch() if scratch is None else scratch
        for j in range(len(w)):  # (cols are in range: no bounds check)
            w[j].take(main_cols, out=part, mode="wrap")
            _column_sums(main_data, part, out=out[j])
            if len(rows):
                w[j].take(cols, out=extra, mode="wrap")
                out[j, rows] += _column_sums(data, extra)
        return out

    def backup_rows(self, w: np.ndarray, index: np.ndarray) -> np.ndarray:
        """The backup of only some rows, the same bits as :meth:`backup` gives them:
        ``w`` (G * K * S,) flat, goal first; ``index`` (m,) flat indices into the
        (G, K * S * A) output. Returns (m,). Each row sums its first ``main`` entries,
        then its others (padding adds +0.0, which changes no sum), as :meth:`backup`."""
        n_rows = self.cols.shape[1]
        row = index if len(w) == self.n_kinds * self.n_states else index % n_rows
        cols = self.cols.take(row, axis=1)  # (width, m)
        if row is not index:
            cols += (index // n_rows) * (self.n_kinds * self.n_states)  # the goal's w
        part = w.take(cols, mode="wrap")
        data = self.data.take(row, axis=1)
        main = len(self._split[0])
        out = _column_sums(data[:main], part[:main])
        if main < len(data):
            out += _column_sums(data[main:], part[main:])
        return out

    def rows(self, index: np.ndarray, *,
             out: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """All nonzero entries of rows ``index`` (n,): probabilities and columns, each
        (n, width); ``out``: from :meth:`buffers`."""
        p, c = self.buffers(len(index)) if out is None else out
        self.data_t.take(index, axis=0, out=p, mode="wrap")
        self.cols_t.take(index, axis=0, out=c, mode="wrap")
        return p, c

    def buffers(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Fresh buffers for :meth:`rows` of ``n`` rows."""
        width = self.cols.shape[0]
        return np.empty((n, width)), np.empty((n, width), dtype=np.intp)

    def scratch(self) -> tuple[np.ndarray, np.ndarray]:
        """Fresh buffers for the two gathers of :meth:`backup`."""
        _, main_cols, _, _, cols = self._split
        return np.empty(main_cols.shape), np.empty(cols.shape)

    @cached_property
    def _split(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The first ``main`` entries of every row (data, cols), the rows with more
        successors, and their entries past ``main`` (data, cols)."""
        width, n_rows = self.cols.shape
        count = np.count_nonzero(self.data, axis=0)
        over = np.array([np.count_nonzero(count > m) for m in range(1, width + 1)])
        work = (np.arange(1, width + 1) * n_rows
                + over * (width - np.arange(1, width + 1) + _SCATTER))
        main = int(np.argmin(work)) + 1
        rows = np.flatnonzero(count > main)
        data = np.ascontiguousarray(self.data[main:, rows])
        cols = np.ascontiguousarray(self.cols[main:, rows])
        return self.data[:main], self.cols[:main], rows, data, cols

    @cached_property
    def data_t(self) -> np.ndarray:
        """``data`` row-major: (K * S * A, width)."""
        return np.ascontiguousarray(self.data.T)

    @cached_property
    def cols_t(self) -> np.ndarray:
        """``cols`` row-major: (K * S * A, width)."""
        return np.ascontiguousarray(self.cols.T)
