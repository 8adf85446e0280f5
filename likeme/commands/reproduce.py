"""``likeme reproduce``: the paper's Fig. 5, Fig. 6 and Table I (predicted and executed) and
an HTML report, from a model or after exploring."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from likeme.commands import belief
from likeme.commands.explore import add_executor_arguments, check_executor_flags
from likeme.commands.robot_options import add_robot_options, robot_factory

if TYPE_CHECKING:
    from likeme.experiments import ReproduceResult
    from likeme.experiments.settings import ReproduceSettings
    from likeme.loops.explore import ExecutorSettings

HELP = "reproduce the paper's figures and Table I (predicted and executed) into a folder"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    src = parser.add_mutually_exclusive_group()
    src.add_argument("--model", help="model file, log (.jsonl), counts (.csv) or 'gambit'; "
                                     "default: explore first")
    src.add_argument("--trials", type=int, default=10,
                     help="exploration trials per kind, state and action (default 10)")
    parser.add_argument("--executions", type=int, default=10,
                        help="executions per demonstration and approach (default 10; 0: "
                             "predicted table only)")
    parser.add_argument("--kinds", nargs="+", metavar="KIND", help="object kinds (default all)")
    parser.add_argument("--tau", type=float, default=0.5, help="act-or-ask threshold")
    belief.add_arguments(parser)
    parser.add_argument("--study-trials", type=int, default=0, metavar="N",
                        help="also run the exploration study (uniform vs directed) on a bank "
                             "of N simulator trials per row, e.g. 100, and with two kinds or "
                             "more the fewer-trials study (default 0: off)")
    parser.add_argument("--study-seeds", type=int, default=10, metavar="S",
                        help="seeds the study averages over (default 10)")
    parser.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    add_executor_arguments(parser)
    parser.add_argument("--tidy", type=int, default=0, metavar="N",
                        help="also run the tidy-up experiment on N seeded scenes (rules from "
                             "the domain file's [rules], else one per goal; default 0)")
    parser.add_argument("--continuous", type=int, default=0, metavar="N",
                        help="instead: the experiment 'put it where I put it' with N "
                             "demonstrations per kind and motion (positions, the GP "
                             "self-model; on the ScriptedRobot, or --robot, e.g. "
                             "likeme.world:Tabletop for the simulator, in --domain, default "
                             "the shipped continuous.toml; --trials per cell)")
    parser.add_argument("--out", required=True, help="folder for the figures, tables, report")
    parser.add_argument("--arms", nargs="+", metavar="ARM", default=None,
                        help="one person, several bodies: reproduce with each of these "
                             "simulator arms into OUT/ARM (each explores and learns its "
                             "own model) and compare them in OUT/arms.md, e.g. "
                             "--arms gambit panda jaco")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_robot_options(parser)


def check(args: argparse.Namespace) -> float:
    """tau, after checking the counts flags (a DataError naming the flag)."""
    from likeme.base.errors import DataError
    from likeme.base.limits import MAX_EXECUTIONS, MAX_TIDY_CASES, MAX_TRIALS, check_count_flag
    from likeme.core import check_tau

    check_count_flag(args.trials, flag="--trials", limit=MAX_TRIALS)
    check_count_flag(args.executions, flag="--executions", limit=MAX_EXECUTIONS, minimum=0)
    if hasattr(args, "tidy"):  # demo shares this check and has no --tidy
        check_count_flag(args.tidy, flag="--tidy", limit=MAX_TIDY_CASES, minimum=0)
    for name in ("study_trials", "study_seeds"):
        if getattr(args, name, 0) < 0 or (name == "study_seeds" and getattr(args, name, 1) < 1):
            flag = "--" + name.replace("_", "-")
            raise DataError(f"{flag} must be >= {int(name == 'study_seeds')}, got "
                            f"{getattr(args, name)}")
    return check_tau(args.tau, name="--tau")


def summary(result: ReproduceResult) -> list[str]:
    lines = []
    if result.explored is not None:
        from likeme.commands.explore import summary as explore_summary

        lines += explore_summary(result.explored)
    ex = result.executed
    if ex is not None:
        lines.append(f"executions: {ex.runs} run now, {ex.reused} reused; perception "
                     f"disagreed with ground truth on {ex.disagreements} robot runs")
    lines.append((result.out / "table1.md").read_text().rstrip())
    if result.tidy is not None:
        t = result.tidy
        lines.append("tidy-up: completed " + ", ".join(
            f"{a} {v:.2f}" for a, v in t.completion.items())
            + f"; likeme predicted {t.predicted:.2f}, executed {t.executed:.2f}")
    lines.append("wrote " + ", ".join(str(p) for p in result.files.values()))
    return lines


def resume_hint(args: argparse.Namespace) -> str:
    """What an interrupted reproduce kept (the CLI prints it on Ctrl-C)."""
    return f"{args.out} keeps every finished trial and run"


def run(args: argparse.Namespace) -> int:
    from likeme.base.extras import require
    from likeme.experiments import reproduce
    from likeme.experiments.settings import StudySettings

    require("matplotlib", extra="report", what="likeme reproduce (the report's figures)")
    tau = check(args)
    executor = check_executor_flags(args)
    if args.continuous:
        return _continuous(args, tau)
    prior, confidence = belief.check(args)
    if args.arms is not None:
        return _run_arms(args, tau=tau, prior=prior, confidence=confidence,
                         executor=executor)
    result = reproduce(out=args.out, model=args.model, robot=robot_factory(args),
                       settings=_settings(args, tau=tau, prior=prior, confidence=confidence),
                       studies=StudySettings(trials=args.study_trials, seeds=args.study_seeds,
                                             tidy=args.tidy),
                       executor=executor)
    for line in summary(result):
        print(line)
    print(f"open {result.files['report.html']}")
    return 0


def _settings(args: argparse.Namespace, *, tau: float, prior: float | str | None = None,
              confidence: float | None = None) -> ReproduceSettings:
    """The run's ReproduceSettings from the checked flags (``check``, ``belief.check``)."""
    from likeme.experiments.settings import ReproduceSettings

    return ReproduceSettings(trials=args.trials, executions=args.executions, tau=tau,
                             seed=args.seed, kinds=args.kinds, prior=prior,
                             confidence=confidence, progress=not args.quiet)


def _run_arms(args: argparse.Namespace, *, tau: float, prior: Any,
              confidence: float | None, executor: ExecutorSettings) -> int:
    from likeme.base.errors import DataError
    from likeme.experiments.arms import compare_arms

    for flag, value in (("--model", args.model), ("--robot", args.robot),
                        ("--arm", args.arm), ("--tidy", args.tidy or None),
                        ("--study-trials", args.study_trials or None)):
        if value is not None:
            raise DataError(f"--arms: each arm explores and learns its own model; drop "
                            f"{flag} (valid with --arms: --trials, --executions, --kinds, "
                            "--tau, --confidence, --prior, --seed, --workers, --domain)")
    result = compare_arms(out=args.out, arms=args.arms, domain=args.domain,
                          settings=_settings(args, tau=tau, prior=prior, confidence=confidence),
                          executor=executor)
    differ = sum(r["differ"] for r in result.rows)
    print(f"{len(result.rows)} demonstrations, the bodies decide differently on {differ}")
    print((result.out / "arms.md").read_text(encoding="utf-8").rstrip())
    print("wrote " + ", ".join(str(p) for p in result.files.values()))
    print(f"open {result.files['arms.html']}")
    return 0


def _continuous(args: argparse.Namespace, tau: float) -> int:
    """``--continuous N``: the experiment of likeme.experiments.continuous_report."""
    from importlib import resources  # noqa: PLC0415
    from pathlib import Path  # noqa: PLC0415

    from likeme.base.errors import DataError  # noqa: PLC0415
    from likeme.experiments.continuous_report import reproduce_continuous  # noqa: PLC0415
    from likeme.loops.explore import RobotFactory  # noqa: PLC0415
    from likeme.loops.trial import PlacingDemonstrator, placing  # noqa: PLC0415
    from likeme.spec import load_domain  # noqa: PLC0415
    from likeme.testing import ScriptedRobot  # noqa: PLC0415

    if args.continuous < 0:
        raise DataError(f"--continuous must be >= 0, got {args.continuous}")
    path = args.domain or Path(str(resources.files("likeme").joinpath(
        "data/domains/continuous.toml")))
    robot: PlacingDemonstrator
    if args.robot is None:   # the scripted robot itself, its own class the workers' factory
        robot, factory = ScriptedRobot(domain=load_domain(path)), None
    else:                    # any robot with positions, behind the boundary checks
        factory = RobotFactory(args.robot, domain=path, arm=args.arm)
        robot = placing(factory())
    sizes = sorted({max(2, args.trials // 4), max(2, args.trials // 2)} - {args.trials})
    s = reproduce_continuous(out=args.out, robot=robot, factory=factory,
                             demos=args.continuous, trials=args.trials, sizes=sizes,
                             seed=args.seed, tau=tau, kinds=args.kinds)
    out = Path(args.out)
    print(f"put it where I put it: {args.continuous} demonstrations per kind and motion; "
          f"ECE {s['ece']:.4f}; continuous beats both baselines in "
          f"{sum(s['beats_both'].values())} of {len(s['beats_both'])} (kind, motion) cells")
    print(f"wrote {out / 'continuous.md'} and {out / 'continuous.json'}")
    return 0
