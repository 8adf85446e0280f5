"""Streaming learn: counts are aggregated while the log is read, so memory is bounded by
the distinct rows, not the lines. The 10-million-line figure is measured by
benchmarks/learn_memory.py (too slow for the quick suite); here 150k lines."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from likeme.core import Domain, count_experiences, read_experiences
from likeme.core.learning.experience import count_log

# The child's own peak: VmHWM is per address space, so unlike ru_maxrss it does not start
# from the size of the (large) pytest process the child was forked from.
_LEARN = ("import sys; from likeme.cli import main; rc = main(sys.argv[1:]); "
          "print([l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')][0]);"
          " sys.exit(rc)")


def _write_log(path, lines: int) -> None:
    d = Domain.default()
    rows = [(k, s, a, f) for k in d.kinds for s in d.start_states for a in d.actions
            for f in d.states]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(json.dumps({"kind": k, "state": s, "action": a, "next_state": f,
                                       "seed": 7919 * t, "trial": t, "wall_seconds": 0.5})
                           for t, (k, s, a, f) in ((t, rows[t % len(rows)])
                                                   for t in range(lines))) + "\n")


def _peak_rss_mb(log, out) -> float:
    done = subprocess.run([sys.executable, "-c", _LEARN, "learn", str(log), "-o", str(out)],
                          capture_output=True, text=True, timeout=300, check=True)
    assert f"learned from {log}" in done.stdout
    return int(done.stdout.split()[-1]) / 1024


def test_learn_memory_does_not_grow_with_the_log(tmp_path):
    small, big = tmp_path / "small.jsonl", tmp_path / "big.jsonl"
    _write_log(small, 1_500)
    _write_log(big, 150_000)
    rss_small = _peak_rss_mb(small, tmp_path / "s.json")
    rss_big = _peak_rss_mb(big, tmp_path / "b.json")
    assert rss_big < 200
    # the big log is 100 times longer (~20 MB more text); the peak may not follow it
    assert rss_big < rss_small + 8, (rss_small, rss_big)
    model = json.loads((tmp_path / "b.json").read_text())
    assert np.array(model["counts"]).sum() == 150_000


def test_streamed_counts_equal_the_counts_of_the_records(tmp_path):
    log = tmp_path / "log.jsonl"
    _write_log(log, 1000)
    d = Domain.default()
    assert np.array_equal(count_log(log, d), count_experiences(read_experiences(log, d), d))
    assert count_log(log, d).sum() == 1000
