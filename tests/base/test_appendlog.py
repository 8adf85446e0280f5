"""One writer per log, shown with real processes: a second writer of the exploration log or
of the run cache is refused at once, naming the holder's pid, and nothing is lost."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from likeme.base.appendlog import AppendLog
from likeme.base.errors import DataError, LockedError
from likeme.experiments.cache import RunCache
from likeme.loops.explore.log import LogWriter, read_log

# A writer in another process: takes the lock on argv[2] as argv[1] says, writes record
# 0, says so, and holds the lock until its stdin closes -- then writes record 1.
_HOLDER = """
import json, sys
from likeme.base.appendlog import AppendLog
from likeme.experiments.cache import RunCache
from likeme.loops.explore.log import LogWriter
record = lambda t: {"kind": "pear", "state": "left", "action": "push_right",
                    "next_state": "right", "seed": 0, "trial": t}
mode, path = sys.argv[1:]
opened = {"log": LogWriter, "cache": RunCache, "raw": AppendLog}[mode](path)
write = {"log": lambda t: opened.write(record(t)),
         "cache": lambda t: opened.put(("k", t), {"v": t}),
         "raw": lambda t: opened.append(json.dumps(record(t)).encode())}[mode]
write(0)
print("locked", flush=True)
sys.stdin.read()
write(1)
opened.close()
"""


def _holder(mode: str, path) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", _HOLDER, mode, str(path)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "locked"
    return proc


def _release(proc: subprocess.Popen) -> None:
    proc.stdin.close()
    assert proc.wait(timeout=60) == 0


def test_second_log_writer_is_refused_at_once_naming_the_holder(tmp_path):
    log = tmp_path / "explore.jsonl"
    proc = _holder("log", log)
    try:
        start = time.monotonic()
        with pytest.raises(LockedError, match=rf"explore\.jsonl: .* in use by process "
                                              rf"{proc.pid}\b"):
            LogWriter(log)
        assert time.monotonic() - start < 5.0  # refused, not waited for
        assert len(read_log(log).records) == 1  # readers are not blocked
    finally:
        _release(proc)
    with LogWriter(log) as w:  # the lock went with the holder; nothing it wrote is lost
        assert [r["trial"] for r in w.contents.records] == [0, 1]


def test_second_run_cache_is_refused_naming_the_holder(tmp_path):
    path = tmp_path / "runs.jsonl"
    proc = _holder("cache", path)
    try:
        with pytest.raises(LockedError, match=rf"in use by process {proc.pid}\b"):
            RunCache(path)
    finally:
        _release(proc)
    with RunCache(path) as cache:
        assert len(cache) == 2 and cache.get(("k", 1)) == {"v": 1}


def test_explore_command_refuses_a_log_in_use(tmp_path):
    log = tmp_path / "explore.jsonl"
    proc = _holder("raw", log)
    try:
        done = subprocess.run([sys.executable, "-m", "likeme.cli", "explore", "--log", str(log),
                               "--trials", "1", "--quiet"], capture_output=True, text=True,
                              timeout=120)
    finally:
        _release(proc)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and f"in use by process {proc.pid}" in done.stderr
    assert [json.loads(line)["trial"] for line in log.read_text().splitlines()] == [0, 1]


@pytest.mark.parametrize("path", ["/dev/full", "/dev/zero", "/dev/null"])
def test_a_device_is_refused_not_written(path):
    with pytest.raises(DataError, match=rf"{path}: is not a regular file"):
        AppendLog(path)


def test_a_fifo_is_refused_at_once(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(DataError, match=r"fifo: is not a regular file"):
        AppendLog(fifo)


_FILE_LIMIT = """
import resource, signal, sys
from likeme.base.appendlog import AppendLog
from likeme.base.errors import DataError
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
with AppendLog(sys.argv[1]) as log:
    log.append(b"x" * 10)
    resource.setrlimit(resource.RLIMIT_FSIZE, (16, 16))
    try:
        log.append(b"y" * 10)  # the first 5 bytes fit, then the write fails
    except DataError as exc:
        print(exc)
"""


def test_a_failed_append_leaves_no_half_line(tmp_path):
    path = tmp_path / "log.jsonl"
    done = subprocess.run([sys.executable, "-c", _FILE_LIMIT, str(path)], capture_output=True,
                          text=True, timeout=60, check=True)
    assert "cannot write log" in done.stdout and str(path) in done.stdout
    assert path.read_bytes() == b"x" * 10 + b"\n"
