"""The setting of an exploration, shared by the uniform (``likeme.loops.explore.explore``) and the
directed (``likeme.loops.explore.directed``) one: the robots it runs on, the names it covers and
the header its log starts with.

    spec = domain_of(simulated_robot)            # the DomainSpec the robots speak
    kinds = check_names(spec.domain, "kind", None, spec.domain.kinds)
    header = log_header(spec, seed=0)            # written once, first line of the log
    check_header(path, header, spec, seed=0)     # DataError if the log is another run's
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from likeme.base.errors import DataError
from likeme.core import Domain
from likeme.core.learning.experience import LOG_FORMAT
from likeme.loops.explore.factory import RobotFactory
from likeme.robot import Robot

__all__ = ["simulated_robot", "domain_of", "check_names", "log_header", "check_header"]


def simulated_robot() -> Robot:
    """The default robot factory: the embedded MuJoCo tabletop."""
    from likeme.world import Tabletop

    return Tabletop()


def domain_of(robot: Callable[[], Robot], domain: Any = None) -> Any:
    """The DomainSpec the robots of factory ``robot`` speak: ``domain`` (a DomainSpec or a
    file) when given, else the factory's (a RobotFactory), else the paper's."""
    from likeme.spec import DomainSpec, load_domain

    if isinstance(domain, DomainSpec):
        return domain
    if domain is None and isinstance(robot, RobotFactory):
        return robot.spec()
    return load_domain(domain)


def check_names(domain: Domain, what: str, given: Sequence[str] | None,
                default: Sequence[str]) -> tuple[str, ...]:
    """``given`` names of ``what`` ("kind", "state", "action"), or ``default`` for None;
    an unknown name raises UnknownNameError listing the valid ones."""
    names = tuple(default if given is None else given)
    for name in names:
        domain.index(what, name)
    return names


def log_header(spec: Any, *, seed: int) -> dict[str, Any]:
    """The header line of a log explored in ``spec`` with base ``seed`` (which fixes every
    trial's seed, checked by ``learn``; see likeme.loops.explore.log)."""
    return {"format": LOG_FORMAT, "source": spec.source, "digest": spec.digest,
            "seed": int(seed), "domain": spec.domain.to_dict(), "spec": spec.to_dict()}


def check_header(log: Path, header: dict[str, Any] | None, spec: Any, seed: int) -> None:
    """DataError naming the flag to change when ``log``'s ``header`` (None: a new log) was
    written in another domain than ``spec`` or with another ``seed``."""
    if header is None:
        return
    if header.get("digest") != spec.digest:
        raise DataError(f"{log}: explored in another domain ({header.get('source')}) than "
                        f"this run's ({spec.source}); give another --log, or --domain "
                        f"{header.get('source')}")
    if "seed" in header and header["seed"] != seed:
        raise DataError(f"{log}:1: explored with another --seed ({header['seed']!r}, "
                        f"not {seed}); "
                        f"rerun with --seed {header['seed']!r} or give a new --log")
