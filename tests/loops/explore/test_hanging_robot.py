"""Ctrl-C stops explore at once even while two workers hang inside a robot's action, local
processes or Ray actors: exit 130 with how to resume, one line, and no worker (nor any Ray
process: raylet, GCS, actors) outlives the command. More Ray workers than CPUs are refused
before Ray starts."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time

import pytest

from likeme.base.limits import MAX_WORKERS, usable_cpus
from tests.commands.cli_run import hears_ctrl_c

_HANGING = """
import time
from likeme.testing import ScriptedRobot


class Hanging(ScriptedRobot):
    def act(self, *args, **kwargs):
        time.sleep(3600)  # a robot that never answers


def make():
    return Hanging()
"""
_STOP_WITHIN_S = 60.0  # a stuck shutdown waits the full hour; the stop takes seconds


def _descendants(pid: int) -> set[int]:
    """Every process below ``pid`` (Linux /proc)."""
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    parents[int(entry)] = int(f.read().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _command(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def _running(pid: int) -> bool:
    """Whether ``pid`` still runs (an exited process not yet reaped by init is a zombie)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _hanging_workers(pid: int, executor: str) -> set[int]:
    """The processes below ``pid`` that run robots: every child for local workers; for Ray,
    its actor processes (``ray::...``), beside the raylet and GCS it also starts."""
    found = _descendants(pid)
    if executor == "ray":
        return {p for p in found if _command(p).startswith("ray::")}
    return found


@pytest.mark.slow
@pytest.mark.parametrize("executor", ["local", "ray"])
def test_ctrl_c_with_two_workers_stuck_in_a_robot(tmp_path, executor):
    _interrupt(tmp_path, executor, settle_s=3.0, wanted=2)


@pytest.mark.slow
def test_ctrl_c_while_the_workers_start_up(tmp_path):
    """The Ctrl-C reaches the workers while they are still importing (before their own
    handler is set): still one line, no worker's traceback."""
    _interrupt(tmp_path, "local", settle_s=0.0, wanted=1)


def _interrupt(tmp_path, executor: str, *, settle_s: float, wanted: int) -> None:
    """Ctrl-C to the whole process group ``settle_s`` after ``wanted`` workers run."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("two workers need two CPUs")
    if executor == "ray":
        pytest.importorskip("ray")
    (tmp_path / "hanging_robot.py").write_text(_HANGING)
    log = tmp_path / "log.jsonl"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    env.pop("RAY_ADDRESS", None)  # a private Ray instance, started and stopped by the run
    proc = subprocess.Popen([sys.executable, "-m", "likeme.cli", "explore", "--robot",
                             "hanging_robot:make", "--executor", executor, "--workers", "2",
                             "--trials", "1", "--kinds", "pear", "--quiet", "--log",
                             str(log)], cwd=tmp_path,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True,
                            preexec_fn=hears_ctrl_c)
    deadline = time.monotonic() + 180
    workers: set[int] = set()
    every: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None and len(workers) < wanted:
        workers = _hanging_workers(proc.pid, executor)
        every |= _descendants(proc.pid)
        time.sleep(0.01 if settle_s == 0 else 0.1)
    time.sleep(settle_s)  # the workers build their robots and start hanging
    every |= _descendants(proc.pid)
    assert proc.poll() is None, proc.communicate()
    assert len(workers) >= wanted, [_command(p) for p in every]
    start = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=_STOP_WITHIN_S)
    assert time.monotonic() - start < _STOP_WITHIN_S
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "resume" in lines[0], err
    time.sleep(0.5)
    assert not [_command(p) for p in every if _running(p)]


@pytest.mark.parametrize("workers, match", [
    ([str(usable_cpus() + 1)], rf"--workers {usable_cpus() + 1} is more than the "
                               rf"{usable_cpus()} CPUs of this machine; .*--oversubscribe"),
    (["100000", "--oversubscribe"], rf"--workers must be a whole number in 1\.\.{MAX_WORKERS}, "
                                    r"got 100000"),
])
def test_ray_workers_beyond_the_cpus_are_refused_before_ray_starts(tmp_path, workers, match):
    proc = subprocess.run([sys.executable, "-m", "likeme.cli", "explore", "--executor", "ray",
                           "--workers", *workers, "--trials", "1", "--quiet", "--log",
                           str(tmp_path / "log.jsonl")], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert re.search(match, proc.stderr), proc.stderr
    assert not (tmp_path / "log.jsonl").exists()
