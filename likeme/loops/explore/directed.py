"""Directed exploration: choose each next batch of trials by what it is expected to change in
the decisions the robot will have to make (likeme.core.uncertainty.value), instead of the same
number of trials for every (kind, state, action).

    from likeme.loops.explore import ExecutorSettings, ExploreSettings
    from likeme.loops.explore.directed import DirectedSettings, explore_directed
    result = explore_directed(settings=ExploreSettings(log="explore.jsonl", seed=0),
                              directed=DirectedSettings(budget=180),
                              executor=ExecutorSettings(workers=2))

Two modes: *self-discovery* (every decision of the domain: each kind, start state and goal
aiming elsewhere) and *demonstration-directed* (``focus=(kind, current, goal)``: only the
decision a watched demonstration asks for; the rows tried are that kind and state's).
What to try next is the TrialChooser's (likeme.loops.explore.planner).

Trials are planned in rounds of ``batch`` (independent of the number of workers). Round
``r``'s choice depends only on the log lines before its first line, so a killed run resumes
to exactly the log an uninterrupted one writes: its last, partial round is recomputed from
the same lines, and its missing trials run and are written in the round's order. Each line
carries ``plan`` (the mode) and ``round``; the trial seeds are the uniform exploration's
(seed, kind, state, action, trial), so the same trial gives the same outcome either way.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError
from likeme.base.seeds import trial_seed
from likeme.loops.explore.executor import (
    DEFAULT_EXECUTOR,
    Executor,
    ExecutorSettings,
    open_executor,
)
from likeme.loops.explore.log import LogContents, LogWriter, read_log, trial_key
from likeme.loops.explore.planner import SELF_DISCOVERY, TrialChooser, plan_name
from likeme.loops.explore.progress import progress_bar
from likeme.loops.explore.setting import (
    check_header,
    check_names,
    domain_of,
    log_header,
    simulated_robot,
)
from likeme.loops.explore.settings import (
    DEFAULT_BATCH,
    DEFAULT_BELIEF,
    DEFAULT_PRIOR,
    DirectedSettings,
    ExploreSettings,
    check_belief,
)
from likeme.loops.trial import TrialSpec, run_trial
from likeme.robot import Robot
from likeme.spec import DomainSpec
from likeme.spec.similarity import resolve_alike

__all__ = ["DEFAULT_BATCH", "DEFAULT_PRIOR", "DEFAULT_BELIEF", "SELF_DISCOVERY", "plan_name",
           "explore_directed", "TrialChooser", "DirectedResult", "DirectedSettings", "check_belief"]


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


def _run_round(specs: list[TrialSpec], done: int, *, pool: Executor, writer: LogWriter,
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


def _check_start(log: Path, contents: LogContents, spec: DomainSpec, planner: TrialChooser,
                 plan: str, seed: int, budget: int) -> list[dict[str, Any]]:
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



def explore_directed(robot: Callable[[], Robot] = simulated_robot, *,
                     settings: ExploreSettings, directed: DirectedSettings,
                     executor: ExecutorSettings = DEFAULT_EXECUTOR, domain: Any = None,
                     pool: Executor | None = None) -> DirectedResult:
    """Spend ``directed.budget`` trials of plan ``directed.focus`` (None: self-discovery) on
    ``settings.log``, resuming what is there, on robots built by ``robot`` (a picklable
    factory, one robot per worker of ``executor``; ``pool``: an open Executor to use
    instead). ``settings.trials``, ``distractors`` and ``appearance`` are the uniform
    exploration's: distractors or appearance here are a DataError. ``domain``: as for
    :func:`likeme.loops.explore.explore`. A budget below the rows that need a first trial is
    a DataError naming ``--budget``."""
    if settings.distractors or settings.appearance:
        raise DataError("--distractors and --appearance are for uniform exploration "
                        "(--trials), not yet for --budget")
    spec = domain_of(robot, domain)  # the DomainSpec the robots speak (see explore)
    dom = spec.domain
    budget, batch, seed, focus = directed.budget, directed.batch, settings.seed, directed.focus
    plan = plan_name(dom, focus) if directed.plan is None else directed.plan
    belief, similarity = resolve_alike(directed.belief, spec)  # shared-alike: kind weights
    default_states = dom.start_states if focus is None else (focus[1],)
    planner = TrialChooser(dom, kinds=check_names(dom, "kind", settings.kinds, dom.kinds),
                      states=check_names(dom, "state", settings.states, default_states),
                      actions=check_names(dom, "action", settings.actions, dom.actions),
                      focus=focus, prior=belief, tau=directed.tau, batch=batch,
                      objective=directed.objective, teacher=directed.teacher,
                      similarity=similarity)
    log = settings.log
    before_any_write = read_log(log, header=True)
    _check_start(log, before_any_write, spec, planner, plan, seed, budget)
    ran = 0
    bar = progress_bar(budget, desc="explore (directed)", enabled=settings.progress)
    try:
        with LogWriter(log, header=log_header(spec, seed=seed)) as writer, \
                open_executor(pool, robot, executor) as active:
            contents = writer.contents  # read under the log's lock
            records = list(contents.records)
            mine = _check_start(log, contents, spec, planner, plan, seed, budget)
            bar.update(min(len(mine), budget))
            before, rnd, have = _rounds(records, plan)
            used_before = len(mine) - have
            if have:
                specs = planner.next_trials(before, max(have, min(batch, budget - used_before)))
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
                specs = planner.next_trials(records, min(batch, budget - used))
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
