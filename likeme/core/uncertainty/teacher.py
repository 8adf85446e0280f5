"""The teacher's goals: a Dirichlet belief over what the person asks for, from the
demonstrations watched so far.

A demonstration asks for one decision cell ``(kind, start state, goal)``. Over the cells a
person can ask for (``allowed`` ``(K, S, G)``: the start states, each goal aiming
elsewhere) the belief is

    π ~ Dirichlet(TEACHER_PSEUDO + n),
    E[π_cell] = (TEACHER_PSEUDO + n_cell) / (N_cells TEACHER_PSEUDO + Σ n),

``n`` the demonstrations of each cell watched so far. Its mean is the chance the *next*
demonstration asks for a cell (the Dirichlet-multinomial predictive, exact), and a directed
exploration weights each decision by it (likeme.loops.explore.directed), so trials go to the
decisions the person is likely to need; with no demonstration yet every cell weighs the
same, as self-discovery's.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from likeme.base.errors import DataError
from likeme.core.domain import Domain

__all__ = ["TEACHER_PSEUDO", "allowed_cells", "demonstration_counts", "teacher_weights"]

#: Pseudo-count per cell (1/2, Jeffreys): one demonstration of a cell makes it three times
#: as likely as a cell never asked for, so the belief follows the teacher quickly but never
#: rules a decision out.
TEACHER_PSEUDO = 0.5


def allowed_cells(domain: Domain, *, kinds: Iterable[int] | None = None) -> np.ndarray:
    """``(K, S, G)`` bool: the cells a demonstration can ask for (a start state of the
    domain, a goal whose target is another state; ``kinds``: indices, default all)."""
    d = domain
    targets = np.asarray(d.targets(), dtype=np.int64)
    out = np.zeros((len(d.kinds), len(d.states), len(targets)), dtype=bool)
    rows = list(range(len(d.kinds))) if kinds is None else list(kinds)
    for s in (d.index("state", x) for x in d.start_states):
        out[np.ix_(rows, [s])] = (targets != s)[None, None, :]
    return out


def demonstration_counts(domain: Domain, demos: Iterable[tuple[str, str, str]]) -> np.ndarray:
    """``(K, S, G)`` int64: how often each ``(kind, initial, final)`` demonstration was
    watched (its goal: the first whose target is ``final``); DataError for a final state
    no goal aims at."""
    d = domain
    targets = list(d.targets())
    out = np.zeros((len(d.kinds), len(d.states), len(targets)), dtype=np.int64)
    for kind, initial, final in demos:
        f = d.index("state", final, where="demonstration final")
        if f not in targets:
            raise DataError(f"demonstration final state {final!r} is no goal's target; "
                            f"valid: {', '.join(d.states[t] for t in targets)}")
        out[d.index("kind", kind, where="demonstration kind"),
            d.index("state", initial, where="demonstration initial"), targets.index(f)] += 1
    return out


def teacher_weights(counts: np.ndarray, allowed: np.ndarray, *,
                    pseudo: float = TEACHER_PSEUDO) -> np.ndarray:
    """``(K, S, G)``: the predictive chance the next demonstration asks for each cell
    (see the module; 0 outside ``allowed``). counts: ``(K, S, G)`` demonstrations watched
    (those outside ``allowed`` do not count)."""
    ok = np.asarray(allowed, dtype=bool)
    if not ok.any():
        raise DataError("the teacher's belief has no cell a demonstration could ask for")
    n = np.where(ok, np.asarray(counts, dtype=np.float64), 0.0)
    alpha = np.where(ok, pseudo + n, 0.0)
    return alpha / alpha.sum()
