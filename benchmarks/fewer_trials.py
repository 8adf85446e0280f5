"""Fewer trials: a new kind next to known ones (shared prior vs learned alone), exploring
for a teacher's favourite goals (teacher-directed vs directed vs uniform), and the whole
table (trials needed to reach uniform-360's decision accuracy), on the bank of simulator
trials of the exploration study (benchmarks/exploration.py), replayed.

    nice -n 10 .venv/bin/python benchmarks/fewer_trials.py --seeds 40 --first-seed 2000

The bank: one or more exploration logs (--bank), each row's first --bank-per-row trials
(explore them with `likeme explore --trials N --seed 1000`; the logs are cached under
benchmarks/cache/). Prints the tables, the targets as measured (paired, seed by seed) and
the calibration of the new kind's model on its held-out bank trials; writes the figure.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from likeme.core import Domain
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.learning.shared_prior import SHARED
from likeme.core.learning.tilted_prior import SHARED_TILT
from likeme.experiments.exploration import bank_from_records, replay_order
from likeme.experiments.fewer_trials import (
    new_kind_panel,
    panel_figure,
    table_panel,
    table_table,
    teacher_panel,
    teacher_table,
    transfer_table,
)
from likeme.experiments.holdout import _holdout_seed
from likeme.experiments.teacher_study import teacher_study
from likeme.experiments.transfer import (
    NEW_KIND_PER_ROW,
    _planner,
    directed_new_kind,
    transfer_counts,
    transfer_study,
)
from likeme.experiments.whole_table import UNIFORM, whole_table
from likeme.loops.explore.log import read_log
from likeme.spec import load_domain
from likeme.spec.similarity import kind_similarity

HERE = Path(__file__).resolve().parent
CACHE = HERE / "cache"
DEFAULT_BANK = [CACHE / name for name in ("exploration-bank.jsonl", "bank-lemon-left.jsonl",
                                          "bank-lemon-right.jsonl", "bank-chicken.jsonl",
                                          "bank-chicken-right.jsonl")]
PAPER_PER_ROW = 10  # the paper's trials per (kind, state, action)
NEW_KIND_TARGET = 3  # the issue's: a new kind with at most this many trials per row
TABLE_TARGET = 120  # the issue's: uniform-360's accuracy with at most this many trials
ECE_TARGET = 0.05
#: The whole table's extra directed curve: the default planner one trial a round (chosen on
#: dev seeds 0..39: (label, belief, decisions' prior, batch)).
TABLE_EXTRA = (("directed, aimed belief, prior 0, one trial a round", AIMED, 0.0, 1),
               ("directed, aimed belief, prior aimed, one trial a round", AIMED, AIMED, 1))


def load_bank(paths: list[Path], per_row: int):
    records, seen = [], set()
    for path in paths:
        if not path.exists():
            continue
        for r in read_log(path).records:
            key = (r["kind"], r["state"], r["action"], int(r["trial"]))
            if key not in seen and key[3] < per_row:
                seen.add(key)
                records.append(r)
    return bank_from_records(records, Domain.default())


def _new_kind(bank, seeds, others: int | None, alike: bool, tilt: bool):
    # the bank's kinds are the paper's: their likeness from the paper's domain file
    similarity = kind_similarity(load_domain(None)) if alike else None
    r = transfer_study(bank, per_row=NEW_KIND_PER_ROW, seeds=seeds, others=others,
                       similarity=similarity, tilt=tilt)
    print(f"\n(a) a new kind, the others at {others} trials per row "
          f"(kinds left out in turn: {', '.join(r.kinds)}):\n")
    print(transfer_table(r))
    goal = r.mean("alone")[r.per_row.index(PAPER_PER_ROW)]
    names = [n for n in ("shared", "shared, directed", "shared-alike", "shared-alike, directed",
                         "shared-tilt", "shared-tilt, directed") if n in r.accuracy]
    for name in names:
        reach = [n for n, a in zip(r.per_row, r.mean(name), strict=True) if a >= goal]
        diff, se = r.paired((name, NEW_KIND_TARGET), ("alone", PAPER_PER_ROW))
        met = bool(reach) and reach[0] <= NEW_KIND_TARGET
        print(f"target: alone at {PAPER_PER_ROW} per row decides {goal:.3f} right; {name} "
              f"first reaches it at {reach[0] if reach else None} per row; at "
              f"{NEW_KIND_TARGET} - alone at {PAPER_PER_ROW} = {diff:+.3f} +- {se:.3f} "
              f"(paired): {'MET' if met else 'NOT MET'}")
    ten, at = r.per_row.index(PAPER_PER_ROW), r.per_row.index(NEW_KIND_TARGET)
    for name in names:
        per_kind = " / ".join(f"{kind} {r.accuracy[name][i, :, at].mean():.3f} vs "
                              f"{r.accuracy['alone'][i, :, ten].mean():.3f}"
                              for i, kind in enumerate(r.kinds))
        print(f"per kind left out, {name} at {NEW_KIND_TARGET} vs alone at {PAPER_PER_ROW}: "
              f"{per_kind}")
    return r


def _calibration(bank, seeds, others: int | None, tilt: bool = False) -> None:
    """The new kind's models at NEW_KIND_TARGET per row (uniform and directed by the shared
    belief) and alone at PAPER_PER_ROW, on their rows' held-out bank trials."""
    from likeme.experiments.calibration import binned

    print(f"\ncalibration of the new kind at {NEW_KIND_TARGET} per row (others at {others}), "
          "held-out bank trials:")
    d = bank.domain
    kinds = sorted({k for k, _, _ in bank.outcomes})
    planners = {(k, b): _planner(bank, k, 0.5, belief=b)
                for k in kinds for b in ((SHARED, SHARED_TILT) if tilt else (SHARED,))}
    runs = [("shared", SHARED, NEW_KIND_TARGET, False),
            ("shared, directed", SHARED, NEW_KIND_TARGET, True),
            ("alone, prior 0", 0.0, NEW_KIND_TARGET, False),
            ("alone, prior 0, 10 per row", 0.0, PAPER_PER_ROW, False)]
    if tilt:
        runs[2:2] = [("shared-tilt", SHARED_TILT, NEW_KIND_TARGET, False),
                     ("shared-tilt, directed", SHARED_TILT, NEW_KIND_TARGET, True)]
    for label, prior, n, directed in runs:
        rows_all, cells_all = [], []
        for k in kinds:
            for seed in seeds:
                order = replay_order(bank, seed)
                counts = transfer_counts(bank, order, new=k, n=0 if directed else n,
                                         others=others)
                if directed:
                    planner = planners[k, prior]
                    counts = directed_new_kind(bank, order, planner, start=counts,
                                               budget=n * int(planner.rows.sum()))
                rows, cells = [], []
                _holdout_seed(bank, order, counts, 0.5, rows, cells, seed, prior)
                rows_all += rows  # every kind's runs: the whole model's calibration
                cells_all += [c for c in cells if c["kind"] == d.kinds[k]]
        p, x, m = (np.array(v, float) for v in zip(*rows_all, strict=True))
        ece = binned(p, x, m).ece
        within = np.mean([abs(c["executed"] - c["predicted"]) <= 2 * c["se"]
                          for c in cells_all])
        print(f"  {label}: ECE {ece:.3f} ({'<=' if ece <= ECE_TARGET else '>'} "
              f"{ECE_TARGET}); the new kind's goal-based cells within 2 s.e.: {within:.0%}")


def _teacher(bank, seeds):
    r = teacher_study(bank, seeds=seeds)
    print(f"\n(b) a teacher's favourite goals ({r.per_demo} trials per demonstration):\n")
    print(teacher_table(r))
    return r


def _table(bank, seeds, per_row):
    c = whole_table(bank, seeds=seeds, directed=per_row, extra=TABLE_EXTRA,
                    also=(TABLE_TARGET,))
    print("\n(c) the whole table:\n")
    print(table_table(c))
    goal = c.mean(UNIFORM)[-1]
    paper = int(c.budgets[UNIFORM][-1])
    for label in list(c.accuracy)[1:]:
        reach = [int(b) for b, a in zip(c.budgets[label], c.mean(label), strict=True)
                 if a >= goal]
        at = TABLE_TARGET if TABLE_TARGET in c.budgets[label] else int(c.budgets[label][-1])
        diff, se = c.paired((label, at), (UNIFORM, paper))
        print(f"{label}: first reaches uniform-{paper}'s {goal:.3f} at "
              f"{reach[0] if reach else None} trials; at {at} - uniform at {paper} = "
              f"{diff:+.3f} +- {se:.3f} (paired): "
              f"{'MET' if reach and reach[0] <= TABLE_TARGET else 'NOT MET'} "
              f"(target <= {TABLE_TARGET})")
    return c


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    p.add_argument("--bank", type=Path, nargs="+", default=DEFAULT_BANK)
    p.add_argument("--bank-per-row", type=int, default=40)
    p.add_argument("--seeds", type=int, default=40)
    p.add_argument("--first-seed", type=int, default=2000,
                   help="seeds FIRST .. FIRST + SEEDS - 1 (choices were tuned on 0..39)")
    p.add_argument("--others", default=str(PAPER_PER_ROW),
                   help="trials per row of the kinds already known (default 10; 'all': the "
                        "whole bank)")
    p.add_argument("--figures", type=Path, default=HERE / "out",
                   help="folder of the figures (fewer-trials-{new-kind,teacher,table}.png)")
    p.add_argument("--alike", action="store_true",
                   help="(a) also with the kinds weighted by likeness (--prior shared-alike)")
    p.add_argument("--tilt", action="store_true",
                   help="(a) also with each kind's tilt per motion (--prior shared-tilt)")
    p.add_argument("--table-per-row", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6],
                   help="the whole table's directed budgets, in trials per row")
    p.add_argument("--only", choices=("new-kind", "teacher", "table", "calibration"),
                   default=None, help="one study (calibration: the new kind's alone)")
    args = p.parse_args()
    bank = load_bank(args.bank, args.bank_per_row)
    args.others = None if args.others == "all" else int(args.others)
    print(f"bank: {int(bank.counts.sum())} trials, {int(bank.rows.sum())} rows, "
          f"{bank.per_row} per row")
    seeds = tuple(range(args.first_seed, args.first_seed + args.seeds))
    start = time.perf_counter()
    parts = {"new-kind": (lambda: _new_kind(bank, seeds, args.others, args.alike, args.tilt),
                          new_kind_panel),
             "teacher": (lambda: _teacher(bank, seeds), teacher_panel),
             "table": (lambda: _table(bank, seeds, args.table_per_row), table_panel)}
    if args.only == "calibration":
        _calibration(bank, seeds, args.others, args.tilt)
    for name, (run, panel) in parts.items():
        if args.only not in (None, name):
            continue
        result = run()
        path = panel_figure(panel, result, args.figures / f"fewer-trials-{name}.png")
        print(f"wrote {path}")
        if name == "new-kind":
            _calibration(bank, seeds, args.others, args.tilt)
    print(f"\n{len(seeds)} seeds ({seeds[0]}..{seeds[-1]}), {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
