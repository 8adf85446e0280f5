"""``likeme explore``: self-discovery (Algorithm 1) on the simulated tabletop (or any robot,
``--robot``), logged and resumable."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING, Any

from likeme.commands.robot_options import add_robot_options, robot_factory

if TYPE_CHECKING:
    from likeme.loops.explore import ExecutorSettings, ExploreResult
    from likeme.loops.explore.directed import DirectedResult

HELP = "let the robot try its actions and log what it sees happen (resumable)"


def default_workers() -> int:
    return max(1, min(2, os.cpu_count() or 1))


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """``--workers``, ``--executor`` and ``--address``: how many robots, and where."""
    parser.add_argument("--workers", type=int, default=default_workers(),
                        help="robots working in parallel: worker processes, or Ray actors "
                             "(default: up to 2)")
    parser.add_argument("--executor", default="local", metavar="{local,ray}",
                        help="where the robots run: local processes (default) or Ray "
                             "actors (pip install 'likeme[ray]')")
    parser.add_argument("--oversubscribe", action="store_true",
                        help="allow more --workers than this machine's CPUs (default: "
                             "refused; a Ray cluster's CPUs always bound its actors)")
    parser.add_argument("--address", default=None, metavar="ADDRESS",
                        help="with --executor ray: the cluster's head HOST:PORT (as 'ray "
                             "start --head' prints it), ray://HOST:PORT or auto; default "
                             "$RAY_ADDRESS, else a private Ray instance on this machine")


def check_executor_flags(args: argparse.Namespace) -> ExecutorSettings:
    """The ExecutorSettings of ``--executor``, ``--workers`` and ``--address``; ``--workers``
    checked: 1..the CPUs of this machine for local workers and a private Ray instance (any
    number with ``--oversubscribe``, up to MAX_WORKERS); a Ray cluster's own CPUs bound it
    when it is joined. A DataError naming the flag."""
    from likeme.base.errors import DataError
    from likeme.base.limits import MAX_WORKERS, check_count_flag, check_workers, usable_cpus
    from likeme.loops.explore import ExecutorSettings

    workers = check_count_flag(args.workers, flag="--workers", limit=MAX_WORKERS)
    if args.address is not None and not args.address.strip():
        raise DataError(f"--address must be HOST:PORT, ray://HOST:PORT or auto, got "
                        f"{args.address!r}")
    joined = args.executor == "ray" and (args.address or os.environ.get("RAY_ADDRESS"))
    if not joined:
        check_workers(workers, cpus=usable_cpus(), oversubscribe=args.oversubscribe)
    return ExecutorSettings(kind=args.executor, workers=workers, address=args.address)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from likeme.core.uncertainty.objectives import objectives_help  # noqa: PLC0415 (lazy: --help)
    parser.add_argument("--kinds", nargs="+", metavar="KIND", help="object kinds (default: all)")
    parser.add_argument("--states", nargs="+", metavar="STATE",
                        help="start states (default: the table states)")
    parser.add_argument("--actions", nargs="+", metavar="ACTION",
                        help="actions (default: all the domain's)")
    how = parser.add_mutually_exclusive_group()
    how.add_argument("--trials", type=int, default=None,
                     help="trials per kind, state and action (default 10, as the paper)")
    how.add_argument("--budget", type=int, default=None, metavar="N",
                     help="directed exploration: N trials in all, each next batch chosen by "
                          "its expected value for the robot's decisions (replaces --trials)")
    parser.add_argument("--decision", nargs=3, metavar=("KIND", "STATE", "GOAL"), default=None,
                        help="with --budget: demonstration-directed, spend the budget on the "
                             "decision for a KIND object in STATE toward GOAL (e.g. after an "
                             "'unsure' decision)")
    parser.add_argument("--batch", type=int, default=None,
                        help="with --budget: trials chosen per round (default 4)")
    parser.add_argument("--belief", default=None, metavar="P",
                        help="with --budget: Dirichlet pseudo-count of the belief the choices "
                             "are made with, or 'aimed' (default: each action's aimed state "
                             "as the prior mean, strength by empirical Bayes; 0.5 elsewhere), "
                             "or 'shared' (what the other kinds' trials in the log say, e.g. "
                             "for a new kind given with --kinds), or 'shared-alike' (the same, "
                             "leaning on the kinds most alike in mass, size, shape and colour "
                             "in the domain file), or 'shared-tilt' (the shared belief with "
                             "each kind's tilt per motion)")
    parser.add_argument("--teacher", default=None, metavar="DEMOS.jsonl",
                        help="with --budget: weight each decision by how likely the person "
                             "asks for it, from the demonstrations watched so far (one "
                             "{\"kind\", \"initial\", \"final\"} a line)")
    # --prior is the decision prior of learn, infer and evaluate; here it names --belief.
    parser.add_argument("--prior", dest="old_prior", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--objective", default=None, metavar="OBJ",
                        help=f"with --budget: what the trials serve: {objectives_help()}")
    parser.add_argument("--tau", default="0.5", metavar="T",
                        help="with --budget: the act-or-ask threshold the decisions use")
    parser.add_argument("--distractors", type=int, default=0, metavar="K",
                        help="K other objects of the domain's kinds on the table in every "
                             "trial, seeded, away from the object tried (default 0)")
    parser.add_argument("--appearance", action="store_true",
                        help="record appearance samples (colour, size) of the objects the "
                             "robot laid out, for likeme fit-appearance --log")
    parser.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    add_executor_arguments(parser)
    parser.add_argument("--log", required=True, help="JSON Lines log to append to / resume")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_robot_options(parser)


def summary(result: ExploreResult | DirectedResult) -> list[str]:
    """The lines a user reads after an exploration."""
    from likeme.base.appendlog import torn_path

    lines = [f"explored {len(result.records)} trials: {result.ran} run now, {result.reused} "
             f"reused from {result.log}"]
    from likeme.loops.explore.directed import DirectedResult  # noqa: PLC0415 (loaded by now)

    if isinstance(result, DirectedResult):
        lines[0] += f" (directed, {result.plan}, budget {result.budget}, {result.rounds} rounds)"
    if result.torn_line:
        lines.append(f"  line {result.torn_line} of the log was torn (an interrupted run): "
                     f"cut off, kept in {torn_path(result.log)} and redone when asked for")
    n = result.n_disagreements
    lines.append(f"perception disagreed with ground truth on {n} of {len(result.records)} "
                 "final states" + (":" if n else " (camera calibration looks right)"))
    for (kind, true, seen), count in sorted(result.disagreements.items()):
        lines.append(f"  {kind}: really {true}, seen {seen}: {count}")
    return lines


def _explore(args: argparse.Namespace) -> Any:
    from dataclasses import replace

    from likeme.base.errors import DataError
    from likeme.base.limits import MAX_TRIALS, check_count_flag
    from likeme.core.decisions.inference import check_tau
    from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE
    from likeme.loops.explore import ExploreSettings, explore
    from likeme.loops.explore.directed import explore_directed
    from likeme.loops.explore.settings import DEFAULT_BATCH, DEFAULT_BELIEF, DirectedSettings

    if args.old_prior is not None:
        raise DataError("explore has no --prior: the belief a directed exploration chooses "
                        f"with is --belief (e.g. --belief {args.old_prior}); --prior is the "
                        "decision prior of learn, infer and evaluate")
    executor = check_executor_flags(args)
    if args.trials is not None:
        check_count_flag(args.trials, flag="--trials", limit=MAX_TRIALS)
    if args.states:
        _reachable(robot_factory(args).spec(), args.states)
    if args.budget is None:
        for flag in ("decision", "batch", "belief", "objective", "teacher"):
            if getattr(args, flag) is not None:
                raise DataError(f"--{flag} needs --budget (directed exploration)")
    elif args.distractors or args.appearance:
        raise DataError("--distractors and --appearance are for uniform exploration "
                        "(--trials), not yet for --budget")
    what = ExploreSettings(log=args.log, kinds=args.kinds, states=args.states,
                           actions=args.actions,
                           trials=10 if args.trials is None else args.trials, seed=args.seed,
                           distractors=args.distractors, appearance=args.appearance,
                           progress=not args.quiet)
    if args.budget is None:
        from likeme.commands import explore_params  # ranged actions: with positions
        return explore_params.uniform(args, lambda actions: explore(
            robot_factory(args), settings=replace(what, actions=actions), executor=executor))
    factory = robot_factory(args)
    teacher = None
    if args.teacher is not None:
        from likeme.loops.explore.demonstrations import teacher_from_file
        from likeme.loops.explore.setting import domain_of

        teacher = teacher_from_file(args.teacher, domain_of(factory, None).domain)
    directed = DirectedSettings(
        budget=args.budget, focus=None if args.decision is None else tuple(args.decision),
        batch=DEFAULT_BATCH if args.batch is None else args.batch,
        belief=DEFAULT_BELIEF if args.belief is None else args.belief,
        tau=check_tau(args.tau, name="--tau"),
        objective=DEFAULT_OBJECTIVE if args.objective is None else args.objective,
        teacher=teacher)
    return explore_directed(factory, settings=what, directed=directed, executor=executor)


def resume_hint(args: argparse.Namespace) -> str:
    """What an interrupted exploration kept (the CLI prints it on Ctrl-C)."""
    return f"{args.log} keeps every finished trial"


def run(args: argparse.Namespace) -> int:
    result = _explore(args)
    for line in summary(result):
        print(line)
    print(f"next: likeme learn {args.log} -o model.json")
    return 0


def _reachable(spec: Any, states: list[str]) -> None:
    """DataError for a ``--states`` name the domain marks unreachable (the robot cannot
    act on an object there: its trials would teach nothing)."""
    from likeme.base.errors import DataError

    for s in states:
        spec.domain.index("state", s, where="--states")
        region = spec.regions.get(s)
        if region is not None and not region.reachable:
            ok = [r for r, reg in spec.regions.items() if reg.reachable]
            raise DataError(f"--states {s}: the domain ({spec.source}) marks it unreachable "
                            f"(regions.{s}.reachable = false): the robot cannot act on an "
                            f"object there; reachable states: {', '.join(ok)}")
