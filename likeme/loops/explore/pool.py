"""Run robot tasks in worker processes, each with its own robot.

MuJoCo's EGL rendering and ``fork`` do not mix, so workers are started with the
``spawn`` method (which re-imports the ``__main__`` script in each worker: scripts keep
their work under ``if __name__ == "__main__":``). Each worker builds one robot from the
factory and keeps it for all the tasks it is given. With ``workers=1`` tasks run in this
process, on one robot. Results come back as they finish, tagged with the task's index;
determinism comes from the per-task seeds, not from the order. A worker that dies (or
whose robot cannot be built) stops the run with a WorldError naming the jobs that were in
flight, never a hang. This is the ``local`` Executor (see ``likeme.loops.explore.executor``).
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.connection
import os
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any

from likeme.base.errors import LikemeError, WorldError
from likeme.loops.explore.executor import IN_FLIGHT_PER_WORKER, job_name
from likeme.robot.boundary import checked_if_robot

__all__ = ["RobotPool"]

#: How long a worker told to stop may take before it is killed [s].
STOP_TIMEOUT_S = 5.0

_ROBOT: Any = None
#: Why this worker has no robot (its factory raised): every task it is given raises it.
_BUILD_ERROR: LikemeError | None = None


def _exit_with_parent() -> None:
    """Leave as soon as the parent process is gone (killed, not only exited)."""
    parent = multiprocessing.parent_process()
    if parent is not None:
        multiprocessing.connection.wait([parent.sentinel])
        os._exit(1)


def _init_worker(factory: Callable[[], Any]) -> None:
    global _ROBOT, _BUILD_ERROR
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    threading.Thread(target=_exit_with_parent, daemon=True).start()
    try:  # a factory's error goes to the parent as one error, not a worker's traceback
        _ROBOT = checked_if_robot(factory())
    except LikemeError as exc:
        _BUILD_ERROR = exc


@contextmanager
def _sigint_held() -> Iterator[None]:
    """Hold Ctrl-C back while a worker may be started: the worker inherits SIGINT blocked
    (so a Ctrl-C while it starts up is no traceback of its own; ``_init_worker`` then
    ignores it for good), and the parent gets the held Ctrl-C as soon as this ends."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _call(index: int, task: Callable[..., Any], args: tuple[Any, ...]) -> tuple[int, Any]:
    if _BUILD_ERROR is not None:
        raise _BUILD_ERROR
    return index, task(_ROBOT, *args)


class RobotPool:
    """``with RobotPool(factory, workers=2) as pool: for i, r in pool.run(task, jobs)``.

    factory: a picklable callable returning a robot (e.g. ``likeme.world.Tabletop``).
    task: a module-level function ``task(robot, *args)``; jobs: a sequence of args tuples.
    At most ``IN_FLIGHT_PER_WORKER * workers`` tasks are queued at a time, so an
    interrupted run stops soon.
    """

    def __init__(self, factory: Callable[[], Any], *, workers: int = 1) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.factory = factory
        self.workers = workers
        self._robot: Any = None
        self._executor: ProcessPoolExecutor | None = None

    def run(self, task: Callable[..., Any],
            jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        """Yield ``(index into jobs, task result)`` as each job finishes."""
        if not jobs:
            return
        if self.workers == 1:
            if self._robot is None:
                self._robot = checked_if_robot(self.factory())
            for index, args in enumerate(jobs):
                yield index, task(self._robot, *args)
            return
        if self._executor is None:
            self._executor = ProcessPoolExecutor(
                self.workers, mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker, initargs=(self.factory,))
        yield from self._stream(task, jobs)

    def _stream(self, task: Callable[..., Any],
                jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        assert self._executor is not None
        pending: dict[Future, int] = {}
        queued = 0
        while queued < len(jobs) or pending:
            while queued < len(jobs) and len(pending) < IN_FLIGHT_PER_WORKER * self.workers:
                with _sigint_held():  # a worker may start here
                    future = self._executor.submit(_call, queued, task, tuple(jobs[queued]))
                pending[future] = queued
                queued += 1
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                try:
                    yield future.result()
                except BrokenProcessPool as exc:
                    self._broken(exc, [jobs[i] for i in sorted(pending.values())])
                del pending[future]

    def _broken(self, exc: BrokenProcessPool, in_flight: list[tuple[Any, ...]]) -> None:
        self.close()
        names = "; ".join(job_name(tuple(args)) for args in in_flight)
        raise WorldError(f"a worker process died while building its robot or running one of "
                         f"{names} ({exc}); run with --workers 1 to see why "
                         "(a script that starts workers keeps its work under "
                         "if __name__ == '__main__')") from None

    def close(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
        close = getattr(self._robot, "close", None)
        if callable(close):
            close()
        self._robot = None

    def stop_now(self) -> None:
        """Stop the workers at once, whatever they are doing (Ctrl-C or an error: a robot
        that hangs must not hold the run): terminated, then killed after STOP_TIMEOUT_S."""
        executor, self._executor = self._executor, None
        if executor is None:
            return
        workers = list((getattr(executor, "_processes", None) or {}).values())
        for proc in workers:
            proc.terminate()
        executor.shutdown(wait=False, cancel_futures=True)
        for proc in workers:
            proc.join(STOP_TIMEOUT_S)
            if proc.is_alive():
                proc.kill()
                proc.join(STOP_TIMEOUT_S)

    def __enter__(self) -> RobotPool:
        return self

    def __exit__(self, *exc: object) -> None:
        if exc and exc[0] is not None:  # leaving on an exception (exc_type first)
            self.stop_now()
        self.close()
