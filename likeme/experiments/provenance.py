"""RanOn: which robot and which domain a result came from, as the report and tables say it.

The simulator on the paper's domain is "the simulator" and its report compares with the
paper's Table I (``likeme.experiments.paper``); any other robot is named by its factory
(``MODULE:FACTORY``), any other domain by its description (else its file), and a domain
the paper did not measure has no published numbers beside it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from likeme.core import Domain, demonstrations
from likeme.experiments.paper import PaperTable, paper_table
from likeme.robot import Robot

__all__ = ["RanOn", "ran_on", "robot_label", "SIMULATOR"]

#: How prose names the embedded MuJoCo simulator.
SIMULATOR = "the simulator"


@dataclass(frozen=True)
class RanOn:
    """robot: how prose names the robot ("the simulator", or its factory); domain: the
    domain's description (else its source); paper: the paper's Table I when the domain is
    the one it was measured in, else None; is_paper: the shipped paper domain itself;
    demonstrations: the interesting demonstrations, as ``initial->final``."""

    robot: str = SIMULATOR
    domain: str = "the paper's domain"
    paper: PaperTable | None = None
    is_paper: bool = True
    demonstrations: tuple[str, ...] = ()

    @property
    def simulated(self) -> bool:
        return self.robot == SIMULATOR

    @property
    def where(self) -> str:
        """"in the simulator" or "on ROBOT"."""
        return "in the simulator" if self.simulated else f"on {self.robot}"

    @property
    def owner(self) -> str:
        """"the simulator's" or "ROBOT's" (whose ground truth)."""
        return f"{self.robot}'s"


def robot_label(robot: Callable[[], Robot]) -> str:
    """How prose names the robot factory ``robot``: the simulator, a ``--robot
    MODULE:FACTORY``, or a callable's ``module:qualname``."""
    from likeme.loops.explore import simulated_robot

    if robot is simulated_robot or getattr(robot, "robot", False) is None:
        return SIMULATOR   # the default factory, or a RobotFactory without --robot
    given = getattr(robot, "robot", None)
    if isinstance(given, str):
        return given
    name = getattr(robot, "__qualname__", type(robot).__qualname__)
    return f"{getattr(robot, '__module__', '?')}:{name}"


def ran_on(*, robot: Callable[[], Robot] | None, domain: Domain, spec: Any = None) -> RanOn:
    """The RanOn of ``robot`` (None: the simulator) on ``domain``; ``spec``: the
    DomainSpec it came from (its description and source name the domain)."""
    source = getattr(spec, "source", "paper" if spec is None else "domain")
    is_paper = source == "paper"
    described = getattr(spec, "description", "") or source
    return RanOn(robot=SIMULATOR if robot is None else robot_label(robot),
                 domain="the paper's domain" if is_paper else described,
                 paper=paper_table(domain), is_paper=is_paper,
                 demonstrations=tuple(f"{i}->{f}" for i, f in demonstrations(domain)))
