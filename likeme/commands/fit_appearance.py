"""``likeme fit-appearance --out FILE``: the appearance model of the robot's kinds, from
its own frames: those of an exploration (``--log LOG``, explored with ``--appearance``),
or a pass of its own (it puts each kind in each start state and measures colour and
size)."""

from __future__ import annotations

import argparse
import json

from likeme.base.errors import DataError
from likeme.base.files import write_atomic
from likeme.commands.robot_options import add_robot_options, robot_factory
from likeme.perception.appearance import DEFAULT_MIN_P

HELP = "fit the per-kind appearance model (colour, size) from the robot's own frames"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, metavar="FILE",
                        help="appearance model JSON to write (for likeme watch --appearance)")
    parser.add_argument("--log", default=None, metavar="LOG",
                        help="read the samples an exploration recorded (likeme explore "
                             "--appearance) instead of taking frames")
    parser.add_argument("--trials", type=int, default=5,
                        help="frames per kind and start state (default 5)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the poses (default 0)")
    parser.add_argument("--min-p", type=float, default=DEFAULT_MIN_P,
                        help="below this P(kind) a guess is ambiguous and the loop asks "
                             f"(default {DEFAULT_MIN_P})")
    add_robot_options(parser)


def run(args: argparse.Namespace) -> int:
    from likeme.loops.explore.appearance_trials import (  # noqa: PLC0415
        collect_appearance,
        samples_from_log,
    )

    if not 0 < args.min_p <= 1:
        raise DataError(f"--min-p must be in (0, 1], got {args.min_p}")
    if args.log is not None:
        from likeme.core import Domain  # noqa: PLC0415
        from likeme.core.learning.experience import read_log_header  # noqa: PLC0415
        from likeme.loops.explore import domain_of  # noqa: PLC0415

        header = read_log_header(args.log)
        domain = (Domain.from_dict(header["domain"], where=f"{args.log}:1")
                  if header and "domain" in header else domain_of(robot_factory(args)).domain)
        kinds = domain.kinds
        samples = samples_from_log(args.log, kinds)
    else:
        robot = robot_factory(args)()
        kinds = robot.domain.domain.kinds
        samples = collect_appearance(robot, trials=args.trials, seed=args.seed)
    model = samples.fit(kinds, min_p=args.min_p)
    write_atomic(args.out, json.dumps(model.to_dict(), indent=1) + "\n")
    print(f"{args.out}: {len(model.kinds)} kinds from {len(samples.labels)} samples "
          f"({samples.missed} frames with no object it could name)")
    for kind, n, mean in zip(model.kinds, model.counts_, model.means_, strict=True):
        print(f"  {kind}: {n} frames, L*a*b* ({mean[0]:.0f}, {mean[1]:+.0f}, {mean[2]:+.0f}), "
              f"height {mean[3]:.3f} m, top {mean[4]:.3f} x {mean[5]:.3f} m")
    return 0
