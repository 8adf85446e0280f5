"""Self-discovery (Algorithm 1): the robot tries every action from every start state,
``trials`` times per object kind, and logs what it sees happen.

    from likeme.loops.explore import ExecutorSettings, ExploreSettings, explore
    what = ExploreSettings(log="explore.jsonl", trials=10, seed=0)
    result = explore(settings=what, executor=ExecutorSettings(workers=2))
    result = explore(settings=what,
                     executor=ExecutorSettings(kind="ray", workers=64, address="auto"))
    model = likeme.learn("explore.jsonl")

The log is appended and flushed trial by trial; running the same call again runs
only the trials that are missing (a torn last line is cut off and redone), so the
finished log equals one uninterrupted run, line for line once sorted, apart from
``wall_seconds``. Each trial's seed comes from (seed, kind, state, action, trial), so
results depend neither on the order nor on the number of workers, nor on where they
ran: local worker processes or Ray actors (``likeme.loops.explore.executor``).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from likeme.base.errors import DataError
from likeme.base.limits import MAX_PLANNED_TRIALS, MAX_TRIALS, check_count_flag, check_size
from likeme.base.seeds import trial_seed
from likeme.core import Domain
from likeme.core.learning.experience import TRIAL_SEED_TAG
from likeme.loops.explore.crowded import check_distractors, crowded_task
from likeme.loops.explore.executor import (
    DEFAULT_EXECUTOR,
    EXECUTORS,
    IN_FLIGHT_PER_WORKER,
    Executor,
    ExecutorKind,
    ExecutorSettings,
    make_executor,
    open_executor,
)
from likeme.loops.explore.factory import RobotFactory, load_factory
from likeme.loops.explore.log import LogContents, LogWriter, read_log, trial_key
from likeme.loops.explore.pool import RobotPool
from likeme.loops.explore.progress import progress_bar
from likeme.loops.explore.setting import (
    check_header,
    check_names,
    domain_of,
    log_header,
    simulated_robot,
)
from likeme.loops.explore.settings import DEFAULT_TRIALS, ExploreSettings
from likeme.loops.trial import TrialSpec, run_trial
from likeme.robot import Robot

__all__ = [
    "explore", "plan_trials", "ExploreResult", "ExploreSettings", "RobotPool", "simulated_robot",
    "Executor", "ExecutorKind", "ExecutorSettings", "DEFAULT_EXECUTOR", "EXECUTORS",
    "IN_FLIGHT_PER_WORKER", "make_executor", "read_log",
    "progress_bar", "RobotFactory", "load_factory", "log_header", "domain_of", "check_header",
    "check_names", "open_executor",
]


@dataclass(frozen=True)
class ExploreResult:
    """What an exploration did.

    records: the log records of the planned trials, sorted by (kind, state, action, trial).
    ran / reused: trials run now / found already in the log.  torn_line: the line number of
    a torn last line that was cut off and redone (0 if none).  disagreements: counts of
    (kind, true_state, perceived next_state) over the planned trials where they differ.
    """

    log: Path
    records: list[dict[str, Any]]
    ran: int
    reused: int
    torn_line: int
    disagreements: Counter

    @property
    def n_disagreements(self) -> int:
        return sum(self.disagreements.values())


def plan_trials(domain: Domain, *, kinds: Sequence[str] | None = None,
                states: Sequence[str] | None = None, actions: Sequence[str] | None = None,
                trials: int = DEFAULT_TRIALS) -> list[TrialSpec]:
    """Every (kind, state, action, trial) of an exploration, in domain order. Defaults are
    the paper's: all kinds, the start (table) states, all actions, 10 trials."""
    check_count_flag(trials, flag="trials", limit=MAX_TRIALS)
    kinds = check_names(domain, "kind", kinds, domain.kinds)
    states = check_names(domain, "state", states, domain.start_states)
    actions = check_names(domain, "action", actions, domain.actions)
    check_size(len(kinds) * len(states) * len(actions) * trials, limit=MAX_PLANNED_TRIALS,
               what="trials planned (kinds x states x actions x trials)", where="explore")
    return [TrialSpec(k, s, a, t) for k in kinds for s in states for a in actions
            for t in range(trials)]


def _existing(log: Path, contents: LogContents, plan: list[TrialSpec],
              seed: int) -> dict[tuple, dict[str, Any]]:
    """The log's records of planned trials. A log is one experiment: every record,
    wherever it is, must carry the trial seed this ``seed`` gives it, and no trial may
    appear twice; otherwise DataError naming the line."""
    wanted = {tuple(spec) for spec in plan}
    seen: dict[tuple, int] = {}
    done: dict[tuple, dict[str, Any]] = {}
    for record, line in zip(contents.records, contents.lines, strict=True):
        key = trial_key(record)
        where = f"{log}:{line}: trial {'/'.join(map(str, key))}"
        if key in seen:
            raise DataError(f"{where} is already on line {seen[key]} (two runs in one log?); "
                            "give each run its own --log")
        seen[key] = line
        if record["seed"] != trial_seed(seed, TRIAL_SEED_TAG, *key):
            raise DataError(f"{where} was recorded with another --seed (its trial seed is "
                            f"{record['seed']!r}); rerun with that run's --seed or give a "
                            "new --log")
        if key in wanted:
            done[key] = record
    return done


def _run(writer: LogWriter, todo: list[TrialSpec], done: dict[tuple, dict[str, Any]], *,
         seed: int, pool: Executor | None, robot: Callable[[], Robot],
         executor: ExecutorSettings, bar: Callable[[], Any],
         task: Callable[..., dict[str, Any]] = run_trial) -> None:
    """Run ``todo`` and log each trial; the bar appears once the workers have started
    (so that an executor's error is the only line on the screen). Nothing to run starts
    no workers."""
    jobs = [(spec, trial_seed(seed, TRIAL_SEED_TAG, *spec)) for spec in todo]
    if not jobs:
        with bar():
            return
    wrong = sum(r["next_state"] != r.get("true_state", r["next_state"]) for r in done.values())
    with open_executor(pool, robot, executor) as active, bar() as shown:
        for index, record in active.run(task, jobs):
            writer.write(record)
            done[tuple(todo[index])] = record
            wrong += record["next_state"] != record["true_state"]
            shown.update(1)
            if wrong:
                shown.set_postfix_str(f"perception disagrees {wrong}")


def explore(robot: Callable[[], Robot] = simulated_robot, *, settings: ExploreSettings,
            executor: ExecutorSettings = DEFAULT_EXECUTOR, domain: Any = None,
            pool: Executor | None = None) -> ExploreResult:
    """Run the missing trials of the exploration ``settings`` describe on robots built by
    ``robot`` (a picklable factory, one robot per worker of ``executor``) and append them to
    ``settings.log``. ``pool``: an open Executor to use instead (its factory and workers
    win). ``domain``: the DomainSpec (or file) the robots speak, recorded in the log's
    header (see :func:`domain_of`)."""
    spec = domain_of(robot, domain)
    log, seed, distractors = settings.log, settings.seed, settings.distractors
    plan = plan_trials(spec.domain, kinds=settings.kinds, states=settings.states,
                       actions=settings.actions, trials=settings.trials)
    task = crowded_task(distractors=distractors, appearance=settings.appearance)
    header = log_header(spec, seed=seed) | ({"distractors": distractors} if distractors else {})
    with LogWriter(log, header=header) as writer:
        contents = writer.contents
        check_header(log, contents.header, spec, seed)
        check_distractors(log, contents.header, distractors)
        done = _existing(log, contents, plan, seed)
        todo = [t for t in plan if tuple(t) not in done]
        _run(writer, todo, done, seed=seed, pool=pool, robot=robot, executor=executor,
             task=task, bar=partial(progress_bar, len(plan), desc="explore",
                                    enabled=settings.progress, initial=len(done)))
    records = [done[tuple(spec)] for spec in plan]
    disagreements = Counter((r["kind"], r.get("true_state"), r["next_state"]) for r in records
                            if "true_state" in r and r["true_state"] != r["next_state"])
    return ExploreResult(log=log, records=records, ran=len(todo), reused=len(plan) - len(todo),
                         torn_line=contents.torn_line, disagreements=disagreements)
