"""The exception family: every error likeme raises on purpose derives from LikemeError.

A message is one line that names the problem: the file (and line), the bad value,
and where it helps, the valid choices. The command line prints it and exits 2.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "LikemeError",
    "UnknownNameError",
    "DomainError",
    "DataError",
    "ModelFileError",
    "FrameError",
    "CameraError",
    "WorldError",
    "RobotError",
    "RobotFrameError",
    "ExecutorError",
    "LockedError",
    "os_error_text",
]


class LikemeError(Exception):
    """Base class of every error likeme raises on purpose."""


class UnknownNameError(LikemeError, KeyError):
    """A name (state, action, goal, kind, command, ...) that is not one of the valid ones."""

    def __init__(self, what: str, name: object, valid: Iterable[str], where: str = "") -> None:
        self.what = what
        self.name = name
        self.valid = tuple(valid)
        prefix = f"{where}: " if where else ""
        choices = ", ".join(self.valid) if self.valid else "(none)"
        super().__init__(f"{prefix}unknown {what} {name!r}; valid: {choices}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class DomainError(LikemeError, ValueError):
    """An inconsistent domain: duplicate names, a goal aiming at no state, a bad TOML file."""


class DataError(LikemeError, ValueError):
    """Bad experience data: a malformed log line, a bad counts table, a bad argument value."""


class ModelFileError(LikemeError, ValueError):
    """A model file that is missing, truncated, foreign or of an unsupported version."""


class FrameError(LikemeError, ValueError):
    """A recorded frame that cannot be used: wrong shape or dtype, missing file."""


class CameraError(LikemeError, ValueError):
    """A camera description (camera.json) that is missing keys or holds bad values."""


class WorldError(LikemeError, RuntimeError):
    """The simulated world was asked something it cannot do (unknown object, bad scene)."""


class RobotError(WorldError):
    """A robot raised inside one of its calls, or returned what the Robot protocol does not
    allow (a state outside its domain, a frame of the wrong shape); the message names the
    robot's factory, the call and the trial."""


class RobotFrameError(RobotError, FrameError):
    """A robot's frame that breaks the frame format (shape, dtype, size): a RobotError, and
    a FrameError for the loops that fall back when a frame is unusable."""


class ExecutorError(LikemeError, RuntimeError):
    """Workers that cannot be had: a missing extra, an unreachable cluster, cluster nodes
    that cannot import what the robots need."""


class LockedError(LikemeError, RuntimeError):
    """An append-only file (exploration log, run cache) that another process is writing."""


def os_error_text(exc: OSError, path: object = None) -> str:
    """One line for an OSError: ``path: cause`` (the cause as the OS words it, e.g.
    "Permission denied", "No space left on device", "Too many levels of symbolic links")."""
    where = exc.filename if exc.filename is not None else path
    cause = exc.strerror or str(exc) or type(exc).__name__
    if isinstance(exc, IsADirectoryError) and "directory" not in cause.lower():
        cause = f"{cause} (a directory)"
    return f"{where}: {cause}" if where is not None else cause
