"""The choice of a directed exploration: what to try next, from the lines of a log (any
plans), for the decisions the robot will have to make (likeme.core.uncertainty.value).

    planner = TrialChooser(domain, kinds=domain.kinds, states=domain.start_states,
                      actions=domain.actions, focus=None, prior=DEFAULT_BELIEF, tau=0.5,
                      batch=DEFAULT_BATCH)
    specs = planner.next_trials(records, size=4)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.core import Domain
from likeme.core.learning.aimed_prior import aims
from likeme.core.learning.experience import DIVERGED
from likeme.core.learning.tilted_prior import action_motions
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE, check_objective, choose_trials
from likeme.loops.explore.belief import belief_pseudocounts
from likeme.loops.explore.settings import DEFAULT_PRIOR, check_belief
from likeme.loops.trial import TrialSpec

__all__ = ["TrialChooser", "plan_name", "SELF_DISCOVERY"]

#: The ``plan`` tag of a self-discovery's log lines.
SELF_DISCOVERY = "self-discovery"


def plan_name(domain: Domain, focus: tuple[str, str, str] | None) -> str:
    """The ``plan`` tag of a directed exploration's log lines."""
    if focus is None:
        return SELF_DISCOVERY
    kind, current, goal = focus
    domain.index("kind", kind, where="focus kind")
    domain.index("state", current, where="focus state")
    if goal not in domain.goals:
        raise DataError(f"unknown goal {goal!r}; valid: {', '.join(domain.goals)}")
    return f"demonstration {kind} {current} {goal}"


class TrialChooser:
    """What to try next, from the lines of a log (any plans) and the exploration's setup."""

    def __init__(self, domain: Domain, *, kinds: Sequence[str], states: Sequence[str],
                 actions: Sequence[str], focus: tuple[str, str, str] | None,
                 prior: float | str, tau: float, batch: int,
                 objective: str = DEFAULT_OBJECTIVE, teacher: np.ndarray | None = None,
                 similarity: np.ndarray | None = None) -> None:
        self.domain, self.tau, self.batch = domain, tau, batch
        self.similarity = similarity  # (K, K) of the shared belief, None: kinds alike
        self.prior = check_belief(prior)
        self.aims = aims(domain)
        self.motions = action_motions(domain)
        self.objective = check_objective(objective)
        d = domain
        self.targets = np.asarray(d.targets(), dtype=np.int64)
        k_idx = [d.index("kind", k) for k in kinds]
        s_idx = [d.index("state", s) for s in states]
        a_idx = [d.index("action", a) for a in actions]
        self.rows = np.zeros(d.shape[:3], dtype=bool)
        self.weights = np.zeros((*d.shape[:2], len(self.targets)))
        if focus is None:
            self.rows[np.ix_(k_idx, s_idx, a_idx)] = True
            for s in s_idx:
                self.weights[np.ix_(k_idx, [s])] = (self.targets != s).astype(float)
        else:
            k, s = d.index("kind", focus[0]), d.index("state", focus[1])
            g = list(d.goals).index(focus[2])
            self.rows[k, s, a_idx] = True
            self.weights[k, s, g] = 1.0
        if teacher is not None:  # (K, S, G): how likely the person asks for each decision
            self.weights = self.weights * np.asarray(teacher, dtype=np.float64)

    def belief(self, counts: np.ndarray) -> float | np.ndarray:
        """The pseudo-counts the choices after ``counts`` are made with
        (likeme.loops.explore.belief: a fixed prior, the aimed or the shared one)."""
        return belief_pseudocounts(self.prior, counts, aims=self.aims, base=DEFAULT_PRIOR,
                                   similarity=self.similarity, motions=self.motions)

    def counts(self, records: Sequence[dict[str, Any]]) -> np.ndarray:
        d = self.domain
        c = np.zeros(d.shape, dtype=np.int64)
        for r in records:
            if r.get("reason") == DIVERGED:  # no outcome of the action: never counts
                continue
            c[d.index("kind", r["kind"]), d.index("state", r["state"]),
              d.index("action", r["action"]), d.index("state", r["next_state"])] += 1
        return c

    def first_trials_needed(self, records: Sequence[dict[str, Any]]) -> int:
        """Rows of this exploration with no trial in ``records``."""
        return int((self.rows & (self.counts(records).sum(axis=-1) == 0)).sum())

    def next_trials(self, records: Sequence[dict[str, Any]], size: int) -> list[TrialSpec]:
        """The next ``size`` (<= batch) trials after ``records``, numbered after each row's
        last trial."""
        d = self.domain
        counts = self.counts(records)
        picks = choose_trials(counts, rows=self.rows, prior=self.belief(counts),
                              targets=self.targets, tau=self.tau, weights=self.weights,
                              batch=size, objective=self.objective)
        last: dict[tuple[str, str, str], int] = {}
        for r in records:
            key = (r["kind"], r["state"], r["action"])
            last[key] = max(last.get(key, -1), int(r["trial"]))
        specs = []
        for k, s, a in picks:
            key = (d.kinds[k], d.states[s], d.actions[a])
            last[key] = last.get(key, -1) + 1
            specs.append(TrialSpec(*key, last[key]))
        return specs
