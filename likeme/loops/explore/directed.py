"""Directed exploration: choose each next batch of trials by what it is expected to change in
the decisions the robot will have to make (likeme.core.uncertainty.value), instead of the same
number of trials for every (kind, state, action).

    from likeme.loops.explore.directed import explore_directed
    result = explore_directed(log="explore.jsonl", budget=180, seed=0, workers=2)

Two modes: *self-discovery* (every decision of the domain: each kind, start state and goal
aiming elsewhere) and *demonstration-directed* (``focus=(kind, current, goal)``: only the
decision a watched demonstration asks for; the rows tried are that kind and state's).

Trials are planned in rounds of ``batch`` (independent of the number of workers). Round
``r``'s choice depends only on the log lines before its first line, so a killed run resumes
to exactly the log an uninterrupted one writes: its last, partial round is recomputed from
the same lines, and its missing trials run and are written in the round's order. Each line
carries ``plan`` (the mode) and ``round``; the trial seeds are the uniform exploration's
(seed, kind, state, action, trial), so the same trial gives the same outcome either way.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.core import Domain
from likeme.core.decisions.inference import check_tau
from likeme.core.learning.aimed_prior import AIMED, aims
from likeme.core.learning.experience import DIVERGED
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE, check_objective, choose_trials
from likeme.loops.explore.belief import belief_pseudocounts
from likeme.loops.explore.executor import open_executor
from likeme.loops.explore.log import LogWriter, read_log, trial_key
from likeme.loops.explore.pool import RobotPool
from likeme.loops.explore.progress import progress_bar
from likeme.loops.explore.setting import (
    check_header,
    check_names,
    domain_of,
    log_header,
    simulated_robot,
)
from likeme.loops.trial import TrialSpec, run_trial
from likeme.robot import Robot
from likeme.spec.similarity import SHARED_ALIKE, check_alike_prior, resolve_alike

__all__ = ["DEFAULT_BATCH", "DEFAULT_PRIOR", "DEFAULT_BELIEF", "plan_name", "explore_directed",
           "Planner", "DirectedResult", "check_belief"]

#: Trials chosen per round: small, so each choice sees nearly all the evidence; enough to
#: keep two workers busy (rounds are fixed by this, never by the number of workers).
DEFAULT_BATCH = 4
#: Pseudo-count of the exploration's own belief where the aimed prior gives none, and the
#: usual numeric ``--belief`` (Jeffreys: 1/2 per next state): with 0, one success would make
#: a row certain and it would never be tried again.
DEFAULT_PRIOR = 0.5
#: The belief a directed exploration chooses with unless told: the aimed prior with its stay
#: pool (likeme.core.learning.aimed_prior, ``stay=True``), DEFAULT_PRIOR where an action
#: aims nowhere.
#: On the study's bank it decides right more often at 180 trials than DEFAULT_PRIOR alone,
#: and than without the stay pool, on seeds neither was developed on (README).
DEFAULT_BELIEF = AIMED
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


class Planner:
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
                                   similarity=self.similarity)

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

    def choose(self, records: Sequence[dict[str, Any]], size: int) -> list[TrialSpec]:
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


def check_belief(prior: object) -> float | str:
    """A directed exploration's ``--belief``: AIMED, SHARED, or a pseudo-count >= 0
    (DataError listing them, and SHARED_ALIKE, which explore_directed resolves first): the
    values a model's prior takes (check_model_prior)."""
    checked = check_alike_prior(prior, flag="--belief")
    if checked == SHARED_ALIKE:
        raise DataError(f"--belief {SHARED_ALIKE} needs the domain; explore_directed "
                        "resolves it")
    return checked


def _check(budget: object, batch: object) -> tuple[int, int]:
    for flag, value in (("--budget", budget), ("--batch", batch)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise DataError(f"{flag} must be a positive integer, got {value!r}")
    return int(budget), int(batch)  # type: ignore[arg-type]


def _rounds(records: list[dict[str, Any]], plan: str) -> tuple[list[dict[str, Any]], int, int]:
    """(lines before the last round of ``plan``, that round's number, its lines so far);
    (all lines, next round, 0) when the plan has no line yet."""
    mine = [i for i, r in enumerate(records) if r.get("plan") == plan]
    if not mine:
        return records, 0, 0
    last_round = records[mine[-1]]["round"]
    first = next(i for i in mine if records[i]["round"] == last_round)
    return records[:first], int(last_round), sum(
        1 for i in mine if records[i]["round"] == last_round)


@dataclass(frozen=True)
class DirectedResult:
    """What a directed exploration did (the fields of ExploreResult, plus its plan).

    records: this plan's log records in log order; ran / reused: trials run now / found in
    the log; rounds: rounds planned so far; counts: (K, S, A, S) trials of every plan in the
    log (the evidence the next choice would see)."""

    log: Path
    plan: str
    budget: int
    records: list[dict[str, Any]]
    ran: int
    reused: int
    torn_line: int
    rounds: int
    counts: np.ndarray
    disagreements: Counter

    @property
    def n_disagreements(self) -> int:
        return sum(self.disagreements.values())


def _run_round(specs: list[TrialSpec], done: int, *, pool: RobotPool, writer: LogWriter,
               seed: int, tags: dict[str, Any], bar: Any) -> list[dict[str, Any]]:
    """Run ``specs[done:]`` and write them in ``specs`` order (a kill leaves a prefix)."""
    todo = specs[done:]
    jobs = [(spec, trial_seed(seed, "explore", *spec)) for spec in todo]
    ready: dict[int, dict[str, Any]] = {}
    written: list[dict[str, Any]] = []
    for index, record in pool.run(run_trial, jobs):
        ready[index] = {**record, **tags}
        while len(written) in ready:
            writer.write(ready[len(written)])
            written.append(ready.pop(len(written)))
            bar.update(1)
    return written


def _check_seeds(log: Path, mine: list[dict[str, Any]], seed: int) -> None:
    for record in mine:
        key = trial_key(record)
        if record["seed"] != trial_seed(seed, "explore", *key):
            raise DataError(f"{log}: trial {'/'.join(map(str, key))} was recorded with another "
                            f"--seed (its trial seed is {record['seed']}); rerun with that "
                            "run's --seed or give a new --log")


def _check_start(log: Path, contents: Any, spec: Any, planner: Planner, plan: str, seed: int,
                 budget: int) -> list[dict[str, Any]]:
    """This plan's records in ``contents``, after the checks a start needs."""
    check_header(log, contents.header, spec, seed)
    mine = [r for r in contents.records if r.get("plan") == plan]
    _check_seeds(log, mine, seed)
    if not mine:
        needed = planner.first_trials_needed(contents.records)
        if budget < needed:
            raise DataError(f"--budget {budget} is below the {needed} (kind, state, action) "
                            f"rows that need a first trial; give --budget >= {needed}")
    return mine


def explore_directed(robot: Callable[[], Robot] | None = None, *, log: str | Path,
                     budget: int, domain: Any = None,
                     kinds: Sequence[str] | None = None, states: Sequence[str] | None = None,
                     actions: Sequence[str] | None = None,
                     focus: tuple[str, str, str] | None = None, seed: int = 0,
                     workers: int = 1, batch: int = DEFAULT_BATCH,
                     prior: float | str = DEFAULT_BELIEF, tau: float = 0.5,
                     objective: str = DEFAULT_OBJECTIVE, progress: bool = False,
                     pool: RobotPool | None = None,
                     teacher: np.ndarray | None = None,
                     plan: str | None = None) -> DirectedResult:
    """Spend ``budget`` trials of plan ``focus`` (None: self-discovery) on ``log``, resuming
    what is there. ``prior`` and ``tau``: the belief (a pseudo-count, AIMED, SHARED or
    SHARED_ALIKE: likeme.spec.similarity) and threshold
    the choices are made for; ``objective``: what they serve
    (likeme.core.uncertainty.objectives.OBJECTIVES); ``teacher``: ``(K, S, G)`` weight of
    each decision (likeme.core.uncertainty.teacher), None: all alike; ``plan``: the plan's tag
    in the log (None: plan_name's; likeme.loops.teacher_loop gives each demonstration's
    trials their own). A budget below the
    rows that need a first trial is a DataError naming ``--budget``."""
    robot = simulated_robot if robot is None else robot
    spec = domain_of(robot, domain)  # the DomainSpec the robots speak (see explore)
    domain = spec.domain
    budget, batch = _check(budget, batch)
    prior, similarity = resolve_alike(prior, spec)  # "shared-alike": weights of the kinds
    prior, tau = check_belief(prior), check_tau(tau)
    plan = plan_name(domain, focus) if plan is None else plan
    default_states = domain.start_states if focus is None else (focus[1],)
    planner = Planner(domain, kinds=check_names(domain, "kind", kinds, domain.kinds),
                      states=check_names(domain, "state", states, default_states),
                      actions=check_names(domain, "action", actions, domain.actions),
                      focus=focus, prior=prior, tau=tau, batch=batch, objective=objective,
                      teacher=teacher, similarity=similarity)
    log = Path(log)
    before_any_write = read_log(log, header=True)
    _check_start(log, before_any_write, spec, planner, plan, seed, budget)
    ran = 0
    bar = progress_bar(budget, desc="explore (directed)", enabled=progress)
    try:
        with LogWriter(log, header=log_header(spec, seed=seed)) as writer, \
                open_executor(pool, robot, workers=workers) as active:
            contents = writer.contents  # read under the log's lock
            records = list(contents.records)
            mine = _check_start(log, contents, spec, planner, plan, seed, budget)
            bar.update(min(len(mine), budget))
            before, rnd, have = _rounds(records, plan)
            used_before = len(mine) - have
            if have:
                specs = planner.choose(before, max(have, min(batch, budget - used_before)))
                logged = [trial_key(r) for r in records[len(before):] if r.get("plan") == plan]
                if [tuple(s) for s in specs[:have]] != logged:
                    raise DataError(f"{log}: round {rnd} of {plan!r} is not what this "
                                    "--budget/--batch/--belief/--tau/--objective would "
                                    "choose; rerun with the settings that wrote it or give "
                                    "a new --log")
                new = _run_round(specs, have, pool=active, writer=writer, seed=seed,
                                 tags={"plan": plan, "round": rnd}, bar=bar)
                records += new
                ran += len(new)
                rnd += 1
            used = sum(1 for r in records if r.get("plan") == plan)
            while used < budget:
                specs = planner.choose(records, min(batch, budget - used))
                new = _run_round(specs, 0, pool=active, writer=writer, seed=seed,
                                 tags={"plan": plan, "round": rnd}, bar=bar)
                records += new
                used += len(new)
                ran += len(new)
                rnd += 1
    finally:
        bar.close()
    mine = [r for r in records if r.get("plan") == plan]
    disagreements = Counter((r["kind"], r.get("true_state"), r["next_state"]) for r in mine
                            if "true_state" in r and r["true_state"] != r["next_state"])
    return DirectedResult(log=log, plan=plan, budget=budget, records=mine, ran=ran,
                          reused=len(mine) - ran, torn_line=contents.torn_line, rounds=rnd,
                          counts=planner.counts(records), disagreements=disagreements)
