"""``report.html``: the figures, Table I predicted / executed / paper side by side, the
demonstrations one by one, and an account of where and why the numbers differ."""

from __future__ import annotations

import html
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from likeme.base.files import write_atomic
from likeme.core import Model
from likeme.experiments.calibration_noise import CELL_SDS
from likeme.experiments.executed import ExecutedTable
from likeme.experiments.provenance import RanOn, ran_on
from likeme.experiments.table1 import APPROACHES
from likeme.experiments.versus_paper import versus_paper
from likeme.loops.settings import DEFAULT_TAU

__all__ = ["ReportContents", "write_report"]

_CSS = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:.5em 1em .5em 0}td,th{border:1px solid #bbb;
padding:2px 8px;text-align:right}th{background:#eee}.row{display:flex;flex-wrap:wrap}
.bad{background:#fdd}.note{color:#555;font-size:90%}img{max-width:100%}"""


def _table(title: str, table: Mapping[str, Any] | None, kinds: Sequence[str],
           motions: Sequence[str], compare: Mapping[str, Any] | None = None,
           margin: float = 0.0) -> str:
    rows = [f"<div><h3>{html.escape(title)}</h3><table><tr><th></th>"
            + "".join(f"<th>{a}</th>" for a in APPROACHES) + "</tr>"]
    for motion in motions:
        rows.append(f"<tr><th colspan=4 style='text-align:left'>{motion} demonstration</th></tr>")
        for kind in kinds:
            cells = []
            for a in APPROACHES:
                try:
                    v = float(table[kind][motion][a])  # type: ignore[index]
                except (KeyError, TypeError):
                    cells.append("<td>–</td>")
                    continue
                ref = None if compare is None else compare.get(kind, {}).get(motion, {}).get(a)
                cls = " class=bad" if ref is not None and abs(v - ref) > margin else ""
                cells.append(f"<td{cls}>{v:.3f}</td>")
            rows.append(f"<tr><th>{kind}</th>{''.join(cells)}</tr>")
    return "".join(rows) + "</table></div>"


def _differences(predicted: Mapping[str, Any], executed: ExecutedTable | None,
                 executions: int, trials: float, kinds: Sequence[str],
                 motions: Sequence[str]) -> list[str]:
    """Cells whose executed rate departs from the predicted one by more than twice the
    standard error of the difference of two binomial rates (the prediction rests on
    ``trials`` per row, the execution on ``executions`` per demonstration; 4 demonstrations
    a cell)."""
    if executed is None:
        return ["<p>No executions were run (executed table empty).</p>"]
    n_exec, n_pred = 4 * executions, 4 * max(float(trials), 1.0)
    out = []
    for kind in kinds:
        for motion in motions:
            for a in APPROACHES:
                p = predicted[kind][motion][a]
                e = executed.rates[kind][motion][a]
                q = min(max((p + e) / 2, 1 / n_exec), 1 - 1 / n_exec)
                se = math.sqrt(q * (1 - q) * (1 / n_exec + 1 / n_pred))
                if abs(e - p) > CELL_SDS * se:
                    out.append(f"<li>{kind} / {motion} / {a}: predicted {p:.3f}, executed "
                               f"{e:.3f} (more than twice the standard error ±{se:.3f} of "
                               "the difference)</li>")
    if not out:
        return ["<p>Every executed cell is within twice the standard error of its "
                "difference from the prediction: the model predicts what the robot then "
                "does, as far as this many runs can tell.</p>"]
    return ["<p>Cells where execution departs from prediction by more than sampling noise "
            "explains:</p><ul>", *out, "</ul>"]


def _exploration_errors(disagreements: Mapping[tuple, int] | None,
                        trials: Mapping[str, int] | None, owner: str) -> str:
    """Per kind, how often exploration saw a final state other than the true one."""
    if not disagreements:
        return ""
    items = []
    for kind in dict.fromkeys(k for k, _, _ in disagreements):
        rows = {(t, s): n for (k, t, s), n in disagreements.items() if k == kind}
        total = sum(rows.values())
        worst = ", ".join(f"really {t}, seen {s}: {n}" for (t, s), n in
                          sorted(rows.items(), key=lambda r: -r[1])[:3])
        of = f" of {trials[kind]}" if trials and kind in trials else ""
        items.append(f"<li>{kind}: {total}{of} exploration trials ({worst})</li>")
    return (f"<p>Perception disagreed with {html.escape(owner, quote=False)} ground truth during "
            "exploration. The "
            "model learns outcomes as the robot <em>saw</em> them, while executions are "
            "scored by where the object really ended, so a kind the camera misjudges is "
            "predicted to do better (or worse) than it then does:</p><ul>" + "".join(items)
            + "</ul>")


def _misperceived(executed: ExecutedTable | None) -> str:
    if executed is None:
        return ""
    wrong = [d for d in executed.demos
             if (d.seen.initial, d.seen.final, d.seen.motion) != (d.initial, d.final, d.motion)]
    return (f"Perception saw {len(wrong)} of {len(executed.demos)} demonstrations otherwise "
            "than the human did them (red in the list below).")


def _demos(executed: ExecutedTable | None) -> str:
    if executed is None:
        return ""
    rows = ["<table><tr><th>kind</th><th>shown</th><th>seen</th><th>goal</th><th>action</th>"
            "<th>P(success)</th><th>decision</th><th>traj.</th><th>goal</th><th>inter.</th></tr>"]
    for d in executed.demos:
        s, dec = d.seen, d.decision
        wrong = " class=bad" if (s.initial, s.final, s.motion) != (d.initial, d.final,
                                                                   d.motion) else ""
        rows.append(
            f"<tr><td>{d.kind}</td><td>{d.initial}→{d.final} ({d.motion})</td><td{wrong}>"
            f"{s.initial}→{s.final} ({s.motion})</td><td>{dec.goal}</td>"
            f"<td>{dec.action or '–'}</td><td>{dec.p_success:.2f}</td>"
            f"<td>{'ask human' if dec.ask_human else 'act'} ({dec.reason})</td>"
            + "".join(f"<td>{d.rates[a]:.2f}</td>" for a in APPROACHES) + "</tr>")
    return "".join(rows) + "</table>"


def _strips(executed: ExecutedTable | None, out: Path) -> str:
    """Per watched demonstration, its strip: a few overlay frames under what was read."""
    demos = [] if executed is None else [(d, d.strip) for d in executed.demos
                                         if d.strip is not None]
    if not demos:
        return ""
    items = []
    for d, strip in demos:
        s = d.seen
        doubt = (f"; uncertain ({html.escape(', '.join(s.doubts))}): the robot asks"
                 if s.uncertain else "")
        src = html.escape(Path(os.path.relpath(strip, out)).as_posix())
        items.append(f"<figure><img src='{src}' loading=lazy alt='what the robot saw'>"
                     f"<figcaption>{d.kind}: shown {d.initial}→{d.final} ({d.motion}); seen "
                     f"{s.initial}→{s.final} ({s.motion}), confidence {s.confidence:.2f}"
                     f"{doubt}</figcaption></figure>")
    return ("<h2>What the robot saw</h2><p class=note>Per demonstration, a few frames as "
            "perception read them (background dimmed, the hand magenta, each object's box in "
            "its state's colour, the regions' lines) under what the frames alone read: states, "
            "motion, confidence. An object lost from view at the end is flagged there; the "
            "robot's own look at the table after the demonstration settles where it ended "
            "(the caption says what the robot then went by).</p>" + "".join(items))


@dataclass(frozen=True, eq=False)
class ReportContents:
    """What ``report.html`` shows besides the model's figures.

    predicted: Table I predicted, {kind: {motion: {approach: rate}}}; source: where the
    model came from (one line); tau: the act-or-ask threshold; executed: Table I executed
    (None: not run) over ``executions`` runs per demonstration; trials: exploration trials
    per row behind the prediction; kinds: the rows (default: the predicted table's);
    notes: lines under the title; disagreements: exploration's (kind, true state, seen
    state) -> count where perception and ground truth differed; explored_trials:
    exploration trials per kind; calibration: (Reliability, Sweep[, NoiseFloor]) drawn in
    calibration.png, with the ECE's noise floor when given; sections: more HTML sections
    at the end.
    """

    predicted: Mapping[str, Any]
    source: str
    tau: float = DEFAULT_TAU
    executed: ExecutedTable | None = None
    executions: int = 0
    trials: float = 10
    kinds: Sequence[str] | None = None
    notes: Sequence[str] = ()
    disagreements: Mapping[tuple, int] | None = None
    explored_trials: Mapping[str, int] | None = None
    calibration: tuple[Any, ...] | None = None
    sections: Sequence[str] = ()


def write_report(out: str | Path, *, model: Model, contents: ReportContents,
                 ran: RanOn | None = None) -> Path:
    """Write ``out/report.html`` (figures expected beside it as fig5.png, fig6.png) of
    ``contents`` (ReportContents). ran: the robot and domain (default: the simulator, on
    the model's domain), named in the title and the text; the paper's numbers stand beside
    ours only on the domain the paper measured."""
    c = contents
    predicted, executed = c.predicted, c.executed
    out = Path(out)
    ran = ran_on(robot=None, domain=model.domain) if ran is None else ran
    kinds = tuple(predicted if c.kinds is None else c.kinds)
    motions = model.domain.motions
    paper = ran.paper
    ref = None if paper is None else paper.rates
    title = ("the paper's results, reproduced" if paper is not None and ran.simulated
             else f"the paper's experiments {ran.where} ({ran.domain})")
    parts = [f"<!doctype html><meta charset=utf-8><title>likeme report</title><style>{_CSS}"
             f"</style><h1>likeme: {html.escape(title, quote=False)}</h1>",
             f"<p>Model: {html.escape(c.source)}. Threshold tau = {c.tau}. Executions per "
             f"demonstration: {c.executions}.</p>", *[f"<p>{html.escape(n)}</p>" for n in c.notes],
             "<h2>Fig. 5: the learned transition model</h2><img src=fig5.png>",
             "<h2>Fig. 6: goal inference, action inference, success prediction</h2>"
             "<img src=fig6.png>",
             "<h2>Table I</h2><p class=note>Predicted: the model's probabilities (the paper's "
             "method). Executed: each approach run on the robot."
             + ("" if paper is None else " Paper: as printed. Red cells differ from the "
                                         "paper by more than 0.1.")
             + "</p><div class=row>",
             _table("Predicted", predicted, kinds, motions, ref, 0.1),
             _table("Executed", None if executed is None else executed.rates, kinds, motions,
                    ref, 0.1),
             *(() if paper is None else
               (_table(f"Paper ({paper.robot} robot)", paper.rates, kinds, motions),)),
             "</div>", "<h2>Where and why they differ</h2>"
             + ("" if paper is None else versus_paper(model, paper))
             + "<h3>Executed vs predicted</h3>",
             *_differences(predicted, executed, c.executions, c.trials, kinds, motions),
             _exploration_errors(c.disagreements, c.explored_trials, ran.owner),
             "<p>Execution tests the model on fresh trials (seeds unseen in exploration): "
             "the gap is the model's estimation error plus the executions' own sampling "
             "noise. The error leans one way for goal-based and interactive imitation: "
             "they run the action whose <em>estimated</em> success is highest, so they "
             "pick the rows where exploration was lucky, and with 10 trials a row their "
             "predicted rates are biased upwards (the winner's curse; more exploration "
             "trials shrink it). Then there is perception: the robot decides from the "
             "demonstration it "
             "<em>saw</em>, and the trajectory baseline repeats the motion it saw, so a "
             "demonstration perception got wrong costs every approach on it. "
             + _misperceived(executed) + "</p>"]
    if executed is not None:
        parts.append(f"<p>Robot runs where perception and ground truth disagreed on the final "
                     f"state: {executed.disagreements}.</p><h2>The demonstrations</h2>"
                     "<p class=note>Rates per approach over the executions. Red: perception "
                     "saw something other than what the human did.</p>" + _demos(executed)
                     + _strips(executed, out))
    if c.calibration is not None:
        parts.append(_calibration(*c.calibration, tau=c.tau))
    parts.extend(c.sections)
    return write_atomic(out / "report.html", "\n".join(parts) + "\n")


def _calibration(rel: Any, sweep: Any, floor: Any = None, *, tau: float) -> str:
    asks, success = sweep.at(0.5)
    rows = "".join(f"<tr><td>{i / len(rel.runs):.1f}–{(i + 1) / len(rel.runs):.1f}</td>"
                   f"<td>{int(n)}</td><td>{p:.3f}</td><td>{f:.3f}</td></tr>"
                   for i, (n, p, f) in enumerate(zip(rel.runs, rel.predicted, rel.executed,
                                                     strict=True)) if n)
    return ("<h2>Calibration</h2><img src=calibration.png><p>Left: every distinct executed "
            "robot run (goal-based and trajectory) binned by the model's predicted success; "
            f"expected calibration error ECE = {rel.ece:.3f} over {rel.total} runs"
            + ("" if floor is None else
               f" (the executions' sampling noise alone: a perfectly calibrated predictor "
               f"with these runs shows {floor.mean:.3f} on average, 95 % below "
               f"{floor.upper:.3f}; {floor.p_value:.0%} of its draws reach the measured ECE)")
            + ". Right: "
            "the threshold tau swept from 0 to 1, the share of demonstrations asking for help "
            "against the executed success of interactive imitation; at the paper's tau = 0.5 "
            f"the robot asks in {asks:.0%} of the demonstrations and succeeds in "
            f"{success:.0%} (the human's help succeeded in {sweep.human_success:.0%} of "
            f"its runs; this run's tau = {tau:g}).</p><table><tr><th>predicted</th>"
            f"<th>runs</th><th>mean predicted</th><th>executed</th></tr>{rows}</table>")
