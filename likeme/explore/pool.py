"""Run robot tasks in worker processes, each with its own robot.

MuJoCo's EGL rendering and ``fork`` do not mix, so workers are started with the
``spawn`` method; each builds one robot from the factory and keeps it for all the
tasks it is given. With ``workers=1`` tasks run in this process, on one robot.
Results come back as they finish, tagged with the task's index; determinism comes
from the per-task seeds, not from the order.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterator, Sequence
from typing import Any

__all__ = ["RobotPool"]

_ROBOT: Any = None


def _init_worker(factory: Callable[[], Any]) -> None:
    global _ROBOT
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    _ROBOT = factory()


def _call(payload: tuple[int, Callable[..., Any], tuple[Any, ...]]) -> tuple[int, Any]:
    index, task, args = payload
    return index, task(_ROBOT, *args)


class RobotPool:
    """``with RobotPool(factory, workers=2) as pool: for i, r in pool.run(task, jobs)``.

    factory: a picklable callable returning a robot (e.g. ``likeme.world.Tabletop``).
    task: a module-level function ``task(robot, *args)``; jobs: a sequence of args tuples.
    """

    def __init__(self, factory: Callable[[], Any], *, workers: int = 1) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.factory = factory
        self.workers = workers
        self._robot: Any = None
        self._pool: Any = None

    def run(self, task: Callable[..., Any],
            jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        """Yield ``(index into jobs, task result)`` as each job finishes."""
        if not jobs:
            return
        if self.workers == 1:
            if self._robot is None:
                self._robot = self.factory()
            for index, args in enumerate(jobs):
                yield index, task(self._robot, *args)
            return
        if self._pool is None:
            context = multiprocessing.get_context("spawn")
            self._pool = context.Pool(self.workers, initializer=_init_worker,
                                      initargs=(self.factory,))
        payloads = [(i, task, tuple(args)) for i, args in enumerate(jobs)]
        yield from self._pool.imap_unordered(_call, payloads, chunksize=1)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None
        close = getattr(self._robot, "close", None)
        if callable(close):
            close()
        self._robot = None

    def __enter__(self) -> RobotPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
