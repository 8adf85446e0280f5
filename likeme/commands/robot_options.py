"""The options that choose a robot and a domain, shared by the loop commands:
``--robot MODULE:FACTORY`` (default: the simulator), ``--arm NAME`` (the simulator's arm)
and ``--domain FILE`` (default: the robot's own; the simulator's is the paper's)."""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["add_robot_options", "add_domain_option", "robot_factory", "domain_spec"]


def add_domain_option(parser: argparse.ArgumentParser, *,
                      default: str = "the robot's; the simulator's is the paper's") -> None:
    parser.add_argument("--domain", metavar="FILE", default=None,
                        help="domain TOML file: states and regions, actions, kinds, motions "
                             f"(default: {default})")


def add_robot_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", metavar="MODULE:FACTORY", default=None,
                        help="run on the robot FACTORY() of MODULE (FACTORY(domain=FILE) "
                             "with --domain) instead of the simulator, e.g. mylab.robot:make")
    parser.add_argument("--arm", metavar="NAME", default=None,
                        help="the simulator's arm, e.g. panda or jaco (default: the "
                             "domain's [robot] arm, else gambit; an unknown name lists them)")
    add_domain_option(parser)


def robot_factory(args: argparse.Namespace) -> Any:
    """The RobotFactory the options name (``args.robot``, ``args.domain``)."""
    from likeme.base.extras import require
    from likeme.loops.explore import RobotFactory

    robot = getattr(args, "robot", None)
    if robot is None:  # the simulator: say now, not in a worker, that it is not installed
        for module in ("mujoco", "mink", "daqp"):
            require(module, extra="sim", what="the simulated robot (without --robot)")
    return RobotFactory(robot, domain=args.domain, arm=getattr(args, "arm", None))


def domain_spec(args: argparse.Namespace) -> Any:
    """The DomainSpec of ``--domain`` (the paper's without it)."""
    from likeme.spec import load_domain

    return load_domain(args.domain)
