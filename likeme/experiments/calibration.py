"""Calibration, shown: how well the model's predicted successes match what the robot then
did, and what the act-or-ask threshold trades.

- reliability diagram: every executed robot run (goal-based and trajectory, each distinct
  (kind, start, action, demonstrated final state) once) binned by its predicted success
  ``P(final | start, action)``; per bin the mean prediction, the executed success
  frequency and the number of runs; the expected calibration error
  ``ECE = Σ_b n_b / N |freq_b - pred_b|``;
- threshold sweep: for tau from 0 to 1, the share of demonstrations where the robot asks
  for help against the executed success of interactive imitation (the robot's executed
  rate where it acts, the human's where it asks; the human's is pooled over every help run
  executed, 1 if none was).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from likeme.core import Model

if TYPE_CHECKING:
    from likeme.experiments.executed import ExecutedTable

__all__ = ["N_BINS", "Reliability", "Sweep", "binned", "reliability", "reliability_groups",
           "threshold_sweep", "calibration_figure"]

#: Equal-width bins of predicted success for the reliability diagram (10: the usual choice,
#: each 0.1 wide).
N_BINS = 10
#: Thresholds of the sweep: 0, 0.01, ..., 1.
SWEEP_TAUS = np.linspace(0.0, 1.0, 101)


@dataclass(frozen=True)
class Reliability:
    """Per bin (N_BINS,): mean predicted, executed frequency (nan if empty), runs; ece."""

    predicted: np.ndarray
    executed: np.ndarray
    runs: np.ndarray
    ece: float

    @property
    def total(self) -> int:
        return int(self.runs.sum())


@dataclass(frozen=True)
class Sweep:
    """taus (T,), help-request share (T,), interactive executed success (T,), and the tau
    of the paper (0.5) marked by its index."""

    taus: np.ndarray
    asks: np.ndarray
    success: np.ndarray
    human_success: float

    def at(self, tau: float) -> tuple[float, float]:
        i = int(np.argmin(np.abs(self.taus - tau)))
        return float(self.asks[i]), float(self.success[i])


def _runs(model: Model, executed: ExecutedTable) -> dict[tuple, tuple[float, float]]:
    """(kind, start, action, final) -> (predicted, executed success rate) of robot runs."""
    d, probs = model.domain, model.transitions.probs_
    out = {}
    for demo in executed.demos:
        k, i, f = (d.index("kind", demo.kind), d.index("state", demo.initial),
                   d.index("state", demo.final))
        for approach in ("goal_based", "trajectory"):
            deed = demo.deeds[approach][0] if demo.deeds.get(approach) else None
            action, rate = getattr(deed, "action", None), demo.rates[approach]
            if action is not None:
                p = float(probs[k, i, d.index("action", action), f])
                out[(demo.kind, demo.initial, action, demo.final)] = (p, rate)
    return out


def binned(pred: np.ndarray, freq: np.ndarray, runs: np.ndarray) -> Reliability:
    """The reliability diagram of groups of runs: predicted success ``pred``, executed
    success frequency ``freq`` and number of runs ``runs`` per group (same shapes)."""
    pred, freq = np.asarray(pred, float), np.asarray(freq, float)
    runs = np.asarray(runs, float)
    b = np.minimum((pred * N_BINS).astype(int), N_BINS - 1)
    n = np.bincount(b, runs, N_BINS)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_pred = np.bincount(b, pred * runs, N_BINS) / n
        mean_freq = np.bincount(b, freq * runs, N_BINS) / n
    total = n.sum()
    ece = float(np.nansum(n * np.abs(mean_freq - mean_pred)) / total) if total else 0.0
    return Reliability(mean_pred, mean_freq, n.astype(np.int64), ece)


def reliability_groups(model: Model, executed: ExecutedTable) -> tuple[np.ndarray, np.ndarray]:
    """``(predicted, executed)`` success of every distinct executed robot run (G,) each."""
    runs = list(_runs(model, executed).values())
    return np.array([p for p, _ in runs], float), np.array([r for _, r in runs], float)


def reliability(model: Model, executed: ExecutedTable, *, executions: int) -> Reliability:
    """The reliability diagram of every distinct executed robot run (``executions`` each)."""
    pred, freq = reliability_groups(model, executed)
    return binned(pred, freq, np.full(len(pred), executions))


def threshold_sweep(executed: ExecutedTable, *, confidence_lower: bool = False) -> Sweep:
    """Help requests vs interactive executed success for every tau in SWEEP_TAUS.

    A demonstration asks at tau when its decision is impossible or unexplored, or its
    success (the lower bound with ``confidence_lower``) is below tau."""
    demos = executed.demos
    helped = [d.rates["interactive"] for d in demos if d.decision.ask_human]
    human = float(np.mean(helped)) if helped else 1.0
    fixed = np.array([d.decision.reason in ("impossible", "unexplored") for d in demos])
    p = np.array([(d.decision.p_lower if confidence_lower and d.decision.p_lower is not None
                   else d.decision.p_success) for d in demos])
    robot = np.array([d.rates["goal_based"] for d in demos])
    asks = fixed[None, :] | (p[None, :] < SWEEP_TAUS[:, None])
    success = np.where(asks, human, robot[None, :]).mean(axis=1)
    return Sweep(SWEEP_TAUS, asks.mean(axis=1), success, human)


def calibration_figure(rel: Reliability, sweep: Sweep, path: str | Path, *,
                       tau: float = 0.5) -> Path:
    """Two panels: the reliability diagram (with runs per bin) and the threshold sweep."""
    from likeme.experiments.figures import new_figure, save_figure

    fig = new_figure(figsize=(10, 4.2))
    ax1, ax2 = fig.subplots(1, 2)
    edges = np.linspace(0, 1, N_BINS + 1)
    full = rel.runs > 0
    ax1.plot([0, 1], [0, 1], color="#999", lw=1, ls="--", label="perfectly calibrated")
    ax1.bar(edges[:-1][full], rel.executed[full], width=1 / N_BINS, align="edge",
            color="#1f77b4", alpha=0.6, edgecolor="#1f77b4", label="executed success")
    ax1.plot(rel.predicted[full], rel.executed[full], "o", color="#d62728",
             label="mean prediction in bin")
    for x0, y, n in zip(edges[:-1][full], rel.executed[full], rel.runs[full], strict=True):
        ax1.text(x0 + 0.5 / N_BINS, min(y + 0.02, 0.95), str(int(n)), ha="center",
                 fontsize=7)
    ax1.set(xlim=(0, 1), ylim=(0, 1), xlabel="predicted success", ylabel="executed success",
            title=f"reliability: ECE = {rel.ece:.3f} over {rel.total} runs")
    ax1.legend(fontsize=7, loc="upper left")
    ax2.plot(sweep.asks, sweep.success, "-", color="#2ca02c")
    for mark, colour in ((0.5, "red"), (tau, "black")):
        x, y = sweep.at(mark)
        ax2.plot([x], [y], "o", color=colour, ms=8)
        ax2.annotate(f"tau = {mark:g}", (x, y), textcoords="offset points", xytext=(6, -12),
                     fontsize=8)
    ax2.set(xlim=(-0.02, 1.02), ylim=(0, 1.02), xlabel="share of demonstrations asking for help",
            ylabel="executed success (interactive)",
            title=f"threshold sweep tau = 0..1 (human's help: {sweep.human_success:.2f})")
    fig.tight_layout()
    return save_figure(fig, path)
