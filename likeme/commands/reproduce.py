"""``likeme reproduce``: the paper's Fig. 5, Fig. 6 and Table I (predicted and executed) and
an HTML report, from a model or after exploring."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from likeme.commands import belief
from likeme.commands.explore import add_executor_arguments
from likeme.commands.robot_options import add_robot_options, robot_factory

if TYPE_CHECKING:
    from likeme.experiments import ReproduceResult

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
    parser.add_argument("--out", required=True, help="folder for the figures, tables, report")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_robot_options(parser)


def check(args: argparse.Namespace) -> float:
    """tau, after checking the counts flags (a DataError naming the flag)."""
    from likeme.core import check_tau
    from likeme.core.errors import DataError

    for name in ("trials", "workers"):
        if getattr(args, name) < 1:
            raise DataError(f"--{name} must be >= 1, got {getattr(args, name)}")
    for name in ("executions", "tidy"):  # demo shares this check and has no --tidy
        if getattr(args, name, 0) < 0:
            raise DataError(f"--{name} must be >= 0, got {getattr(args, name)}")
    for name in ("study_trials", "study_seeds"):
        if getattr(args, name, 0) < 0 or (name == "study_seeds" and getattr(args, name, 1) < 1):
            flag = "--" + name.replace("_", "-")
            raise DataError(f"{flag} must be >= {int(name == 'study_seeds')}, got "
                            f"{getattr(args, name)}")
    return check_tau(args.tau)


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


def run(args: argparse.Namespace) -> int:
    from likeme.experiments import reproduce

    tau = check(args)
    prior, confidence = belief.check(args)
    result = reproduce(out=args.out, model=args.model, robot=robot_factory(args),
                       trials=args.trials, executions=args.executions, tau=tau, seed=args.seed,
                       prior=prior, confidence=confidence, study_trials=args.study_trials,
                       study_seeds=args.study_seeds,
                       workers=args.workers, executor=args.executor, address=args.address,
                       kinds=args.kinds, progress=not args.quiet, tidy=args.tidy)
    for line in summary(result):
        print(line)
    print(f"open {result.files['report.html']}")
    return 0
