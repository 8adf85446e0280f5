"""Table I *executed*: every approach actually run on the robot, M times per demonstration.

For each kind, demonstration type (place / push) and interesting demonstration, the
human demonstrates once and the robot watches it through perception. Then, from the
demonstration's start state:

- trajectory: the robot repeats the motion it saw toward the final state it saw
  (``domain.mimic``), M times;
- goal-based: it runs the action Algorithm 2 decides, M times (none when impossible);
- interactive: as goal-based, except that when the decision is to ask, the human is
  asked and does it (placing the object in the goal's target state), M times.

A run succeeds when the object ends in the demonstrated final state (the robot's
ground truth; what its camera sees when a robot offers no ground truth). Each run's
seed comes from (seed, kind, start, action, m), so identical runs — the same action from
the same start, asked for by two approaches or two demonstrations — are run once and
shared, which is exactly what running them again would give.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from likeme.core import Model, decide, demonstrations
from likeme.experiments.cache import RunCache
from likeme.explore import RobotPool, TrialSpec, progress_bar, run_trial, trial_seed
from likeme.imitate import Seen, human_helps, watch_demonstration

__all__ = ["DemoRun", "ExecutedTable", "executed_table"]


@dataclass(frozen=True)
class DemoRun:
    """One demonstration and what each approach achieved on it (success rates over M)."""

    kind: str
    motion: str
    initial: str
    final: str
    seen: Seen
    trajectory_action: str | None
    decision: Any
    rates: dict[str, float]


@dataclass(frozen=True)
class ExecutedTable:
    """rates: {kind: {motion: {approach: rate}}}; demos: every DemoRun; runs: robot and
    human runs made now; reused: runs taken from the cache; disagreements: robot runs
    where perception and ground truth disagreed on the final state."""

    rates: dict[str, dict[str, dict[str, float]]]
    demos: list[DemoRun]
    runs: int
    reused: int
    disagreements: int


def _watch_task(robot: Any, kind: str, initial: str, final: str, motion: str,
                seed: int) -> dict[str, Any]:
    seen = watch_demonstration(robot, kind=kind, initial=initial, final=final, motion=motion,
                               seed=seed)
    return seen.__dict__.copy()


def _help_task(robot: Any, kind: str, start: str, target: str, seed: int) -> dict[str, Any]:
    seen, truth = human_helps(robot, kind=kind, start=start, target=target, motion="place",
                              seed=seed)
    return {"next_state": seen, "true_state": truth}


def _run_all(pool: RobotPool, cache: RunCache, jobs: dict[tuple, tuple[Callable, tuple]],
             bar: Any) -> int:
    todo = [(key, job) for key, job in jobs.items() if key not in cache]
    bar.update(len(jobs) - len(todo))
    by_task: dict[Callable, list[tuple[tuple, tuple]]] = {}
    for key, (task, args) in todo:
        by_task.setdefault(task, []).append((key, args))
    for task, items in by_task.items():
        for index, value in pool.run(task, [args for _, args in items]):
            cache.put(items[index][0], value)
            bar.update(1)
    return len(todo)


def _robot_key(kind: str, start: str, action: str, m: int, seed: int) -> tuple:
    return ("robot", kind, start, action, m, trial_seed(seed, "execute", kind, start, action, m))


def _help_key(kind: str, start: str, target: str, m: int, seed: int) -> tuple:
    return ("human", kind, start, target, m, trial_seed(seed, "help", kind, start, target, m))


def executed_table(model: Model, robot: Callable[[], Any], *, executions: int = 10,
                   tau: float = 0.5, seed: int = 0, workers: int = 1, progress: bool = False,
                   kinds: Sequence[str] | None = None, cache: RunCache | None = None,
                   pool: RobotPool | None = None,
                   confidence: float | None = None) -> ExecutedTable:
    """Run every approach on every demonstration ``executions`` times (see module doc),
    for ``kinds`` (default: all the domain's kinds); ``confidence`` as in ``decide``."""
    if executions < 1:
        raise ValueError(f"executions must be >= 1, got {executions}")
    domain = model.domain
    cache = RunCache(None) if cache is None else cache
    own_pool = pool is None
    pool = RobotPool(robot, workers=workers) if pool is None else pool
    kinds = tuple(domain.kinds if kinds is None else kinds)
    cases = [(k, mo, i, f) for k in kinds for mo in domain.motions
             for i, f in demonstrations(domain)]
    watch_jobs = {("watch", k, i, f, mo, trial_seed(seed, "demonstrate", k, i, f, mo)):
                  (_watch_task, (k, i, f, mo, trial_seed(seed, "demonstrate", k, i, f, mo)))
                  for k, mo, i, f in cases}
    bar = progress_bar(len(watch_jobs), desc="demonstrate", enabled=progress)
    try:
        ran = _run_all(pool, cache, watch_jobs, bar)
        bar.close()
        plans = []
        run_jobs: dict[tuple, tuple[Callable, tuple]] = {}
        for (k, mo, i, f), key in zip(cases, watch_jobs, strict=True):
            seen = Seen(**cache.get(key))
            traj = (domain.mimic(motion=seen.motion, final=seen.final)
                    if seen.motion in domain.motions else None)
            decision = decide(model, kind=k, initial=seen.initial, final=seen.final, tau=tau,
                              current=i, confidence=confidence)
            target = domain.goals[decision.goal]
            for m in range(executions):
                for action in {traj, decision.action} - {None}:
                    rk = _robot_key(k, i, action, m, seed)
                    run_jobs[rk] = (run_trial, (TrialSpec(k, i, action, m), rk[-1]))
                if decision.ask_human:
                    hk = _help_key(k, i, target, m, seed)
                    run_jobs[hk] = (_help_task, (k, i, target, hk[-1]))
            plans.append((k, mo, i, f, seen, traj, decision, target))
        bar = progress_bar(len(run_jobs), desc="execute", enabled=progress)
        ran += _run_all(pool, cache, run_jobs, bar)
    finally:
        bar.close()
        if own_pool:
            pool.close()
    demos = [_score(plan, cache, executions, seed) for plan in plans]
    robot_runs = [cache.get(key) for key in run_jobs if key[0] == "robot"]
    wrong = sum(r["next_state"] != r["true_state"] for r in robot_runs)
    total = len(watch_jobs) + len(run_jobs)
    return ExecutedTable(rates=_average(demos, kinds, domain.motions), demos=demos, runs=ran,
                         reused=total - ran, disagreements=wrong)


def _score(plan: tuple, cache: RunCache, executions: int, seed: int) -> DemoRun:
    k, mo, i, f, seen, traj, decision, target = plan

    def robot_rate(action: str | None) -> float:
        if action is None:
            return 0.0
        runs = [cache.get(_robot_key(k, i, action, m, seed)) for m in range(executions)]
        return float(np.mean([r["true_state"] == f for r in runs]))

    goal_based = robot_rate(decision.action)
    if decision.ask_human:
        helped = [cache.get(_help_key(k, i, target, m, seed)) for m in range(executions)]
        interactive = float(np.mean([(h["true_state"] or h["next_state"]) == f
                                     for h in helped]))
    else:
        interactive = goal_based
    rates = {"trajectory": robot_rate(traj), "goal_based": goal_based,
             "interactive": interactive}
    return DemoRun(k, mo, i, f, seen, traj, decision, rates)


def _average(demos: list[DemoRun], kinds: Sequence[str],
             motions: Sequence[str]) -> dict[str, dict[str, dict[str, float]]]:
    out: dict[str, dict[str, dict[str, float]]] = {}
    for kind in kinds:
        out[kind] = {}
        for motion in motions:
            rows = [d.rates for d in demos if d.kind == kind and d.motion == motion]
            out[kind][motion] = {a: float(np.mean([r[a] for r in rows]))
                                 for a in ("trajectory", "goal_based", "interactive")}
    return out
