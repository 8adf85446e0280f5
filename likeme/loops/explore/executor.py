"""Where robot tasks run: the Executor interface and the choice between its two kinds.

An executor runs module-level tasks ``task(robot, *args)`` on robots it builds once per
worker from a picklable factory, and yields ``(index into jobs, result)`` as each job
finishes. Only the caller (the driver) writes results; the order they come back in does
not matter, since every job carries its own seed.

- ``local``: worker processes on this machine (``RobotPool``; ``workers=1`` runs in this
  process). The default.
- ``ray``: one robot per Ray actor, on a local Ray instance or on a cluster (``address``);
  needs the ``ray`` extra (``pip install 'likeme[ray]'``).

Both keep at most ``IN_FLIGHT_PER_WORKER * workers`` jobs in flight (back-pressure: an
interrupted run stops soon, and memory is bounded by the workers, not by the jobs), and
both turn a worker that dies into an error naming the jobs in flight on it (the one it
was running among them), never a silent respawn and never a lost job.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Literal, Protocol, get_args, runtime_checkable

from likeme.base.errors import DataError, UnknownNameError
from likeme.base.limits import MAX_WORKERS, check_count_flag

__all__ = ["Executor", "ExecutorKind", "ExecutorSettings", "DEFAULT_EXECUTOR", "EXECUTORS",
           "IN_FLIGHT_PER_WORKER", "make_executor", "open_executor", "job_name"]

#: Where the workers of a run live.
ExecutorKind = Literal["local", "ray"]
#: The executors ``make_executor`` knows, the default first.
EXECUTORS: tuple[ExecutorKind, ...] = get_args(ExecutorKind)

#: Jobs queued per worker: two keep a worker busy while the driver writes the previous
#: result, and no more are needed since a trial (~0.1 s) dwarfs the hand-over.
IN_FLIGHT_PER_WORKER = 2


@runtime_checkable
class Executor(Protocol):
    """``with executor: for index, result in executor.run(task, jobs): ...``"""

    workers: int

    def run(self, task: Callable[..., Any],
            jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        """Yield ``(index into jobs, task(robot, *jobs[index]))`` as each job finishes."""
        ...

    def close(self) -> None:
        """Stop the workers and close their robots."""
        ...

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc: object) -> None: ...


@dataclass(frozen=True)
class ExecutorSettings:
    """Where a run's robots work and how many: ``kind`` (one of EXECUTORS), ``workers``
    (1..MAX_WORKERS robots, one per worker process or Ray actor) and ``address`` (the Ray
    cluster to join: ``HOST:PORT``, ``ray://HOST:PORT`` or ``auto``; default: the
    ``RAY_ADDRESS`` environment variable, else a private local Ray instance; only for
    ``ray``). Checked on construction (DataError / UnknownNameError, one line)."""

    kind: ExecutorKind = "local"
    workers: int = 1
    address: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in EXECUTORS:
            raise UnknownNameError("executor", self.kind, EXECUTORS)
        check_count_flag(self.workers, flag="workers", limit=MAX_WORKERS)
        if self.kind == "local" and self.address is not None:
            raise DataError(f"an address ({self.address!r}) is for the ray executor only; the "
                            "local executor runs on this machine")


#: The executor a run uses unless told: one robot in this process.
DEFAULT_EXECUTOR = ExecutorSettings()


def job_name(args: tuple[Any, ...]) -> str:
    """A job as a person names it in an error: ``pear/left/push_right/3 (seed 42)`` for a
    trial's (TrialSpec, seed); the plain arguments otherwise."""
    first, *rest = args if args else ("",)
    if isinstance(first, tuple) and hasattr(first, "_fields"):  # a TrialSpec or alike
        name = "/".join(map(str, first))
        return f"trial {name}" + (f" (seed {rest[0]})" if len(rest) == 1 else "")
    return "job " + ", ".join(map(repr, args))


def make_executor(factory: Callable[[], Any],
                  settings: ExecutorSettings = DEFAULT_EXECUTOR) -> Executor:
    """An executor of ``settings.kind`` with ``settings.workers`` robots built by
    ``factory`` (see :class:`ExecutorSettings`)."""
    if settings.kind == "ray":
        from likeme.loops.explore.ray_pool import RayPool

        return RayPool(factory, workers=settings.workers, address=settings.address)
    from likeme.loops.explore.pool import RobotPool

    return RobotPool(factory, workers=settings.workers)


@contextmanager
def open_executor(pool: Executor | None, factory: Callable[[], Any],
                  settings: ExecutorSettings) -> Iterator[Executor]:
    """``pool`` itself when given (the caller closes it), else a new executor of
    ``settings`` (see :func:`make_executor`) closed on exit."""
    if pool is not None:
        yield pool
        return
    with make_executor(factory, settings) as own:
        yield own
