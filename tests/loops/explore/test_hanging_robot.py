"""Ctrl-C stops explore at once even while two workers hang inside a robot's action: exit
130 with how to resume, one line, and no worker outlives the command."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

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


def _running(pid: int) -> bool:
    """Whether ``pid`` still runs (an exited process not yet reaped by init is a zombie)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow
def test_ctrl_c_with_two_workers_stuck_in_a_robot(tmp_path):
    if (os.cpu_count() or 1) < 2:
        pytest.skip("two workers need two CPUs")
    (tmp_path / "hanging_robot.py").write_text(_HANGING)
    log = tmp_path / "log.jsonl"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    proc = subprocess.Popen([sys.executable, "-m", "likeme.cli", "explore", "--robot",
                             "hanging_robot:make", "--workers", "2", "--trials", "1",
                             "--kinds", "pear", "--quiet", "--log", str(log)], cwd=tmp_path,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    workers: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None and len(workers) < 2:
        workers = _descendants(proc.pid)
        time.sleep(0.1)
    time.sleep(3.0)  # the workers build their robots and start hanging
    assert proc.poll() is None, proc.communicate()
    start = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=_STOP_WITHIN_S)
    assert time.monotonic() - start < _STOP_WITHIN_S
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "resume" in lines[0], err
    time.sleep(0.5)
    assert not [p for p in workers if _running(p)]
