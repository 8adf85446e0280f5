"""export-lerobot killed anywhere (kill -9, so nothing of it can clean up) leaves no
dataset half-written at the target, and the next run removes the temporary folder the
killed one left; a folder whose writer still runs is never touched."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from likeme.io.folders import atomic_folder, sweep_leftovers

pytest.importorskip("pyarrow")

TRIALS = [("pear", "left", "push_right", "right"), ("lemon", "right", "place_left", "left")]
_KILL_AFTER = (0.0, 0.02, 0.1, 0.4)  # [s] after its temporary folder appeared


def _log(path):
    path.write_text("".join(json.dumps({"kind": k, "state": s, "action": a, "next_state": n,
                                        "seed": 1}) + "\n" for k, s, a, n in TRIALS * 50))
    return path


def _temps(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


@pytest.mark.slow
def test_killed_anywhere_then_the_next_run_cleans_up_and_finishes(tmp_path):
    log = _log(tmp_path / "explore.jsonl")
    out = tmp_path / "ds"
    cmd = [sys.executable, "-m", "likeme.cli", "export-lerobot", str(log), "-o", str(out)]
    left = set()
    for delay in _KILL_AFTER:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 120
        while not _temps(tmp_path) and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
        left |= set(_temps(tmp_path))
        if out.exists():  # it finished before the kill: whole, never half
            assert (out / "meta/info.json").exists()
            shutil.rmtree(out)
    assert left, "no run was killed while writing"
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert _temps(tmp_path) == [] and (out / "meta/info.json").exists()


def test_a_leftover_of_a_dead_writer_is_removed_a_live_one_kept(tmp_path):
    out = tmp_path / "ds"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    (tmp_path / f".ds.{dead}.0123abcd.tmp" / "data").mkdir(parents=True)
    (tmp_path / f".ds.{os.getpid()}.0123abcd.tmp").mkdir()  # this process: alive
    (tmp_path / f".ds.x.{dead}.0123abcd.tmp").mkdir()  # another target's
    assert [p.name for p in sweep_leftovers(out)] == [f".ds.{dead}.0123abcd.tmp"]
    assert _temps(tmp_path) == sorted([f".ds.x.{dead}.0123abcd.tmp",
                                       f".ds.{os.getpid()}.0123abcd.tmp"])


def test_a_folder_being_written_is_not_swept(tmp_path):
    out = tmp_path / "ds"
    with atomic_folder(out) as tmp:
        renamed = tmp.with_name(tmp.name.replace(f".{os.getpid()}.", ".999999999."))
        os.rename(tmp, renamed)  # as if its writer's pid were gone, but the lock is held
        assert sweep_leftovers(out) == [] and renamed.exists()
        os.rename(renamed, tmp)
    assert out.is_dir() and _temps(tmp_path) == []
