"""Self-discovery on the real simulator and perception: a killed run resumed equals an
uninterrupted one (sorted, minus wall_seconds), whatever the number of workers."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from likeme.core import learn
from likeme.loops.explore import ExploreSettings, explore
from tests.commands.cli_run import hears_ctrl_c, likeme

ARGS = ["--kinds", "chicken", "--states", "left", "--actions", "push_right", "place_right",
        "--trials", "6", "--seed", "11"]
N = 12
ATTEMPTS = 3  # tries to catch an exploration in the middle (see _explore_in_the_middle)


def _cli(*args: str, **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    return subprocess.run([sys.executable, "-m", "likeme.cli", *args], capture_output=True,
                          text=True, env=env, timeout=300, **kw)


def _canonical(path) -> list[str]:
    rows = []
    for line in path.read_text().splitlines():
        record = json.loads(line)
        assert record.pop("wall_seconds", 0) >= 0  # the header line has none
        rows.append(json.dumps(record, sort_keys=True))
    return sorted(rows)


def _children(pid: int) -> list[int]:
    """Processes whose parent is ``pid`` (Linux /proc)."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def _explore_until_two_trials(log, **popen) -> subprocess.Popen:
    """Start ``likeme explore`` (2 workers) on ``log``; return once it logged 2 trials."""
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.Popen([sys.executable, "-m", "likeme.cli", "explore", *ARGS,
                             "--workers", "2", "--quiet", "--log", str(log)], env=env, **popen)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_bytes().count(b"\n") >= 3:
            break
        time.sleep(0.02)
    return proc


def _explore_in_the_middle(log, **popen) -> subprocess.Popen:
    """:func:`_explore_until_two_trials`, still running with trials to go. On a loaded
    machine this test's own process may wake too late and find the run over; then it starts
    again on a fresh log (at most ``ATTEMPTS`` times), so an interruption is always tested
    in the middle of a run."""
    for _ in range(ATTEMPTS):
        proc = _explore_until_two_trials(log, **popen)
        if proc.poll() is None and log.read_bytes().count(b"\n") - 1 < N - 1:
            return proc
        proc.communicate(timeout=300)
        log.unlink(missing_ok=True)
    pytest.fail(f"the exploration ended before it could be interrupted, {ATTEMPTS} times")


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    log = tmp_path_factory.mktemp("full") / "log.jsonl"
    done = _cli("explore", *ARGS, "--workers", "1", "--quiet", "--log", str(log))
    assert done.returncode == 0, done.stderr
    return log, done.stdout


@pytest.mark.slow
def test_uninterrupted_log_is_complete_and_learnable(uninterrupted):
    log, stdout = uninterrupted
    header, *records = [json.loads(line) for line in log.read_text().splitlines()]
    assert header["format"] == "likeme-exploration-log" and header["source"] == "paper"
    assert header["domain"]["states"] == ["left", "right", "off_table"]
    assert len(records) == N
    assert {(r["action"], r["trial"]) for r in records} == {
        (a, t) for a in ("push_right", "place_right") for t in range(6)}
    for r in records:
        assert r["kind"] == "chicken" and r["state"] == "left"
        assert r["next_state"] in ("left", "right", "off_table")
        assert r["true_state"] in ("left", "right", "off_table")
        assert r["sim_seconds"] > 0
    wrong = sum(r["next_state"] != r["true_state"] for r in records)
    assert f"disagreed with ground truth on {wrong} of {N}" in stdout
    model = learn(log)
    assert model.transitions.counts_.sum() == N


@pytest.mark.slow
def test_killed_then_resumed_equals_uninterrupted(uninterrupted, tmp_path):
    full, _ = uninterrupted
    log = tmp_path / "log.jsonl"
    proc = _explore_in_the_middle(log, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
    workers = _children(proc.pid)
    assert len(workers) >= 2, "two worker processes should be running"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    lines = log.read_bytes().count(b"\n") - 1  # trials: the first line is the header
    assert 2 <= lines < N, "the run should have been killed in the middle"
    deadline = time.monotonic() + 20  # its workers leave with it
    while time.monotonic() < deadline and any(os.path.exists(f"/proc/{p}") for p in workers):
        time.sleep(0.1)
    assert not [p for p in workers if os.path.exists(f"/proc/{p}")]
    with open(log, "ab") as f:  # what a kill in the middle of a write leaves
        f.write(b'{"kind": "chicken", "state": "left", "act')
    resumed = _cli("explore", *ARGS, "--workers", "2", "--quiet", "--log", str(log))
    assert resumed.returncode == 0, resumed.stderr
    assert f"{N - lines} run now, {lines} reused" in resumed.stdout
    assert f"line {lines + 2} of the log was torn" in resumed.stdout
    assert (tmp_path / "log.jsonl.torn").read_bytes() == \
        b'{"kind": "chicken", "state": "left", "act\n'  # the cut bytes are kept
    assert _canonical(log) == _canonical(full)
    again = _cli("explore", *ARGS, "--quiet", "--log", str(log))
    assert f"0 run now, {N} reused" in again.stdout and _canonical(log) == _canonical(full)


def test_bad_line_in_the_middle_is_an_error_with_its_number(uninterrupted, tmp_path):
    full, _ = uninterrupted
    log = tmp_path / "log.jsonl"
    lines = full.read_text().splitlines()
    log.write_text("\n".join([lines[0], "{broken", *lines[1:]]) + "\n")
    before = log.read_bytes()
    done = _cli("explore", *ARGS, "--quiet", "--log", str(log))
    assert done.returncode == 2
    assert "log.jsonl:2:" in done.stderr and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert log.read_bytes() == before  # never silently dropped or rewritten


def test_another_seed_on_the_same_log_is_refused(uninterrupted, tmp_path):
    full, _ = uninterrupted
    log = tmp_path / "log.jsonl"
    log.write_bytes(full.read_bytes())
    with pytest.raises(Exception, match="another --seed"):
        explore(settings=ExploreSettings(log=log, kinds=["chicken"], states=["left"],
                                         actions=["push_right"], trials=4, seed=12))


def test_unknown_names_and_bad_sizes_exit_2(tmp_path):
    for args, word in ((["--kinds", "banana"], "banana"), (["--trials", "0"], "trials"),
                       (["--actions", "fly"], "fly"), (["--workers", "0"], "workers")):
        done = likeme("explore", *args, "--log", tmp_path / "x.jsonl")  # in this process
        assert done.returncode == 2, (args, done.stderr)
        assert word in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "x.jsonl").exists()


@pytest.mark.slow
def test_ctrl_c_exits_130_with_how_to_resume_and_resume_finishes(uninterrupted, tmp_path):
    """SIGINT to the whole process group (what Ctrl-C in a terminal does), workers too."""
    full, _ = uninterrupted
    log = tmp_path / "log.jsonl"
    proc = _explore_in_the_middle(log, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True,
                                     preexec_fn=hears_ctrl_c)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "resume" in lines[0] and str(log) in lines[0], err
    data = log.read_bytes()
    complete = data[:data.rfind(b"\n") + 1].decode().splitlines()
    assert 3 <= len(complete) <= N  # header + at least two trials, all whole JSON lines
    assert all(isinstance(json.loads(line), dict) for line in complete)
    resumed = _cli("explore", *ARGS, "--workers", "2", "--quiet", "--log", str(log))
    assert resumed.returncode == 0, resumed.stderr
    assert _canonical(log) == _canonical(full)
