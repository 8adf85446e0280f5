"""``likeme check-robot MODULE:FACTORY [--domain FILE] [--trials N]``: does a robot conform
to the Robot protocol, and do its camera, its ground truth and its reports agree? (See
``likeme.testing.check_robot``.) The first problem is one line, exit 2."""

from __future__ import annotations

import argparse

from likeme.base.errors import DataError
from likeme.commands.robot_options import add_domain_option

HELP = "check a robot: protocol, camera against ground truth, outcomes, demonstrations, seeds"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from likeme.robot.check import DEFAULT_TRIALS

    parser.add_argument("robot", metavar="MODULE:FACTORY",
                        help="the robot FACTORY() of MODULE (FACTORY(domain=FILE) with "
                             "--domain), e.g. mylab.robot:make")
    add_domain_option(parser)
    parser.add_argument("--arm", metavar="NAME", default=None,
                        help="the simulator's arm (likeme.world:Tabletop), e.g. panda or jaco")
    parser.add_argument("--trials", type=int, default=DEFAULT_TRIALS, metavar="N",
                        help="seeds per kind x start state x action (default "
                             f"{DEFAULT_TRIALS})")
    parser.add_argument("--seed", type=int, default=0, help="the first seed (default 0)")


def run(args: argparse.Namespace) -> int:
    from likeme.loops.explore import RobotFactory
    from likeme.testing import check_robot

    if args.trials < 1:
        raise DataError(f"--trials must be >= 1, got {args.trials}")
    factory = RobotFactory(args.robot, domain=args.domain, arm=args.arm)
    robot = factory()
    try:
        report = check_robot(robot, trials=args.trials, seed=args.seed, name=factory.name)
    finally:
        close = getattr(robot, "close", None)
        if callable(close):
            close()
    spec = robot.domain
    hook = ("the camera agreed with robot.state() on" if report.hook
            else "the camera agreed with the robot's reports on")
    print(f"{factory.name} conforms ({spec.source}): {report.trials} trials ("
          f"{report.kinds} kinds x {report.starts} start states x {report.actions} actions x "
          f"{report.seeds} seeds, and the determinism repeats); {hook} "
          f"{report.readings - report.misread} of {report.readings} readings; "
          f"{report.demonstrations} demonstrations watched back right; "
          f"same seed, same frames and outcomes; {report.seconds:.1f} s")
    return 0
