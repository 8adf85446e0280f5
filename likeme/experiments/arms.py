"""One person, several bodies: the paper's experiment run once per arm, then compared.

Each arm (``likeme.world.arms``) explores with its own body (the paper's trials, in
``out/ARM/explore.jsonl``), learns its own self-model, watches the same person's
demonstrations (the simulated human's motion depends on the seed and the demonstration;
only where its path would pass near the arm's base does the person put the object down in
another free spot of the region) and imitates them: ``likeme.experiments.reproduce`` into
``out/ARM``, resumable like it. Then, in ``out``:

- ``arms.json`` / ``arms.md``: per demonstration (kind, start -> final), each arm's
  Algorithm 2 decision (its action, or ``ask``) with its predicted success, whether the
  bodies decide differently, and each arm's executed success per approach (trajectory
  copying, goal-based, interactive; mean over the demonstration motions);
- ``fig5-arms.png``: the arms' Fig. 5 side by side (their self-models);
- each arm's own Table I, figures and report in ``out/ARM``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from likeme.base.files import make_folder
from likeme.core import DataError, decide, demonstrations
from likeme.experiments.arms_report import write_arms
from likeme.experiments.reproduce import ReproduceResult, reproduce
from likeme.experiments.settings import DEFAULT_REPRODUCE, ReproduceSettings
from likeme.experiments.table1 import APPROACHES
from likeme.loops.explore import DEFAULT_EXECUTOR, ExecutorSettings, RobotFactory

__all__ = ["ArmsResult", "compare_arms", "decision_rows"]


@dataclass(frozen=True)
class ArmsResult:
    """runs: arm -> its reproduce result; rows: the per-demonstration comparison
    (``decision_rows``); files: what was written into ``out``."""

    out: Path
    runs: dict[str, ReproduceResult]
    rows: list[dict[str, Any]]
    files: dict[str, Path]


def compare_arms(*, out: str | Path, arms: Sequence[str], domain: str | Path | None = None,
                 settings: ReproduceSettings = DEFAULT_REPRODUCE,
                 executor: ExecutorSettings = DEFAULT_EXECUTOR) -> ArmsResult:
    """Reproduce with each of ``arms`` into ``out/ARM`` and compare (module docstring).
    ``settings`` (likeme.experiments.settings.ReproduceSettings: trials, executions, tau,
    seed, kinds ...) and ``executor``: passed on to ``reproduce``; the comparison decides
    with the same tau and confidence."""
    if len(set(arms)) != len(arms) or not arms:
        raise DataError(f"--arms {' '.join(arms)}: give each arm once, at least one")
    out = Path(out)
    make_folder(out)
    runs = {}
    for arm in arms:
        factory = RobotFactory(domain=domain, arm=arm)
        factory.spec()  # an unknown arm fails here, before any work
        runs[arm] = reproduce(out=out / arm, robot=factory, settings=settings,
                              executor=executor)
    rows = decision_rows(runs, tau=settings.tau, confidence=settings.confidence)
    files = write_arms(out, runs=runs, rows=rows, tau=settings.tau)
    return ArmsResult(out=out, runs=runs, rows=rows, files=files)


def _executed(run: ReproduceResult, kind: str, initial: str, final: str) -> dict[str, Any]:
    """Mean executed success per approach over the demonstration's motions (None: not
    executed)."""
    if run.executed is None:
        return {a: None for a in APPROACHES}
    demos = [d for d in run.executed.demos
             if (d.kind, d.initial, d.final) == (kind, initial, final)]
    if not demos:
        return {a: None for a in APPROACHES}
    return {a: sum(d.rates[a] for d in demos) / len(demos) for a in APPROACHES}


def decision_rows(runs: dict[str, ReproduceResult], *, tau: float,
                  confidence: float | None = None) -> list[dict[str, Any]]:
    """One row per kind and demonstration: ``{"kind", "initial", "final", "differ",
    "arms": {arm: {"action", "ask", "reason", "p_success", "executed": {approach: rate}}}}``;
    ``differ``: the arms choose different actions, or some ask where others act."""
    first_run = next(iter(runs.values()))
    first = first_run.model.domain
    for arm, run in runs.items():
        if run.model.domain.to_dict() != first.to_dict():
            raise DataError(f"arm {arm}: its model speaks another domain than the others'")
    rows = []
    for kind in first_run.predicted:  # the kinds the runs were restricted to
        for initial, final in demonstrations(first):
            per_arm = {}
            for arm, run in runs.items():
                d = decide(run.model, kind=kind, initial=initial, final=final, tau=tau,
                           confidence=confidence)
                per_arm[arm] = {"action": d.action, "ask": d.ask_human, "reason": d.reason,
                                "p_success": round(float(d.p_success), 4),
                                "executed": _executed(run, kind, initial, final)}
            choices = {(c["action"], c["ask"]) for c in per_arm.values()}
            rows.append({"kind": kind, "initial": initial, "final": final,
                         "differ": len(choices) > 1, "arms": per_arm})
    return rows
