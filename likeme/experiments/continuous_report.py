"""``likeme reproduce --continuous N``: the "put it where I put it" experiment, end to end.

Explores the robot with positions and parameters (a learning curve: the same resumable
log grown through ``sizes`` trials per cell, the continuous model learned at each), the
discrete actions too (for the region model), runs N demonstrations per (kind, motion)
(``likeme.experiments.continuous``) and writes ``continuous.json``, ``continuous.md``
``continuous.html`` (the report's section, ``likeme.experiments.continuous_html``)
and two figures: the reliability diagram of the predicted success and the learning curve.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from likeme.base.errors import DataError
from likeme.base.files import make_folder, write_atomic
from likeme.continuous import GOAL_TOLERANCE, ContinuousModel, learn_continuous, parameterised
from likeme.core import learn
from likeme.experiments.calibration_noise import (
    CELL_SDS,
    cell_within,
    noise_floor,
    within_chance,
)
from likeme.experiments.continuous import Trial, run_demos
from likeme.experiments.continuous_html import cells_chance
from likeme.loops.param_trials import explore_continuous
from likeme.loops.trial import PlacingDemonstrator
from likeme.robot.boundary import shown_name

__all__ = ["reproduce_continuous", "summarise", "page", "BINS"]

#: Bins of the reliability diagram over predicted success [count].
BINS = 10


def _cm(x: Sequence[float], q: float) -> float:
    return round(float(np.quantile(np.asarray(x), q)) * 100, 2)


def summarise(trials: list[Trial], *, tolerance: float) -> dict[str, Any]:
    """Per (kind, motion, method) error and success; per (kind, motion) the continuous
    model's predicted vs executed success; the reliability bins, the ECE and its noise
    floor (``likeme.experiments.calibration_noise``: the ECE of a perfectly calibrated
    predictor making these predictions) and the chance that such a predictor has every
    (kind, motion) cell within 2 s.e. (``within_chance``); every demonstration's (kind,
    motion, predicted success, error [m])."""
    rows: list[dict[str, Any]] = []
    cells: list[dict[str, Any]] = []
    cell_predictions: list[np.ndarray] = []
    keys = list(dict.fromkeys((t.kind, t.motion) for t in trials))
    for kind, motion in keys:
        sel = [t for t in trials if (t.kind, t.motion) == (kind, motion)]
        for method in sel[0].error:
            err = [t.error[method] for t in sel]
            rows.append({"kind": kind, "motion": motion, "method": method, "n": len(sel),
                         "median_cm": _cm(err, 0.5), "p90_cm": _cm(err, 0.9),
                         "success": round(float(np.mean(np.array(err) < tolerance)), 3),
                         "help": (round(float(np.mean([t.asked for t in sel])), 3)
                                  if method == "continuous" else None)})
        p = np.array([t.predicted["continuous"] for t in sel])
        hit = np.array([t.error["continuous"] < tolerance for t in sel], dtype=float)
        se, within = cell_within(float(p.mean()), float(hit.mean()), len(sel))
        cell_predictions.append(p)
        cells.append({"kind": kind, "motion": motion, "predicted": round(float(p.mean()), 3),
                      "executed": round(float(hit.mean()), 3), "se": round(se, 3),
                      "within_2se": within})
    p = np.array([t.predicted["continuous"] for t in trials])
    hit = np.array([t.error["continuous"] < tolerance for t in trials], dtype=float)
    edges = np.linspace(0, 1, BINS + 1)
    index = np.clip(np.digitize(p, edges) - 1, 0, BINS - 1)
    bins = [{"low": float(edges[b]), "high": float(edges[b + 1]), "n": int((index == b).sum()),
             "predicted": float(p[index == b].mean()) if (index == b).any() else None,
             "executed": float(hit[index == b].mean()) if (index == b).any() else None}
            for b in range(BINS)]
    ece = sum(int((index == b).sum()) * abs(hit[index == b].mean() - p[index == b].mean())
              for b in range(BINS) if (index == b).any()) / len(p)
    floor = noise_floor(p, np.ones(len(p), dtype=int), measured=float(ece))
    chance = within_chance(cell_predictions)
    return {"rows": rows, "cells": cells, "bins": bins, "ece": round(float(ece), 4),
            "ece_floor": {"mean": round(floor.mean, 4), "upper": round(floor.upper, 4),
                          "p_value": floor.p_value},
            "cells_within_chance": {"every": round(chance.every, 4),
                                    "expected": round(chance.expected, 2)},
            "predictions": [[t.kind, t.motion, round(t.predicted["continuous"], 6),
                             round(t.error["continuous"], 6)] for t in trials]}


def _beats(rows: list[dict[str, Any]]) -> dict[str, bool]:
    out = {}
    for r in rows:
        if r["method"] != "continuous":
            continue
        others = [o["median_cm"] for o in rows if (o["kind"], o["motion"]) ==
                  (r["kind"], r["motion"]) and o["method"] != "continuous"]
        out[f"{r['kind']}/{r['motion']}"] = all(r["median_cm"] < o for o in others)
    return out


def reproduce_continuous(*, out: str | Path, robot: PlacingDemonstrator, demos: int,
                         trials: int = 24,
                         sizes: Sequence[int] = (), seed: int = 0, tau: float = 0.5,
                         tolerance: float = GOAL_TOLERANCE,
                         kinds: Sequence[str] | None = None,
                         factory: Any = None) -> dict[str, Any]:
    """Run the experiment on ``robot`` (a ParameterisedRobot that is also a
    Demonstrator with ``demonstrate_at`` and has the ``position`` hook) into ``out``;
    ``factory`` makes more of it for the discrete exploration's workers (None: the robot's
    own class on its domain)."""
    out = make_folder(out)
    spec = robot.domain
    from likeme.loops.explore import ExploreSettings, explore
    if factory is None:
        factory = functools.partial(cast(Any, type(robot)), domain=spec)  # the same class
    discrete = [a for a in spec.domain.actions if a not in parameterised(spec)]
    explore(factory, settings=ExploreSettings(
        log=out / "discrete.jsonl", actions=discrete, trials=max(1, trials // 4), seed=seed,
        kinds=kinds), domain=spec)
    counts = learn(out / "discrete.jsonl", domain=spec.domain)
    log = out / "explore.jsonl"
    curve = []
    for size in sorted(set(sizes) - {trials}):
        explore_continuous(robot, log=log, trials=size, seed=seed, kinds=kinds)
        model = _learned(log, spec)
        part = run_demos(robot, model=model, counts=counts, demos=max(1, demos // 2),
                         seed=seed + 1, tau=tau, tolerance=tolerance, kinds=kinds,
                         methods=("continuous",))
        curve.append({"trials": size, "median_cm": _cm([t.error["continuous"] for t in part],
                                                       0.5)})
    explore_continuous(robot, log=log, trials=trials, seed=seed, kinds=kinds)
    model = _learned(log, spec)
    result = run_demos(robot, model=model, counts=counts, demos=demos, seed=seed + 1,
                       tau=tau, tolerance=tolerance, kinds=kinds)
    if sizes:
        curve.append({"trials": trials, "median_cm": _cm([t.error["continuous"]
                                                          for t in result], 0.5)})
    summary = summarise(result, tolerance=tolerance)
    summary.update(learning_curve=curve, beats_both=_beats(summary["rows"]), demos=demos,
                   trials=trials, tolerance=tolerance, tau=tau, seed=seed,
                   robot=shown_name(robot))
    write_atomic(out / "continuous.json", json.dumps(summary, indent=1) + "\n")
    write_atomic(out / "continuous.md", markdown(summary))
    _figures(summary, out)
    write_atomic(out / "continuous.html", page(summary))
    return summary


def page(s: dict[str, Any]) -> str:
    """``continuous.html``: the report's section as a page of its own."""
    from likeme.experiments.continuous_html import continuous_html
    return ("<!doctype html><meta charset=utf-8><title>likeme: put it where I put it"
            f"</title>\n{continuous_html(s)}\n")


def _learned(log: Path, spec: Any) -> ContinuousModel:
    model = learn_continuous(log, spec)
    if model is None:
        raise DataError(f"{log}: no trials with positions to learn from")
    return model


def markdown(s: dict[str, Any]) -> str:
    """The report section: the tables of the experiment."""
    lines = [f"## Put it where I put it ({s['robot']}, {s['demos']} demonstrations per "
             f"kind and motion, {s['trials']} exploration trials per cell, tolerance "
             f"{s['tolerance'] * 100:g} cm)", "",
             "| kind | motion | method | median error [cm] | 90th pct [cm] | success | "
             "help |", "|---|---|---|---:|---:|---:|---:|"]
    for r in s["rows"]:
        help_ = "" if r["help"] is None else f"{r['help']:.2f}"
        lines.append(f"| {r['kind']} | {r['motion']} | {r['method']} | {r['median_cm']:.2f} "
                     f"| {r['p90_cm']:.2f} | {r['success']:.2f} | {help_} |")
    lines += ["", "| kind | motion | predicted success | executed | s.e. | within 2 s.e. |",
              "|---|---|---:|---:|---:|---|"]
    for c in s["cells"]:
        lines.append(f"| {c['kind']} | {c['motion']} | {c['predicted']:.3f} | "
                     f"{c['executed']:.3f} | {c['se']:.3f} | {c['within_2se']} |")
    lines += ["", f"Within 2 s.e. in {sum(c['within_2se'] for c in s['cells'])} of "
              f"{len(s['cells'])} cells{cells_chance(s)}."]
    f = s["ece_floor"]
    lines += ["", f"ECE of the predicted success: {s['ece']:.4f} (a perfectly calibrated "
              f"predictor's, these predictions drawn 2000 times: mean {f['mean']:.4f}, 95 % "
              f"{f['upper']:.4f}; share at least as large {f['p_value']:.3f})", ""]
    if s["learning_curve"]:
        lines += ["| exploration trials per cell | median error [cm] |", "|---:|---:|"]
        lines += [f"| {c['trials']} | {c['median_cm']:.2f} |" for c in s["learning_curve"]]
    return "\n".join(lines) + "\n"


def _figures(s: dict[str, Any], out: Path) -> None:
    from matplotlib.figure import Figure

    from likeme.experiments.figures import save_figure
    fig = Figure(figsize=(4, 4))
    ax = fig.subplots()
    full = [b for b in s["bins"] if b["n"]]
    pred = np.array([b["predicted"] for b in full])
    done = np.array([b["executed"] for b in full])
    band = CELL_SDS * np.array([cell_within(b["predicted"], b["executed"], b["n"])[0]
                                for b in full])
    ax.plot([0, 1], [0, 1], color="grey", lw=1, label="perfectly calibrated")
    ax.errorbar(pred, done, yerr=band, fmt="o", capsize=3,
                label=f"executed, ± {CELL_SDS:g} s.e. at the prediction\n(beside: demonstrations)")
    for x, y, b in zip(pred, done, full, strict=True):
        ax.annotate(str(b["n"]), (x, y), textcoords="offset points", xytext=(5, -10),
                    fontsize=7)
    ax.set(xlabel="predicted success", ylabel="executed success",
           title=f"reliability (ECE {s['ece']:.3f})", xlim=(0, 1), ylim=(0, 1.05))
    ax.legend(fontsize=7, loc="lower right")
    save_figure(fig, out / "continuous_reliability.png")
    if s["learning_curve"]:
        fig = Figure(figsize=(4, 3))
        ax = fig.subplots()
        c = s["learning_curve"]
        ax.plot([x["trials"] for x in c], [x["median_cm"] for x in c], "o-")
        ax.set(xlabel="exploration trials per cell", ylabel="median error [cm]",
               xscale="log")
        save_figure(fig, out / "continuous_learning.png")
