"""Table I *executed*: every approach actually run on the robot, M times per demonstration,
through the one Algorithm 2 loop (``likeme.loops.imitate``: :func:`~likeme.loops.imitate.look`,
:func:`~likeme.loops.imitate.choose`, :func:`~likeme.loops.imitate.perform`,
:func:`~likeme.loops.imitate.score`).

For each kind, demonstration motion and interesting demonstration, the human
demonstrates once and the robot watches it through perception. Then, M times from the
demonstration's start state, on a fresh scene per run m: the robot perceives its object,
decides, and each approach does its deed (trajectory: the motion it saw; goal-based: the
decided action; interactive: that action when confident, else the human helps). A run is
scored as ``likeme.loops.imitate`` scores every episode: the object ends in the demonstrated
final state, by the robot's ground truth (else its camera).

Run m's scene comes from (seed, kind, start, m) whatever the approach, so identical
deeds (the same action from the same start, chosen by two approaches or two
demonstrations) are run once and shared, which is exactly what running them again
would give.

A demonstration perception flags uncertain is asked for by the interactive approach
(``perception-uncertain``); the person then does what they demonstrated. With ``strips``,
each demonstration's watch also writes what the robot saw there (``demoNN.png``, the strip
of ``likeme watch --overlay``), for the report.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.files import make_folder
from likeme.base.seeds import trial_seed
from likeme.core import DataError, Decision, Model, demonstrations
from likeme.experiments.cache import RunCache
from likeme.experiments.settings import DEFAULT_REPRODUCE, ReproduceSettings
from likeme.loops.explore import (
    DEFAULT_EXECUTOR,
    Executor,
    ExecutorSettings,
    domain_of,
    make_executor,
    progress_bar,
)
from likeme.loops.imitate import (
    APPROACHES,
    Deed,
    Done,
    ImitateSettings,
    Seen,
    choose,
    look,
    perform,
    score,
)
from likeme.loops.seen import watch_demonstration
from likeme.loops.trial import demonstrating
from likeme.robot import Robot, check_model_domain

__all__ = ["DemoRun", "ExecutedTable", "executed_table"]


@dataclass(frozen=True)
class DemoRun:
    """One demonstration and what each approach achieved on it (success rates over M);
    decisions: Algorithm 2's decision in each run (from the state the robot perceived its
    object in); deeds: approach -> the deed of each run."""

    kind: str
    motion: str
    initial: str
    final: str
    seen: Seen
    decisions: list[Decision]
    deeds: dict[str, list[Deed]]
    rates: dict[str, float]
    strip: Path | None = None

    @property
    def decision(self) -> Decision:
        """The first run's decision (runs differ only where perception did)."""
        return self.decisions[0]


@dataclass(frozen=True)
class ExecutedTable:
    """rates: {kind: {motion: {approach: rate}}}; demos: every DemoRun; runs: scenes
    looked at and deeds done now; reused: those taken from the cache; disagreements: robot
    runs where perception and ground truth disagreed on the final state."""

    rates: dict[str, dict[str, dict[str, float]]]
    demos: list[DemoRun]
    runs: int
    reused: int
    disagreements: int


def _watch_task(robot: Robot, kind: str, initial: str, final: str, motion: str,
                seed: int, strip: str | None = None) -> dict[str, Any]:
    return watch_demonstration(demonstrating(robot), kind=kind, initial=initial, final=final,
                               motion=motion, seed=seed, strip=strip).__dict__.copy()


def _look_task(robot: Robot, kind: str, start: str, seed: int) -> str:
    return look(robot, kind=kind, start=start, seed=seed)


def _do_task(robot: Robot, kind: str, start: str, deed: list, seed: int) -> dict[str, Any]:
    return perform(robot, kind=kind, start=start, deed=Deed(*deed), seed=seed).__dict__.copy()


def _run_all(pool: Executor, cache: RunCache, jobs: dict[tuple, tuple[Callable, tuple]],
             desc: str, progress: bool, redo: Callable[[tuple], bool] = lambda _: False) -> int:
    """Run the jobs not in the cache (or to ``redo`` anyway), caching each value."""
    todo = [(key, job) for key, job in jobs.items() if key not in cache or redo(key)]
    bar = progress_bar(len(jobs), desc=desc, enabled=progress, initial=len(jobs) - len(todo))
    try:
        by_task: dict[Callable, list[tuple[tuple, tuple]]] = {}
        for key, (task, args) in todo:
            by_task.setdefault(task, []).append((key, args))
        for task, items in by_task.items():
            for index, value in pool.run(task, [args for _, args in items]):
                cache.put(items[index][0], value)
                bar.update(1)
    finally:
        bar.close()
    return len(todo)


def _scene(seed: int, kind: str, start: str, m: int) -> int:
    return trial_seed(seed, "imitate", kind, start, m)


def executed_table(model: Model, robot: Callable[[], Robot], *, spec: Any = None,
                   settings: ReproduceSettings = DEFAULT_REPRODUCE,
                   executor: ExecutorSettings = DEFAULT_EXECUTOR, pool: Executor | None = None,
                   cache: RunCache | None = None,
                   strips: str | Path | None = None) -> ExecutedTable:
    """Run every approach on every demonstration ``settings.executions`` times (see module
    doc), for ``settings.kinds`` (default: all the domain's kinds), deciding with its
    ``tau`` and ``confidence`` (as in ``decide``) on scenes from its ``seed``; its trials
    and prior are the model's business and not read here. ``spec``: the robots' DomainSpec
    (default: see ``likeme.loops.explore.domain_of``). Robots: built by ``robot`` in
    ``executor``'s workers (see ``likeme.loops.explore.ExecutorSettings``), or an open
    ``pool``. ``cache``: finished runs, reused (default: none kept). ``strips``: a folder
    (created) for each demonstration's picture of what the robot saw (a cached watch
    without its picture is watched again)."""
    executions, tau, seed = settings.executions, settings.tau, settings.seed
    confidence, progress = settings.confidence, settings.progress
    if executions < 1:
        raise DataError(f"executions must be >= 1, got {executions}")
    spec = domain_of(robot, spec)
    check_model_domain(model.domain, spec)
    domain = model.domain
    cache = RunCache(None) if cache is None else cache
    own_pool = pool is None
    pool = make_executor(robot, executor) if pool is None else pool
    kinds = tuple(domain.kinds if settings.kinds is None else settings.kinds)
    cases = [(k, mo, i, f) for k in kinds for mo in domain.motions
             for i, f in demonstrations(domain)]
    watch_keys = {c: ("watch", c[0], c[2], c[3], c[1],
                      trial_seed(seed, "demonstrate", c[0], c[2], c[3], c[1])) for c in cases}
    look_keys = {(k, i, m): ("look", k, i, m, _scene(seed, k, i, m))
                 for k, _, i, _ in cases for m in range(executions)}
    pictures = _strip_paths(strips, cases, watch_keys)
    try:
        ran = _run_all(pool, cache, {key: (_watch_task, (*key[1:], pictures.get(key)))
                                     for key in watch_keys.values()}, "demonstrate", progress,
                       redo=lambda key: key in pictures and not Path(pictures[key]).exists())
        ran += _run_all(pool, cache, {key: (_look_task, (key[1], key[2], key[4]))
                                      for key in look_keys.values()}, "look", progress)
        plans, do_jobs = [], {}
        rules = {a: ImitateSettings.one_step(a, tau=tau, confidence=confidence)
                 for a in APPROACHES}
        for case in cases:
            k, mo, i, f = case
            seen = Seen(**cache.get(watch_keys[case]))
            deeds: dict[str, list[Deed]] = {a: [] for a in APPROACHES}
            decisions = []
            for m in range(executions):
                current = cache.get(look_keys[(k, i, m)])
                for approach in APPROACHES:
                    decision, deed = choose(model, spec, kind=k, seen=seen, current=current,
                                            settings=rules[approach], motion=mo, intended=f)
                    deeds[approach].append(deed)
                    key = ("do", k, i, m, *deed, _scene(seed, k, i, m))
                    do_jobs[key] = (_do_task, (k, i, list(deed), key[-1]))
                decisions.append(decision)
            plans.append((case, seen, decisions, deeds))
        ran += _run_all(pool, cache, do_jobs, "execute", progress)
    finally:
        if own_pool:
            pool.close()
    demos = [_score(plan, cache, seed, pictures.get(watch_keys[plan[0]])) for plan in plans]
    acted = [Done(**cache.get(key)) for key in do_jobs if key[4] == "act"]
    wrong = sum(d.result_true is not None and d.result != d.result_true for d in acted)
    total = len(watch_keys) + len(look_keys) + len(do_jobs)
    return ExecutedTable(rates=_average(demos, kinds, domain.motions), demos=demos, runs=ran,
                         reused=total - ran, disagreements=wrong)


def _strip_paths(folder: str | Path | None, cases: list[tuple],
                 watch_keys: dict[tuple, tuple]) -> dict[tuple, str]:
    """Watch key -> where its strip goes (``folder/demoNN.png``, NN the case's number)."""
    if folder is None:
        return {}
    folder = Path(folder)
    make_folder(folder)
    return {watch_keys[c]: str(folder / f"demo{n:02d}.png") for n, c in enumerate(cases)}


def _score(plan: tuple, cache: RunCache, seed: int, strip: str | None) -> DemoRun:
    (k, mo, i, f), seen, decisions, deeds = plan
    rates = {}
    for approach, runs in deeds.items():
        done = [Done(**cache.get(("do", k, i, m, *deed, _scene(seed, k, i, m))))
                for m, deed in enumerate(runs)]
        rates[approach] = float(np.mean([score(d, f) for d in done]))
    return DemoRun(k, mo, i, f, seen, decisions, deeds, rates,
                   None if strip is None else Path(strip))


def _average(demos: list[DemoRun], kinds: Sequence[str],
             motions: Sequence[str]) -> dict[str, dict[str, dict[str, float]]]:
    out: dict[str, dict[str, dict[str, float]]] = {}
    for kind in kinds:
        out[kind] = {}
        for motion in motions:
            rows = [d.rates for d in demos if d.kind == kind and d.motion == motion]
            out[kind][motion] = {a: float(np.mean([r[a] for r in rows])) for a in APPROACHES}
    return out
