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

from likeme.base.errors import DataError, DomainError, LikemeError, RobotError
from likeme.robot import Robot
from likeme.robot.boundary import CheckedRobot, checked

__all__ = ["RobotFactory", "load_factory"]

#: What a factory's product must have before it is a robot at all.
_MEMBERS = ("domain", "camera", "reset", "act", "observe", "observe_background")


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
    """``RobotFactory(robot=None, domain=None, arm=None)()`` builds a robot.

    robot: ``MODULE:FACTORY`` or None (the simulator, ``likeme.world.Tabletop``).
    domain: a domain file, or None (the robot's own; the simulator's is the paper's).
    arm: the simulator's arm (``likeme.world.arms``; None: the domain's, else the default);
    with ``robot``, passed to a factory that takes ``arm=``.
    """

    def __init__(self, robot: str | None = None, *, domain: str | Path | None = None,
                 arm: str | None = None) -> None:
        self.robot = robot
        self.domain = None if domain is None else str(domain)
        self.arm = arm
        self._spec: Any = None

    def _callable(self) -> Any:
        if self.robot is None:
            from likeme.world import Tabletop

            return Tabletop
        return load_factory(self.robot)

    @property
    def name(self) -> str:
        """The factory as errors name it: ``MODULE:FACTORY`` (the simulator's too)."""
        return self.robot or "likeme.world:Tabletop"

    def _build(self) -> CheckedRobot:
        make = self._callable()
        kwargs: dict[str, Any] = {} if self.domain is None else {"domain": self.domain}
        if self.arm is not None:  # the simulator's arm: Tabletop(domain=..., arm=...)
            kwargs = {"domain": self.domain, "arm": self.arm}
            try:
                inspect.signature(make).bind(**kwargs)
            except TypeError:
                raise DataError(f"--arm {self.arm}: the factory {self.name} takes no arm= "
                                "keyword (the simulator, likeme.world:Tabletop, does)") from None
            except ValueError:
                pass
        elif kwargs:
            try:
                inspect.signature(make).bind(**kwargs)
            except TypeError:
                raise DataError(f"--robot {self.robot}: the factory takes no domain= keyword, "
                                f"and --domain {self.domain} needs one (FACTORY(domain=FILE))"
                                ) from None
            except ValueError:  # a builtin without a signature: just call it
                pass
        call = "FACTORY(" + ", ".join(f"{k}=..." for k in kwargs) + ")"
        try:
            robot = make(**kwargs)
        except LikemeError:
            raise
        except SystemExit as exc:  # never exit 0 having done nothing
            raise RobotError(f"robot {self.name}: building it ({call}) called "
                             f"sys.exit({exc.code!r}); a factory returns a robot") from None
        except Exception as exc:  # noqa: BLE001 - whatever a factory raises is its error
            text = " ".join(str(exc).split()) or "(no message)"
            raise RobotError(f"robot {self.name}: building it ({call}) raised "
                             f"{type(exc).__name__}: {text}") from None
        missing = [m for m in _MEMBERS if not hasattr(robot, m)]
        if missing:
            raise RobotError(f"robot {self.name}: {call} returned a {type(robot).__name__} "
                             f"without {', '.join(missing)} (a Robot has "
                             f"{', '.join(_MEMBERS)})")
        return checked(robot, name=self.name)

    def __call__(self) -> Robot:
        robot = self._build()
        spec = robot.domain
        if ((self.domain is not None or self.arm is not None)
                and getattr(spec, "digest", None) != self.spec().digest):
            raise DomainError(f"--robot {self.robot}: the robot built with domain="
                              f"{self.domain} speaks another domain "
                              f"({getattr(spec, 'source', spec)!r})")
        return robot  # type: ignore[return-value]  # a CheckedRobot is a Robot

    def spec(self) -> Any:
        """The DomainSpec the robots speak (a robot without --domain is built once to ask)."""
        if self._spec is None:
            from likeme.spec import load_domain

            if self.domain is not None or self.robot is None:
                from likeme.world.arms import with_arm

                self._spec = with_arm(load_domain(self.domain), self.arm)
            else:
                robot = self._build()
                self._spec = robot.domain
                close = getattr(robot, "close", None)
                if callable(close):
                    close()
        return self._spec

    def __getstate__(self) -> dict[str, Any]:
        return {"robot": self.robot, "domain": self.domain, "arm": self.arm, "_spec": None}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update({"arm": None, **state})

    def __repr__(self) -> str:
        return f"RobotFactory(robot={self.robot!r}, domain={self.domain!r}, arm={self.arm!r})"
