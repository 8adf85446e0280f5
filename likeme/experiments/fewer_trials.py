"""Fewer trials, shown: the new-kind study (likeme.experiments.transfer), the teacher study
(likeme.experiments.teacher_study) and the whole table (likeme.experiments.exploration
with the shared belief) as learning curves, Markdown tables and a report section."""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from likeme.core import Domain
from likeme.experiments.exploration import StudyResult, bank_from_records, study
from likeme.experiments.teacher_study import TeacherResult, teacher_study
from likeme.experiments.transfer import TransferResult, transfer_study

__all__ = ["fewer_trials_figure", "transfer_table", "teacher_table", "table_table",
           "fewer_trials_study"]

_COLOURS = {"shared": "#d62728", "alone": "#1f77b4", "shared, directed": "#2ca02c", "teacher-directed": "#d62728",
            "directed": "#ff7f0e", "uniform": "#1f77b4"}


def _curve(ax: Any, x: np.ndarray, mean: np.ndarray, sem: np.ndarray, label: str,
           colour: str, style: str = "o-") -> None:
    ax.plot(x, mean, style, color=colour, label=label, ms=4)
    ax.fill_between(x, mean - sem, mean + sem, color=colour, alpha=0.15)


def fewer_trials_figure(transfer: TransferResult, teacher: TeacherResult,
                        table: dict[str, StudyResult], path: str | Path) -> Path:
    """Three panels: the new kind's accuracy against its trials per row; the teacher's
    next-demonstration accuracy against trials; the whole table's against trials."""
    from matplotlib.figure import Figure

    from likeme.experiments.figures import save_figure

    fig = Figure(figsize=(15, 4.2))
    axes = fig.subplots(1, 3)
    x = np.array(transfer.per_row)
    for name in transfer.accuracy:
        label = {"shared": "shared prior, uniform", "alone": "learned alone (prior 0)"}
        _curve(axes[0], x, transfer.mean(name), transfer.sem(name), label.get(name, name),
               _COLOURS[name])
    axes[0].set(xlabel="trials per row of the new kind", ylabel="new kind's decision accuracy",
                title=f"a new kind, the others at "
                      f"{'all' if transfer.others is None else transfer.others} per row")
    for name in teacher.accuracy:
        _curve(axes[1], teacher.budgets, teacher.mean(name), teacher.sem(name), name,
               _COLOURS[name])
    axes[1].set(xlabel="exploration trials in all",
                ylabel="accuracy on the teacher's next demonstration",
                title=f"a teacher's few favourite goals ({teacher.per_demo} trials a demo)")
    styles = ("o-", "^-", "s--", "v--")
    for (label, result), style in zip(table.items(), styles, strict=False):
        _curve(axes[2], result.budgets, result.mean("accuracy", label.split(" | ")[1]),
               result.sem("accuracy", label.split(" | ")[1]), label.split(" | ")[0],
               ("#1f77b4", "#ff7f0e", "#d62728", "#7f7f7f")[styles.index(style)], style)
    axes[2].set(xlabel="exploration trials in all", ylabel="decision accuracy (all 12)",
                title="the whole table")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    seeds = transfer.seeds
    fig.suptitle(f"fewer trials: seeds {seeds[0]}..{seeds[-1]} (mean ± s.e.)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, Path(path))


def transfer_table(r: TransferResult) -> str:
    names = list(r.accuracy)
    lines = ["| new kind's trials per row | " + " | ".join(names)
             + " | shared − alone (paired) | shared, directed − alone at 10 | shared λ |",
             "|---:|" + "---:|" * (len(names) + 3)]
    for j, n in enumerate(r.per_row):
        cells = [f"{r.mean(name)[j]:.3f} ± {r.sem(name)[j]:.3f}" for name in names]
        diff, se = r.paired(("shared", n), ("alone", n))
        ten = (f"{r.paired(('shared, directed', n), ('alone', 10))[0]:+.3f} ± "
               f"{r.paired(('shared, directed', n), ('alone', 10))[1]:.3f}"
               if 10 in r.per_row and "shared, directed" in r.accuracy else "")
        lam = np.nanmean(r.strength[:, :, j])
        lines.append(f"| {n} | " + " | ".join(cells) + f" | {diff:+.3f} ± {se:.3f} | {ten} | "
                     f"{lam:.3g} |")
    return "\n".join(lines) + "\n"


def teacher_table(r: TeacherResult) -> str:
    names = list(r.accuracy)
    lines = ["| trials | " + " | ".join(names) + " | teacher-directed − directed |",
             "|---:|" + "---:|" * (len(names) + 1)]
    for j, b in enumerate(r.budgets):
        cells = [f"{r.mean(name)[j]:.3f} ± {r.sem(name)[j]:.3f}" for name in names]
        diff, se = r.paired("teacher-directed", "directed", j)
        lines.append(f"| {int(b)} | " + " | ".join(cells) + f" | {diff:+.3f} ± {se:.3f} |")
    return "\n".join(lines) + "\n"


def table_table(table: dict[str, StudyResult]) -> str:
    labels = list(table)
    first = table[labels[0]]
    lines = ["| trials | " + " | ".join(label.split(" | ")[0] for label in labels) + " |",
             "|---:|" + "---:|" * len(labels)]
    for j, b in enumerate(first.budgets):
        cells = []
        for label in labels:
            name = label.split(" | ")[1]
            r = table[label]
            cells.append(f"{r.mean('accuracy', name)[j]:.3f} ± {r.sem('accuracy', name)[j]:.3f}")
        lines.append(f"| {int(b)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def whole_table(bank: Any, *, seeds: Sequence[int], tau: float,
                per_row: Sequence[int]) -> dict[str, StudyResult]:
    """The whole table's curves: label "what | strategy of its StudyResult"."""
    today = study(bank, per_row=per_row, seeds=seeds, tau=tau, prior=0.0)
    shared = study(bank, per_row=per_row, seeds=seeds, tau=tau, prior="shared",
                   belief="shared")
    return {"uniform, prior 0 (paper) | uniform": today,
            "directed, aimed belief, prior 0 (today's default) | directed": today,
            "directed, shared belief, prior shared | directed": shared,
            "uniform, prior shared | uniform": shared}


def fewer_trials_study(out: Path, records: Sequence[dict[str, Any]], domain: Domain, *,
                       seeds: int, tau: float) -> tuple[Path, Path, str]:
    """All three studies on a bank's records (seeds 0 .. seeds - 1); write
    ``fewer-trials.png`` and ``fewer-trials.md`` into ``out``; return their paths and the
    report's HTML section."""
    from likeme.core.files import write_atomic

    bank = bank_from_records(records, domain)
    seed_list = tuple(range(seeds))
    ks = [n for n in (0, 1, 2, 3, 5, 10) if n <= bank.per_row]
    others = min(10, bank.per_row)
    transfer = transfer_study(bank, per_row=ks, seeds=seed_list, others=others, tau=tau)
    per_row = [n for n in (1, 2, 3, 4, 5, 6, 8, 10) if n <= bank.per_row] or [bank.per_row]
    teach = teacher_study(bank, per_row=per_row, seeds=seed_list, tau=tau)
    table = whole_table(bank, seeds=seed_list, tau=tau, per_row=per_row)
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
