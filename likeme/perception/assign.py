"""The assignment of tracks to detections: exhaustive, as a table holds only a few objects.

Among all assignments of rows (tracks) to columns (detections) whose every pair's cost is
within its row's gate (and finite), the one with the most pairs, then the least total cost.
Not greedy closest-pairs-first: that swaps identities when two distances nearly tie.

Speed: the common frame needs no search. When every row that can be matched at all has
one cheapest column, cheaper than its next by more than CLEAR, and no two rows share it,
that assignment is the search's answer (it has the most pairs, and any other with as
many costs at least CLEAR more: far above the search's own 1e-12 tie tolerance), so it
is taken as it is; otherwise the exhaustive search runs
(``tests/perception/test_segment_fast.py`` pins the two equal).
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["best_assignment"]

TIE = 1e-12    # a total this much lower than the best so far replaces it (float noise)
CLEAR = 1e-9   # a cheapest column this much cheaper than the next is clearly the row's


def best_assignment(rows: list[int], cols: list[int], cost: Callable[[int, int], float],
                    gates: list[float]) -> list[tuple[int, int]]:
    """The assignment of rows to cols (cost(row, col) <= gates[row], finite) with the most
    pairs, then the least total cost; exhaustive (at most max_objects + 1 tracks)."""
    if not rows or not cols:
        return []
    c = {(r, k): cost(r, k) for r in rows for k in cols}
    clear = _clear(rows, cols, c, gates)
    return clear if clear is not None else _search(rows, cols, c, gates)


def _clear(rows: list[int], cols: list[int], c: dict, gates: list[float]
           ) -> list[tuple[int, int]] | None:
    """Each matchable row with its own clearly cheapest column, or None (module docstring)."""
    pairs: list[tuple[int, int]] = []
    taken: set[int] = set()
    for r in rows:
        best = second = math.inf
        pick = -1
        for k in cols:
            x = c[r, k]
            if x <= gates[r] and x < math.inf:
                if x < best:
                    best, second, pick = x, best, k
                elif x < second:
                    second = x
        if pick < 0:
            continue              # matchable with nothing: unmatched in every assignment
        if second - best <= CLEAR or pick in taken:
            return None
        taken.add(pick)
        pairs.append((r, pick))
    return pairs


def _search(rows: list[int], cols: list[int], c: dict, gates: list[float]
            ) -> list[tuple[int, int]]:
    """The exhaustive search: every assignment, row by row (a row unmatched first)."""
    best: list = [0, 0.0, []]

    def search(i: int, used: frozenset, pairs: list, total: float) -> None:
        if i == len(rows):
            if len(pairs) > best[0] or (len(pairs) == best[0] and total < best[1] - TIE):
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
