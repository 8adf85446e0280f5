"""``likeme show MODEL``: the learned transition probabilities per kind, as tables."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from likeme.core import load_model

__all__ = ["HELP", "add_arguments", "run", "table", "model_tables"]

HELP = "show a model's learned transition probabilities P(final | initial, action) per kind"


def table(header: Sequence[str], rows: Sequence[Sequence[Any]], *, indent: str = "") -> str:
    """A plain-text table: text columns left-aligned, number columns right-aligned, floats
    with 4 decimals."""
    def cell(v: Any) -> str:
        return f"{v:.4f}" if isinstance(v, float) else str(v)

    cells = [[cell(v) for v in r] for r in rows]
    numeric = [bool(rows) and all(isinstance(r[j], int | float) or r[j] == "-" for r in rows)
               for j in range(len(header))]
    widths = [max([len(str(h))] + [len(r[j]) for r in cells]) for j, h in enumerate(header)]

    def line(values: Sequence[str]) -> str:
        parts = [v.rjust(widths[j]) if numeric[j] else v.ljust(widths[j])
                 for j, v in enumerate(values)]
        return indent + "  ".join(parts).rstrip()

    return "\n".join([line([str(h) for h in header]), *(line(r) for r in cells)])


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="model file written by `likeme learn`")


def model_tables(model: Any, *, explored_starts_only: bool = False) -> list[str]:
    """P(final | initial, action) as one table per kind (rows: initial state, action).
    ``explored_starts_only`` leaves out the initial states never tried on that kind
    (e.g. off the table, after an exploration from the table states)."""
    d, tm = model.domain, model.transitions
    out = []
    for k, kind in enumerate(d.kinds):
        rows = []
        for i, state in enumerate(d.states):
            if explored_starts_only and not tm.explored_[k, i].any():
                continue
            for a, action in enumerate(d.actions):
                n = int(tm.counts_[k, i, a].sum())
                probs = [float(p) for p in tm.probs_[k, i, a]]
                if not tm.explored_[k, i, a]:
                    note = "unexplored" if model.prior == 0 else "unexplored (prior only)"
                    rows.append([state, action, n, *(["-"] * len(d.states) if model.prior == 0
                                                      else probs), note])
                else:
                    rows.append([state, action, n, *probs, ""])
        if rows:
            out.append(f"{kind}\n" + table(["initial", "action", "trials", *d.states, ""], rows,
                                            indent="  "))
    return out


def run(args: argparse.Namespace) -> int:
    model = load_model(args.model)
    prior = model.prior if isinstance(model.prior, str) else f"{model.prior:g}"
    print(f"{args.model}: {int(model.counts.sum())} trials, prior {prior}; "
          "rows: P(final state | initial state, action)")
    for block in model_tables(model):
        print()
        print(block)
    return 0
