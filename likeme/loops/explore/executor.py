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
from typing import Any, Protocol, runtime_checkable

from likeme.base.errors import DataError, UnknownNameError
from likeme.base.limits import MAX_WORKERS, check_count_flag

__all__ = ["Executor", "EXECUTORS", "IN_FLIGHT_PER_WORKER", "make_executor", "open_executor",
           "job_name"]

#: The executors ``make_executor`` knows, the default first.
EXECUTORS = ("local", "ray")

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


def job_name(args: tuple[Any, ...]) -> str:
    """A job as a person names it in an error: ``pear/left/push_right/3 (seed 42)`` for a
    trial's (TrialSpec, seed); the plain arguments otherwise."""
    first, *rest = args if args else ("",)
    if isinstance(first, tuple) and hasattr(first, "_fields"):  # a TrialSpec or alike
        name = "/".join(map(str, first))
        return f"trial {name}" + (f" (seed {rest[0]})" if len(rest) == 1 else "")
    return "job " + ", ".join(map(repr, args))


def make_executor(factory: Callable[[], Any], *, executor: str = "local", workers: int = 1,
                  address: str | None = None) -> Executor:
    """An executor of kind ``executor`` (one of EXECUTORS) with ``workers`` robots built by
    ``factory``. ``address``: the Ray cluster to join (``HOST:PORT``, ``ray://HOST:PORT``
    or ``auto``; default: the ``RAY_ADDRESS`` environment variable, else a private local
    Ray instance); only for ``ray``."""
    check_count_flag(workers, flag="workers", limit=MAX_WORKERS)
    if executor == "local":
        if address is not None:
            raise DataError(f"an address ({address!r}) is for the ray executor only; the "
                            "local executor runs on this machine")
        from likeme.loops.explore.pool import RobotPool

        return RobotPool(factory, workers=workers)
    if executor == "ray":
        from likeme.loops.explore.ray_pool import RayPool

        return RayPool(factory, workers=workers, address=address)
    raise UnknownNameError("executor", executor, EXECUTORS)


@contextmanager
def open_executor(pool: Executor | None, factory: Callable[[], Any], *, workers: int,
                  executor: str = "local", address: str | None = None,
                  needed: bool = True) -> Iterator[Executor | None]:
    """``pool`` itself when given (the caller closes it), None when no job is ``needed``
    (no workers started for nothing), else a new executor (see :func:`make_executor`)
    closed on exit."""
    if pool is not None or not needed:
        yield pool
        return
    with make_executor(factory, executor=executor, workers=workers, address=address) as own:
        yield own
