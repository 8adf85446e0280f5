"""Fewer trials, shown: the new-kind study (likeme.experiments.transfer), the teacher study
(likeme.experiments.teacher_study) and the whole table (likeme.experiments.whole_table)
as learning curves (one panel each, or the three side by side), Markdown tables and a
report section."""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from likeme.core import Domain
from likeme.experiments.exploration import bank_from_records
from likeme.experiments.teacher_study import TeacherResult, teacher_study
from likeme.experiments.transfer import TransferResult, transfer_study
from likeme.experiments.whole_table import UNIFORM, Curves, whole_table

__all__ = ["new_kind_panel", "teacher_panel", "table_panel", "panel_figure",
           "fewer_trials_figure", "transfer_table", "teacher_table", "table_table",
           "fewer_trials_study"]

_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd")
_NEW_KIND_LABELS = {"shared": "shared prior, uniform trials", "alone": "learned alone (prior 0)",
                    "shared, directed": "shared prior, directed trials (shared belief)",
                    "shared-alike, directed": "kinds weighted by likeness, directed trials",
                    "shared-tilt, directed": "tilted per kind and motion, directed trials"}


def _curve(ax: Any, x: np.ndarray, mean: np.ndarray, sem: np.ndarray, label: str,
           colour: str) -> None:
    ax.plot(x, mean, "o-", color=colour, label=label, ms=4)
    ax.fill_between(x, mean - sem, mean + sem, color=colour, alpha=0.15)


def new_kind_panel(ax: Any, r: TransferResult) -> None:
    """The new kind's decision accuracy against its trials per row, per strategy."""
    order = [n for n in ("alone", "shared", "shared, directed", "shared-alike, directed",
                         "shared-tilt, directed") if n in r.accuracy]
    for colour, name in zip(_COLOURS, order, strict=False):
        _curve(ax, np.array(r.per_row), r.mean(name), r.sem(name),
               _NEW_KIND_LABELS.get(name, name), colour)
    if 10 in r.per_row:
        ax.axhline(r.mean("alone")[r.per_row.index(10)], color="grey", ls=":", lw=1,
                   label="alone at 10 per row")
    ax.set(xlabel="trials per row of the new kind", ylabel="new kind's decision accuracy",
           title=f"a new kind, the others at {'all' if r.others is None else r.others} per row")


def teacher_panel(ax: Any, r: TeacherResult) -> None:
    """Accuracy on the teacher's next demonstration against trials in all."""
    for colour, name in zip(_COLOURS[1:] + _COLOURS[:1], ("teacher-directed", "directed",
                                                            "uniform"), strict=False):
        _curve(ax, r.budgets, r.mean(name), r.sem(name), name, colour)
    ax.set(xlabel="exploration trials in all", ylabel="accuracy on the teacher's next demo",
           title=f"a teacher's few favourite goals ({r.per_demo} trials a demonstration)")


def table_panel(ax: Any, c: Curves) -> None:
    """The whole table's accuracy against trials in all, uniform-360's level dotted."""
    for colour, label in zip(_COLOURS, c.accuracy, strict=False):
        _curve(ax, c.budgets[label], c.mean(label), c.sem(label), label, colour)
    ax.axhline(c.mean(UNIFORM)[-1], color="grey", ls=":", lw=1,
               label=f"uniform at {int(c.budgets[UNIFORM][-1])}")
    ax.set(xlabel="exploration trials in all", ylabel="decision accuracy (every decision)",
           title="the whole table")


def _finish(fig: Any, axes: Sequence[Any], seeds: Sequence[int], path: str | Path) -> Path:
    from likeme.experiments.figures import save_figure

    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"seeds {seeds[0]}..{seeds[-1]} (mean ± s.e.)", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, Path(path))


def panel_figure(panel: Any, result: Any, path: str | Path) -> Path:
    """One panel (``new_kind_panel``, ...) of ``result`` as its own PNG."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 4.2))
    ax = fig.subplots()
    panel(ax, result)
    return _finish(fig, [ax], result.seeds, path)


def fewer_trials_figure(transfer: TransferResult, teacher: TeacherResult, table: Curves,
                        path: str | Path) -> Path:
    """The three panels side by side."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(16, 4.4))
    axes = fig.subplots(1, 3)
    panels: tuple[Any, ...] = (new_kind_panel, teacher_panel, table_panel)
    for ax, panel, result in zip(axes, panels, (transfer, teacher, table), strict=True):
        panel(ax, result)
    return _finish(fig, axes, transfer.seeds, path)


def _cell(mean: float, se: float, signed: bool = False) -> str:
    return f"{mean:+.3f} ± {se:.3f}" if signed else f"{mean:.3f} ± {se:.3f}"


def transfer_table(r: TransferResult) -> str:
    names = list(r.accuracy)
    ten = 10 in r.per_row
    lines = ["| new kind's trials per row | " + " | ".join(names) + " | shared − alone"
             + (" | shared, directed − alone at 10" if ten else "") + " | mean λ |",
             "|---:|" + "---:|" * (len(names) + 2 + ten)]
    for j, n in enumerate(r.per_row):
        cells = [_cell(r.mean(name)[j], r.sem(name)[j]) for name in names]
        cells.append(_cell(*r.paired(("shared", n), ("alone", n)), signed=True))
        if ten:
            cells.append(_cell(*r.paired(("shared, directed", n), ("alone", 10)), signed=True))
        cells.append(f"{np.nanmean(r.strength[:, :, j]):.3g}")
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def teacher_table(r: TeacherResult) -> str:
    names = list(r.accuracy)
    lines = ["| trials | " + " | ".join(names) + " | teacher-directed − directed "
             "| teacher-directed − uniform |", "|---:|" + "---:|" * (len(names) + 2)]
    for j, b in enumerate(r.budgets):
        cells = [_cell(r.mean(name)[j], r.sem(name)[j]) for name in names]
        cells += [_cell(*r.paired("teacher-directed", other, j), signed=True)
                  for other in ("directed", "uniform")]
        lines.append(f"| {int(b)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def table_table(c: Curves) -> str:
    labels = list(c.accuracy)
    every = sorted({int(b) for bs in c.budgets.values() for b in bs})
    lines = ["| trials | " + " | ".join(labels) + " |", "|---:|" + "---:|" * len(labels)]
    for b in every:
        cells = []
        for label in labels:
            here = list(c.budgets[label])
            j = here.index(b) if b in here else None
            cells.append("" if j is None else _cell(c.mean(label)[j], c.sem(label)[j]))
        lines.append(f"| {b} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def fewer_trials_study(out: Path, records: Sequence[dict[str, Any]], domain: Domain, *,
                       seeds: int, tau: float) -> tuple[Path, Path, str]:
    """All three studies on a bank's records (seeds 0 .. seeds - 1); write
    ``fewer-trials.png`` and ``fewer-trials.md`` into ``out``; return their paths and the
    report's HTML section."""
    from likeme.base.files import write_atomic

    bank = bank_from_records(records, domain)
    seed_list = tuple(range(seeds))
    ks = [n for n in (0, 1, 2, 3, 5, 10) if n <= bank.per_row]
    others = min(10, bank.per_row)
    transfer = transfer_study(bank, per_row=ks, seeds=seed_list, others=others, tau=tau)
    per_row = [n for n in (1, 2, 3, 4, 5, 6, 8, 10) if n <= bank.per_row] or [bank.per_row]
    teach = teacher_study(bank, per_row=per_row, seeds=seed_list, tau=tau)
    table = whole_table(bank, seeds=seed_list, tau=tau, uniform=per_row,
                        directed=[n for n in per_row if n <= 6])
    figure = fewer_trials_figure(transfer, teach, table, Path(out) / "fewer-trials.png")
    text = (f"## A new kind (the others at {others} trials per row)\n\n"
            f"{transfer_table(transfer)}\n## A teacher's favourite goals\n\n"
            f"{teacher_table(teach)}\n## The whole table\n\n{table_table(table)}")
    md = write_atomic(Path(out) / "fewer-trials.md",
                      f"# Fewer trials ({seeds} seeds, bank of {bank.per_row} trials per "
                      f"row)\n\n{text}")
    section = ("<h2>Fewer trials: a shared prior across kinds, exploring for the teacher"
               "</h2><img src=fewer-trials.png><p>Replays of the same bank: a kind left "
               "out and learned next to the others (shared prior) or alone; a teacher's "
               "few favourite goals; the whole table with the shared belief.</p>"
               f"<pre>{html.escape(text)}</pre>")
    return figure, md, section
