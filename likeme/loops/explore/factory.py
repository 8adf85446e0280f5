"""RobotFactory: which robot the loops run on, from the command line's ``--robot
MODULE:FACTORY`` and ``--domain FILE`` (the simulator and the paper's domain by default).

The factory is picklable (worker processes each build their own robot from it). With a
domain file, the robot is built as ``FACTORY(domain=FILE)`` (the simulator:
``Tabletop(domain=FILE)``) and must then speak that domain; without one, as ``FACTORY()``,
speaking whatever its ``domain`` says.
"""

from __future__ import annotations

import importlib
import inspect
import os
import sys
from pathlib import Path
from typing import Any

from likeme.base.errors import DataError, DomainError
from likeme.robot import Robot

__all__ = ["RobotFactory", "load_factory"]


def load_factory(text: str) -> Any:
    """The callable named by ``MODULE:FACTORY`` (e.g. ``mylab.robot:make``), importable
    from the current folder too (as ``python -m`` would); DataError naming the problem
    otherwise."""
    module, sep, name = text.partition(":")
    if not sep or not module or not name:
        raise DataError(f"--robot {text!r}: expected MODULE:FACTORY, e.g. mylab.robot:make")
    here = os.getcwd()
    if here not in sys.path and "" not in sys.path:
        sys.path.insert(0, here)  # spawned workers inherit it
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise DataError(f"--robot {text}: cannot import {module!r} ({exc})") from None
    except SystemExit as exc:  # the module ran as a script: never exit 0 having done nothing
        raise DataError(f"--robot {text}: importing {module!r} called sys.exit({exc.code!r}); "
                        "a robot module defines its factory and runs nothing on import "
                        "(guard scripts with if __name__ == '__main__')") from None
    factory = getattr(mod, name, None)
    if not callable(factory):
        found = "nothing" if factory is None else type(factory).__name__
        raise DataError(f"--robot {text}: module {module!r} has no callable {name!r} "
                        f"(found {found})")
    return factory


class RobotFactory:
    """``RobotFactory(robot=None, domain=None)()`` builds a robot.

    robot: ``MODULE:FACTORY`` or None (the simulator, ``likeme.world.Tabletop``).
    domain: a domain file, or None (the robot's own; the simulator's is the paper's).
    """

    def __init__(self, robot: str | None = None, *, domain: str | Path | None = None) -> None:
        self.robot = robot
        self.domain = None if domain is None else str(domain)
        self._spec: Any = None

    def _callable(self) -> Any:
        if self.robot is None:
            from likeme.world import Tabletop

            return Tabletop
        return load_factory(self.robot)

    def _build(self) -> Robot:
        make = self._callable()
        if self.domain is None:
            return make()
        try:
            inspect.signature(make).bind(domain=self.domain)
        except TypeError:
            raise DataError(f"--robot {self.robot}: the factory takes no domain= keyword, and "
                            f"--domain {self.domain} needs one (FACTORY(domain=FILE))") from None
        except ValueError:  # a builtin without a signature: just call it
            pass
        return make(domain=self.domain)

    def __call__(self) -> Robot:
        robot = self._build()
        spec = getattr(robot, "domain", None)
        if self.domain is not None and getattr(spec, "digest", None) != self.spec().digest:
            raise DomainError(f"--robot {self.robot}: the robot built with domain="
                              f"{self.domain} speaks another domain "
                              f"({getattr(spec, 'source', spec)!r})")
        return robot

    def spec(self) -> Any:
        """The DomainSpec the robots speak (a robot without --domain is built once to ask)."""
        if self._spec is None:
            from likeme.spec import load_domain

            if self.domain is not None or self.robot is None:
                self._spec = load_domain(self.domain)
            else:
                robot = self._build()
                self._spec = robot.domain
                close = getattr(robot, "close", None)
                if callable(close):
                    close()
        return self._spec

    def __getstate__(self) -> dict[str, Any]:
        return {"robot": self.robot, "domain": self.domain, "_spec": None}

    def __repr__(self) -> str:
        return f"RobotFactory(robot={self.robot!r}, domain={self.domain!r})"
