"""The executors: local worker processes and Ray actors keep the same guarantees.

Ray runs as a local instance started once for this module (``ray.init(num_cpus=2)`` in a
temporary directory, on loopback); its start-up costs seconds, so the Ray tests are few.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import executor_tasks
import pytest
from executor_tasks import DOOMED, JOBS
from test_explore import _canonical  # the log as a sorted set, apart from wall_seconds

from likeme.base.errors import DataError, ExecutorError, UnknownNameError, WorldError
from likeme.loops.explore import (
    IN_FLIGHT_PER_WORKER,
    ExecutorSettings,
    ExploreSettings,
    explore,
    make_executor,
)

PLAN = {"kinds": ["pear"], "states": ["left"], "actions": ["push_right", "place_left"],
        "seed": 3}
TRIALS = 3
N = 2 * TRIALS


def _env() -> dict[str, str]:
    return dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"),
                RAY_USAGE_STATS_ENABLED="0")


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "likeme.cli", *args], capture_output=True,
                          text=True, env=_env(), timeout=300)


def _plan_args(trials: int) -> list[str]:
    return ["--kinds", *PLAN["kinds"], "--states", *PLAN["states"], "--actions",
            *PLAN["actions"], "--seed", str(PLAN["seed"]), "--trials", str(trials)]


@pytest.fixture(scope="module", autouse=True)
def loopback_only():
    """Every Ray process these tests start, in this process or a child, on loopback only
    (set before Ray is first imported; see likeme.loops.explore.ray_pool.LOOPBACK_ENV)."""
    from likeme.loops.explore.ray_pool import LOOPBACK_ENV

    old = os.environ.get(LOOPBACK_ENV)
    os.environ[LOOPBACK_ENV] = "0"
    yield
    if old is None:
        os.environ.pop(LOOPBACK_ENV, None)
    else:
        os.environ[LOOPBACK_ENV] = old


@pytest.fixture(scope="module")
def ray_address(loopback_only):
    """A local Ray instance for this module; the GCS address a driver joins."""
    import ray
    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(executor_tasks)  # Ray workers lack tests/
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    temp = tempfile.mkdtemp(prefix="likeme-ray-")  # short: Ray's socket paths must fit
    ray.init(num_cpus=2, _temp_dir=temp, include_dashboard=False, log_to_driver=False,
             _node_ip_address="127.0.0.1", configure_logging=False)
    try:
        yield ray.get_runtime_context().gcs_address
    finally:
        ray.shutdown()
        cloudpickle.unregister_pickle_by_value(executor_tasks)
        shutil.rmtree(temp, ignore_errors=True)


@pytest.fixture(params=["local", "ray"])
def executor(request) -> str:
    if request.param == "ray":
        request.getfixturevalue("ray_address")
    return request.param


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted local run the Ray runs must equal."""
    log = tmp_path_factory.mktemp("local") / "log.jsonl"
    explore(settings=ExploreSettings(log=log, trials=TRIALS, **PLAN))
    return log


@pytest.mark.slow
def test_a_dying_worker_is_an_error_naming_its_trial(executor):
    seen = []
    with make_executor(dict, ExecutorSettings(kind=executor, workers=2)) as pool, \
            pytest.raises(WorldError) as info:
        for index, _ in pool.run(executor_tasks.die_at, JOBS):
            seen.append(index)
    message = str(info.value)
    assert f"pear/left/push_right/{DOOMED}" in message and "\n" not in message, message
    assert DOOMED not in seen and len(seen) == len(set(seen))


@pytest.mark.slow
def test_back_pressure_bounds_the_jobs_in_flight_and_errors_pass_through(executor,
                                                                        tmp_path):
    started = tmp_path / "started"
    jobs = [(str(started), i, 0.01) for i in range(40)]
    with make_executor(dict, ExecutorSettings(kind=executor, workers=2)) as pool:
        results = pool.run(executor_tasks.record_start, jobs)
        first = [next(results)]
        time.sleep(0.5)  # a slow driver: without a bound, every job would start now
        waiting = started.read_text().count("\n")
        rest = list(results)
        with pytest.raises(DataError, match=f"trial {DOOMED} is bad on purpose"):
            list(pool.run(executor_tasks.fail_at, JOBS))  # a task's error, as it was raised
    assert waiting <= IN_FLIGHT_PER_WORKER * 2
    assert sorted(i for i, _ in first + rest) == list(range(40))  # none lost or repeated


@pytest.mark.slow
def test_killed_ray_driver_resumes_from_its_log_on_any_number_of_actors(
        ray_address, reference, tmp_path):
    log = tmp_path / "log.jsonl"
    args = ["explore", *_plan_args(TRIALS), "--quiet", "--log", str(log), "--executor", "ray",
            "--address", ray_address, "--workers", "2"]
    proc = subprocess.Popen([sys.executable, "-m", "likeme.cli", *args], env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_bytes().count(b"\n") >= 2:  # the header and a trial
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    lines = log.read_bytes().count(b"\n") - 1  # trials: the first line is the header
    assert 1 <= lines < N, "the driver should have been killed in the middle"
    resumed = explore(settings=ExploreSettings(log=log, trials=TRIALS, **PLAN),
                      executor=ExecutorSettings(kind="ray"))
    assert (resumed.ran, resumed.reused) == (N - lines, lines)
    assert _canonical(log) == _canonical(reference)  # 2 actors, then 1, equal 1 process


@pytest.mark.slow
def test_executed_table_on_ray_equals_the_local_one(ray_address):
    from likeme.core import learn
    from likeme.experiments.executed import executed_table
    from likeme.experiments.settings import ReproduceSettings
    from likeme.loops.explore import simulated_robot

    model, same = learn("gambit"), ReproduceSettings(executions=1, kinds=["chicken"], seed=4)
    local = executed_table(model, simulated_robot, settings=same)
    on_ray = executed_table(model, simulated_robot, settings=same,
                            executor=ExecutorSettings(kind="ray", workers=2))
    assert on_ray.runs == local.runs > 0 and on_ray.rates == local.rates
    assert [d.rates for d in on_ray.demos] == [d.rates for d in local.demos]
    assert [d.seen for d in on_ray.demos] == [d.seen for d in local.demos]


@pytest.mark.slow
def test_nodes_that_cannot_import_the_factory_are_one_error(ray_address, tmp_path,
                                                             monkeypatch):
    (tmp_path / "mylab_robot.py").write_text("def make():\n    return {}\n")
    monkeypatch.syspath_prepend(str(tmp_path))  # importable here, not on the Ray nodes
    import mylab_robot

    try:
        with pytest.raises(ExecutorError, match="cannot import 'mylab_robot'.*every node"):
            make_executor(mylab_robot.make, ExecutorSettings(kind="ray"))
    finally:
        sys.modules.pop("mylab_robot", None)


def test_choosing_an_executor_checks_its_arguments():
    with pytest.raises(UnknownNameError, match="local, ray"):
        ExecutorSettings(kind="slurm")
    with pytest.raises(DataError, match="ray executor only"):
        ExecutorSettings(address="127.0.0.1:6379")
    with pytest.raises(DataError, match="workers"):
        ExecutorSettings(workers=0)


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_unreachable_address_is_one_line_and_exit_2(tmp_path):
    done = _cli("explore", *_plan_args(1), "--log", str(tmp_path / "x.jsonl"),
                "--executor", "ray", "--address", f"127.0.0.1:{_closed_port()}")
    assert done.returncode == 2
    assert "cannot reach a Ray cluster at 127.0.0.1:" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr


@pytest.mark.slow
def test_without_ray_the_error_names_the_extra(tmp_path):
    code = ("import sys; sys.modules['ray'] = None; from likeme.cli import main; "
            "sys.exit(main(sys.argv[1:]))")
    done = subprocess.run([sys.executable, "-c", code, "explore", *_plan_args(1), "--log",
                           str(tmp_path / "x.jsonl"), "--executor", "ray"],
                          capture_output=True, text=True, env=_env(), timeout=300)
    assert done.returncode == 2
    assert "pip install 'likeme[ray]'" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
