"""Table I, predicted (the model's probabilities: the paper's method) and executed
(every approach run on the robot), written as ``table1.json`` and ``table1.md``.

JSON shape: ``{"tau", "trials", "executions", "predicted": {kind: {motion:
{"trajectory", "goal_based", "interactive"}}}, "executed": {...same...}}``, the motions
the domain's. The Markdown names the robot it ran on, and sets the paper's printed
numbers beside each cell only on the domain the paper measured (``paper_table``).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.files import write_atomic
from likeme.core import Model, evaluate
from likeme.experiments.provenance import RanOn

__all__ = ["APPROACHES", "predicted_table", "exploration_trials", "write_table1",
           "table_markdown"]

APPROACHES = ("trajectory", "goal_based", "interactive")
_TITLES = {"trajectory": "Trajectory", "goal_based": "Goal-Based",
           "interactive": "Interactive Goal-Based"}

Table = Mapping[str, Mapping[str, Mapping[str, float]]]


def predicted_table(model: Model, *, tau: float = 0.5, kinds: Sequence[str] | None = None,
                    confidence: float | None = None) -> dict[str, Any]:
    """``likeme.evaluate`` restricted to ``kinds`` (default all)."""
    rates = evaluate(model, tau=tau, confidence=confidence)
    kinds = tuple(model.domain.kinds if kinds is None else kinds)
    return {k: rates[k] for k in kinds}


def exploration_trials(model: Model) -> int | float:
    """Trials per explored (kind, state, action): an int when all are equal, else the mean."""
    n = model.transitions.counts_.sum(axis=-1)[model.transitions.explored_]
    if n.size == 0:
        return 0
    return int(n[0]) if np.all(n == n[0]) else float(n.mean())


def write_table1(out: str | Path, *, tau: float, trials: int | float, executions: int,
                 predicted: Table, executed: Table | None,
                 ran: RanOn | None = None) -> tuple[Path, Path]:
    """Write ``table1.json`` and ``table1.md`` into ``out``; returns their paths. ran:
    the robot and domain (default: the simulator on the paper's domain)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = {"tau": tau, "trials": trials, "executions": executions,
            "predicted": _plain(predicted), "executed": _plain(executed or {})}
    write_atomic(out / "table1.json", json.dumps(data, indent=1) + "\n")
    write_atomic(out / "table1.md", table_markdown(predicted, executed, tau=tau,
                                                    trials=trials, executions=executions,
                                                    ran=ran))
    return out / "table1.json", out / "table1.md"


def _plain(table: Table) -> dict[str, Any]:
    return {k: {m: {a: round(float(v[a]), 4) for a in APPROACHES} for m, v in rows.items()}
            for k, rows in table.items()}


def _cell(table: Table | None, kind: str, motion: str, approach: str) -> str:
    try:
        return f"{float(table[kind][motion][approach]):.3f}"  # type: ignore[index]
    except (KeyError, TypeError):
        return "–"


def table_markdown(predicted: Table, executed: Table | None, *, tau: float,
                   trials: int | float, executions: int, ran: RanOn | None = None) -> str:
    """Table I as Markdown: each cell ``predicted / executed`` (``/ paper`` on the domain
    the paper measured), a row block per motion in the table's order."""
    ran = RanOn() if ran is None else ran
    paper = ran.paper
    lines = [f"# Table I: success rates of imitation (tau = {tau})", "",
             f"Each cell: **predicted** (the model's probability, the paper's method; "
             f"{trials} exploration trials per state and action) / **executed** (run "
             f"{executions} times per demonstration {ran.where})"
             + ("" if paper is None else f" / **paper** (Table I as printed, from the "
                                         f"{paper.robot} robot)")
             + "." + ("" if ran.is_paper else f" Domain: {ran.domain}."), "",
             "| | " + " | ".join(_TITLES[a] for a in APPROACHES) + " |",
             "|---|" + "---|" * len(APPROACHES)]
    motions = list(dict.fromkeys(m for rows in predicted.values() for m in rows))
    for motion in motions:
        title = (paper.titles[motion] if paper is not None
                 else f"{motion.capitalize()} Demonstration")
        lines.append(f"| **{title}** |" + " |" * len(APPROACHES))
        for kind in predicted:
            cells = [" / ".join((_cell(predicted, kind, motion, a),
                                 _cell(executed, kind, motion, a),
                                 *(() if paper is None else
                                   (_cell(paper.rates, kind, motion, a),))))
                     for a in APPROACHES]
            lines.append(f"| {kind.capitalize()} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
