"""The assignment of tracks to detections: exhaustive, as a table holds only a few objects.

Among all assignments of rows (tracks) to columns (detections) whose every pair's cost is
within its row's gate (and finite), the one with the most pairs, then the least total cost.
Not greedy closest-pairs-first: that swaps identities when two distances nearly tie.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["best_assignment"]


def best_assignment(rows: list[int], cols: list[int], cost: Callable[[int, int], float],
                    gates: list[float]) -> list[tuple[int, int]]:
    """The assignment of rows to cols (cost(row, col) <= gates[row], finite) with the most
    pairs, then the least total cost; exhaustive (at most max_objects + 1 tracks)."""
    c = {(r, k): cost(r, k) for r in rows for k in cols}
    best: list = [0, 0.0, []]

    def search(i: int, used: frozenset, pairs: list, total: float) -> None:
        if i == len(rows):
            if len(pairs) > best[0] or (len(pairs) == best[0] and total < best[1] - 1e-12):
                best[:] = [len(pairs), total, list(pairs)]
            return
        search(i + 1, used, pairs, total)  # row i unmatched
        for k in cols:
            if k not in used and c[rows[i], k] <= gates[rows[i]] and c[rows[i], k] < math.inf:
                pairs.append((rows[i], k))
                search(i + 1, used | {k}, pairs, total + c[rows[i], k])
                pairs.pop()

    search(0, frozenset(), [], 0.0)
    return best[2]
