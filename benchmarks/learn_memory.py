"""Streaming learn: peak resident memory of ``likeme learn`` on generated exploration logs of
growing length, each run in its own process (its peak resident set, VmHWM).

The counts are aggregated while the log is read, so memory is bounded by the number of
distinct (kind, state, action, next state) rows -- 162 in the paper's domain -- and the
peak should stay flat as the log grows (the issue's target: < 200 MB at 10 million lines).
Peers in the same process: reading the whole log into a list of records first (what learn
did before streaming), at the smallest size only.

    .venv/bin/python benchmarks/learn_memory.py            # 100k, 1M and 10M lines
    .venv/bin/python benchmarks/learn_memory.py --quick    # 100k and 1M lines
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from likeme.core import Domain

# Peak RSS of the child itself (VmHWM: per address space, reset by exec).
_PEAK = "print([l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')][0])"
_LEARN = ("import sys; from likeme.cli import main; rc = main(sys.argv[1:]); " + _PEAK
          + "; sys.exit(rc)")
_WHOLE = ("import sys, json; from pathlib import Path; "
          "records = [json.loads(line) for line in Path(sys.argv[1]).read_text().splitlines()]; "
          + _PEAK)


def write_log(path: Path, lines: int) -> None:
    """An exploration log of ``lines`` records cycling through every (kind, state, action,
    next state) of the paper's domain, written in 64k-line blocks."""
    d = Domain.default()
    rows = [(k, s, a, f) for k in d.kinds for s in d.start_states for a in d.actions
            for f in d.states]
    block = 1 << 16
    with open(path, "w", encoding="utf-8") as fh:
        for start in range(0, lines, block):
            chunk = []
            for t in range(start, min(lines, start + block)):
                k, s, a, f = rows[t % len(rows)]
                chunk.append(json.dumps({"kind": k, "state": s, "action": a, "next_state": f,
                                         "true_state": f, "completed": True, "reason": None,
                                         "seed": 1000003 * t, "trial": t // len(rows),
                                         "sim_seconds": 1.25, "wall_seconds": 0.5}))
            fh.write("\n".join(chunk) + "\n")


def measure(code: str, *args: str) -> tuple[float, float]:
    """(peak RSS [MB], seconds) of one child process."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          check=True)
    return int(done.stdout.split()[-1]) / 1024, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(allow_abbrev=False)
    parser.add_argument("--quick", action="store_true", help="stop at 1 million lines")
    args = parser.parse_args()
    sizes = [100_000, 1_000_000] + ([] if args.quick else [10_000_000])
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            log = Path(tmp) / "explore.jsonl"
            write_log(log, n)
            mb = log.stat().st_size / 1e6
            rss, sec = measure(_LEARN, "learn", str(log), "-o", str(Path(tmp) / "m.json"))
            line = (f"learn {n:>10,} lines ({mb:7.0f} MB log): peak RSS {rss:6.1f} MB, "
                    f"{sec:6.1f} s ({n / sec / 1e3:.0f}k lines/s)")
            if n == sizes[0]:
                whole, _ = measure(_WHOLE, str(log))
                line += f"; whole-file peer {whole:.1f} MB ({whole / rss:.1f}x)"
            print(line, flush=True)
            log.unlink()


if __name__ == "__main__":
    main()
