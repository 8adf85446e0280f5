"""``likeme fit-appearance --out FILE``: the appearance model of the robot's kinds, from
its own frames (it puts each kind in each start state and measures colour and size)."""

from __future__ import annotations

import argparse
import json

from likeme.commands.robot_options import add_robot_options, robot_factory
from likeme.core.errors import DataError
from likeme.core.files import write_atomic
from likeme.perception.appearance import DEFAULT_MIN_P

HELP = "fit the per-kind appearance model (colour, size) from the robot's own frames"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, metavar="FILE",
                        help="appearance model JSON to write (for likeme watch --appearance)")
    parser.add_argument("--trials", type=int, default=5,
                        help="frames per kind and start state (default 5)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the poses (default 0)")
    parser.add_argument("--min-p", type=float, default=DEFAULT_MIN_P,
                        help="below this P(kind) a guess is ambiguous and the loop asks "
                             f"(default {DEFAULT_MIN_P})")
    add_robot_options(parser)


def run(args: argparse.Namespace) -> int:
    from likeme.explore.appearance_trials import collect_appearance  # noqa: PLC0415
    from likeme.perception.appearance import AppearanceModel  # noqa: PLC0415

    if not 0 < args.min_p <= 1:
        raise DataError(f"--min-p must be in (0, 1], got {args.min_p}")
    robot = robot_factory(args)()
    samples = collect_appearance(robot, trials=args.trials, seed=args.seed)
    model = AppearanceModel(kinds=robot.domain.domain.kinds, min_p=args.min_p)
    model.fit(samples.features, samples.labels)
    write_atomic(args.out, json.dumps(model.to_dict(), indent=1) + "\n")
    print(f"{args.out}: {len(model.kinds)} kinds from {len(samples.labels)} frames "
          f"({samples.missed} without the object in view)")
    for kind, n, mean in zip(model.kinds, model.counts_, model.means_, strict=True):
        print(f"  {kind}: {n} frames, L*a*b* ({mean[0]:.0f}, {mean[1]:+.0f}, {mean[2]:+.0f}), "
              f"height {mean[3]:.3f} m, top {mean[4]:.3f} x {mean[5]:.3f} m")
    return 0
