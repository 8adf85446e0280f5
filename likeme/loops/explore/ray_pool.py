"""Run robot tasks on Ray actors: the ``ray`` Executor (``pip install 'likeme[ray]'``).

One robot per actor, built once from the factory when the actor starts; each job is one
call of an actor's method (a Ray task), and its result comes back to the driver, which
alone writes it. At most ``IN_FLIGHT_PER_WORKER`` calls wait on each actor. Actors are
never restarted and calls never retried (``max_restarts=0``, ``max_task_retries=0``): an
actor that dies is a WorldError naming the jobs it held (at most IN_FLIGHT_PER_WORKER, the
one it was running among them), and every job that finished before it is already with
the caller (an exploration's log keeps it), so running the same command again resumes.

Where it runs: ``address=None`` joins the cluster named by ``RAY_ADDRESS`` if that is set,
else starts a private Ray instance on this machine with ``workers`` CPUs (stopped on
close); ``"auto"`` joins the cluster this machine is a node of (``ray start``);
``HOST:PORT`` or ``ray://HOST:PORT`` joins that head. A Ray the caller initialised already
(``ray.init``) is used as it is and left running. Ray is imported only here; a RayPool
connects and starts its actors when it is made, so that a cluster problem is one error
before any work.
"""

from __future__ import annotations

import importlib.metadata
import os
import re
import socket
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from likeme.base.errors import ExecutorError, LikemeError, WorldError
from likeme.loops.explore.executor import IN_FLIGHT_PER_WORKER, job_name
from likeme.robot.boundary import checked_if_robot

__all__ = ["RayPool", "RAY_EXTRA"]

#: What to install for this executor.
RAY_EXTRA = "pip install 'likeme[ray]'"
#: [s] how long a cluster head may take to accept a connection before it is unreachable.
CONNECT_TIMEOUT_S = 5.0
#: [s] how long the actors may take to start and build their robots (a busy cluster may
#: queue them; a robot builds in seconds).
ACTOR_START_TIMEOUT_S = 300.0
_MISSING_MODULE = re.compile(r"No module named '([^']+)'")
_ERROR_LINE = re.compile(r"^\s*(\w+(?:Error|Exception)\b.*)$", re.MULTILINE)


#: Ray's switch between a node address reachable from other machines (1, Ray's default on
#: Linux) and loopback only (0). A private instance -- no address given, none in
#: RAY_ADDRESS -- sets it to 0 before Ray is imported, so that every Ray process of the run
#: listens and talks on 127.0.0.1 only (Ray otherwise resolves 127.0.0.1 to the machine's
#: network address, even when told ``_node_ip_address="127.0.0.1"``).
LOOPBACK_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


def _import_ray(*, private: bool = False) -> Any:
    if private:
        os.environ.setdefault(LOOPBACK_ENV, "0")
    try:
        import ray
    except ImportError:
        raise ExecutorError(f"the ray executor needs Ray: {RAY_EXTRA}") from None
    return ray


def _check_reachable(address: str) -> None:
    """A one-line error now for a head that is not there (Ray itself would retry for
    minutes)."""
    hostport = address.removeprefix("ray://")
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise ExecutorError(f"bad Ray address {address!r}: give HOST:PORT (what 'ray start "
                            "--head' prints), ray://HOST:PORT, or auto")
    try:
        socket.create_connection((host.strip("[]"), int(port)), CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise ExecutorError(f"cannot reach a Ray cluster at {address} "
                            f"({exc.strerror or exc}): start its head with 'ray start "
                            "--head' and pass the address it prints") from None


def _connect(ray: Any, address: str | None, workers: int) -> bool:
    """Initialise Ray for ``address``; True when this call started it (and so stops it)."""
    if ray.is_initialized():
        return False
    address = address or os.environ.get("RAY_ADDRESS") or None
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no reporting from a lab
    quiet = {"log_to_driver": False, "configure_logging": False}
    if address is None:  # a private instance on loopback, stopped on close
        ray.init(address="local", num_cpus=workers, include_dashboard=False,
                 _node_ip_address="127.0.0.1", **quiet)
        return True
    if address != "auto":
        _check_reachable(address)
    try:
        ray.init(address=address, **quiet)
    except ConnectionError as exc:
        raise ExecutorError(f"cannot join the Ray cluster at {address}: "
                            f"{str(exc).splitlines()[0]}") from None
    cpus = int(ray.cluster_resources().get("CPU", 0))
    if workers > cpus:
        ray.shutdown()
        raise ExecutorError(f"the Ray cluster at {address} has {cpus} CPUs; --workers "
                            f"{workers} asks for more (each robot takes one)")
    return True


class _RobotActor:
    """The Ray actor: one robot, built from the factory when the actor starts."""

    def __init__(self, factory: Callable[[], Any]) -> None:
        self.robot: Any = None
        self.error: LikemeError | None = None
        try:  # a factory's error reaches the driver as itself, not as a dead actor
            self.robot = checked_if_robot(factory())
        except LikemeError as exc:
            self.error = exc

    def ready(self) -> str:
        if self.error is not None:
            raise self.error
        return _version()

    def call(self, task: Callable[..., Any], args: tuple[Any, ...]) -> Any:
        if self.error is not None:
            raise self.error
        return task(self.robot, *args)


def _version() -> str:
    """The installed likeme's version, as a node and the driver each see it."""
    try:
        return importlib.metadata.version("likeme")
    except importlib.metadata.PackageNotFoundError:
        return "(not installed)"


def _error_line(exc: BaseException) -> str:
    """The error a Ray exception carries, on one line (Ray's text holds a traceback)."""
    text = str(exc)
    found = _ERROR_LINE.findall(text)
    return found[-1].strip() if found else text.strip().splitlines()[0]


class RayPool:
    """``with RayPool(factory, workers=4, address="auto") as pool: pool.run(task, jobs)``:
    the Executor interface on ``workers`` Ray actors (see the module doc)."""

    def __init__(self, factory: Callable[[], Any], *, workers: int = 1,
                 address: str | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.factory = factory
        self.workers = workers
        self.address = address
        private = address is None and not os.environ.get("RAY_ADDRESS")
        self._ray: Any = _import_ray(private=private)
        self._owned = False
        self._actors: list[Any] = []
        try:
            self._start()
        except BaseException:
            self.close()
            raise

    def _start(self) -> None:
        ray = self._ray
        self._owned = _connect(ray, self.address, self.workers)
        actor = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_RobotActor)
        self._actors = [actor.remote(self.factory) for _ in range(self.workers)]
        refs = [a.ready.remote() for a in self._actors]
        done, waiting = ray.wait(refs, num_returns=len(refs), timeout=ACTOR_START_TIMEOUT_S)
        if waiting:
            raise ExecutorError(f"{len(waiting)} of {self.workers} Ray actors did not start "
                                f"within {ACTOR_START_TIMEOUT_S:.0f} s: the cluster may "
                                "have no free CPUs ('ray status' shows them)")
        try:
            versions = set(ray.get(done))
        except ray.exceptions.RayTaskError as exc:
            cause = getattr(exc, "cause", None)
            if isinstance(cause, LikemeError):
                raise cause from None
            raise self._start_error(exc) from None
        except ray.exceptions.RayError as exc:
            raise self._start_error(exc) from None
        if versions != {_version()}:
            raise ExecutorError(f"Ray nodes run likeme {', '.join(sorted(versions))} but "
                                f"this driver runs {_version()}: install the same on every "
                                "node")

    def _start_error(self, exc: BaseException) -> Exception:
        missing = _MISSING_MODULE.search(str(exc))
        if missing:
            what = ("likeme" if missing[1].split(".")[0] == "likeme"
                    else f"likeme and the robot factory's package ({missing[1]})")
            return ExecutorError(f"Ray workers cannot import {missing[1]!r}: install {what} "
                                 "on every node of the cluster, in the Python that runs Ray")
        return WorldError(f"a Ray actor could not build its robot: {_error_line(exc)}")

    def run(self, task: Callable[..., Any],
            jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        """Yield ``(index into jobs, task result)`` as each job finishes."""
        if not jobs:
            return
        if not self._actors:
            raise WorldError("this RayPool is closed: make a new one")
        yield from self._stream(task, jobs)

    def _stream(self, task: Callable[..., Any],
                jobs: Sequence[tuple[Any, ...]]) -> Iterator[tuple[int, Any]]:
        ray = self._ray
        free = deque(a for _ in range(IN_FLIGHT_PER_WORKER) for a in self._actors)
        pending: dict[Any, tuple[int, Any]] = {}
        queued = 0
        while queued < len(jobs) or pending:
            while queued < len(jobs) and free:
                actor = free.popleft()
                pending[actor.call.remote(task, tuple(jobs[queued]))] = (queued, actor)
                queued += 1
            [ref], _ = ray.wait(list(pending), num_returns=1)
            index, actor = pending.pop(ref)
            try:
                result = ray.get(ref)
            except ray.exceptions.RayTaskError as exc:  # the task raised: raise the same
                cause = getattr(exc, "cause", None)
                raise (cause if isinstance(cause, BaseException) else exc) from None
            except ray.exceptions.RayError as exc:  # the actor (or its node) died
                self.close()
                raise self._died(exc, jobs, [index] + [i for i, a in pending.values()
                                                       if a is actor]) from None
            free.append(actor)
            yield index, result

    @staticmethod
    def _died(exc: BaseException, jobs: Sequence[tuple[Any, ...]],
              on_actor: list[int]) -> WorldError:
        """The jobs the dead actor held: the one it was running is among them (a job that
        had just finished may not have got its result out before the process went)."""
        names = [job_name(tuple(jobs[i])) for i in sorted(on_actor)]
        held = names[0] if len(names) == 1 else "one of " + ", ".join(names)
        return WorldError(f"the Ray actor running {held} died ({_error_line(exc)}); none "
                          "of these was recorded, the jobs that finished are kept: running "
                          "the same command again resumes")

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor)
        self._actors = []
        if self._owned:
            self._ray.shutdown()
            self._owned = False

    def __enter__(self) -> RayPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
