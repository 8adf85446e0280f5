"""The exploration study: decision accuracy and goal-based success against the number of
trials, uniform (the paper's N per row) vs directed (likeme.core.uncertainty.value), averaged over
seeds.

Both strategies replay one *bank* of simulator trials: a large uniform exploration (e.g.
100 trials per row, cached in a log). The reference model is learned from the whole bank;
each seed draws every row's trials from the bank in its own seeded order, without
replacement, so the strategies differ only in which rows they spend trials on. Replaying
costs no simulation: a study of 20 seeds takes seconds once the bank exists.

- decision accuracy: over every decision the robot makes (each kind and demonstration:
  start state -> another state, the robot's object where the human's started), the share
  that agree with the reference's up to ties. The reference values asking at tau (the
  act-or-ask rule's worth of help) and acting with ``a`` at its success ``p_a``; a choice
  agrees iff its value is within ``REFERENCE_TIE`` of the reference's best value
  ``max(tau, max_a p_a)``: an action within the tie of the best, or asking when no action
  beats tau by more than the tie (which action a robot that asks would have taken does
  not count: it is not executed);
- success: the reference's probability that the chosen action reaches the goal (0 when
  the robot asks or no action reaches it), i.e. goal-based success on the bank's world.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from likeme.core import Domain, Model, demonstrations
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE, choose_trials
from likeme.loops.explore.directed import DEFAULT_BATCH, DEFAULT_BELIEF, DEFAULT_PRIOR, TrialChooser

__all__ = ["REFERENCE_TIE", "Bank", "Judge", "StudyResult", "bank_from_records", "study",
           "study_figure", "study_table", "replay_order", "uniform_counts", "draw_replayed",
           "directed_counts",
           "exploration_study"]

#: Two successes closer than this count as equally good for the reference [probability]:
#: one standard error of a 100-trial estimate at p = 0.5.
REFERENCE_TIE = 0.05
#: Uniform trials per row compared (10: the paper's); directed gets the same totals.
STUDY_PER_ROW = (1, 2, 3, 4, 5, 6, 8, 10)


@dataclass(frozen=True)
class Bank:
    """outcomes[(k, s, a)]: next-state indices of a row's trials, in trial order;
    counts: (K, S, A, S) of the whole bank; rows: (K, S, A) bool, rows with trials."""

    domain: Domain
    outcomes: dict[tuple[int, int, int], np.ndarray]
    counts: np.ndarray
    rows: np.ndarray

    @property
    def per_row(self) -> int:
        return min(len(v) for v in self.outcomes.values())


def bank_from_records(records: Sequence[dict[str, Any]], domain: Domain) -> Bank:
    """A bank from exploration log records (their perceived ``next_state``)."""
    d = domain
    lists: dict[tuple[int, int, int], list[tuple[int, int]]] = {}
    for r in records:
        key = (d.index("kind", r["kind"]), d.index("state", r["state"]),
               d.index("action", r["action"]))
        lists.setdefault(key, []).append((int(r["trial"]), d.index("state", r["next_state"])))
    outcomes = {k: np.array([s for _, s in sorted(v)], dtype=np.int64)
                for k, v in lists.items()}
    counts = np.zeros(d.shape, dtype=np.int64)
    rows = np.zeros(d.shape[:3], dtype=bool)
    for (k, s, a), out in outcomes.items():
        counts[k, s, a] = np.bincount(out, minlength=len(d.states))
        rows[k, s, a] = True
    return Bank(domain=d, outcomes=outcomes, counts=counts, rows=rows)


@dataclass(frozen=True)
class StudyResult:
    """budgets: (B,) total trials; accuracy / success: {strategy: (n_seeds, B)};
    strategies: "uniform" (decisions with the study's prior), "uniform, prior 0" (the
    paper's maximum likelihood), "directed" and "directed, prior 0" (the same directed
    trials, decided on with maximum likelihood); reference_per_row: bank trials per row."""

    budgets: np.ndarray
    accuracy: dict[str, np.ndarray]
    success: dict[str, np.ndarray]
    seeds: tuple[int, ...]
    prior: float | str
    tau: float
    reference_per_row: int

    def mean(self, what: str, strategy: str) -> np.ndarray:
        return getattr(self, what)[strategy].mean(axis=0)

    def sem(self, what: str, strategy: str) -> np.ndarray:
        x = getattr(self, what)[strategy]
        return x.std(axis=0, ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.zeros(x.shape[1])


class Judge:
    """Scores a model's decisions against the reference (bank) model."""

    def __init__(self, bank: Bank, tau: float) -> None:
        d = bank.domain
        self.tau = tau
        self.ref = Model.from_counts(bank.counts, d, 0.0).transitions.probs_
        demos = demonstrations(d)
        self.ii = np.array([d.index("state", i) for i, _ in demos])
        self.ff = np.array([d.index("state", f) for _, f in demos])
        best = self.ref[:, self.ii, :, self.ff]  # (n_demos, K, A)
        self.best = np.moveaxis(best, 0, 1).max(axis=-1)  # (K, n_demos)

    def judge(self, counts: np.ndarray, prior: float | str, domain: Domain, *,
              similarity: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(good, success)``, ``(K, n_demos)`` each: whether each decision agrees with the
        reference's, and the reference's success of the action chosen (0 when asking).
        ``similarity``: the shared prior's kind weights (Model.from_counts)."""
        batch = Model.from_counts(counts, domain, prior,
                                  similarity=similarity).goals.decide_all(tau=self.tau)
        action = batch.at_initial("action")[:, self.ii, self.ff]  # (K, n_demos)
        ask = batch.at_initial("ask_human")[:, self.ii, self.ff]
        kk = np.arange(action.shape[0])[:, None]
        p = np.where(action >= 0, self.ref[kk, self.ii, np.maximum(action, 0), self.ff], 0.0)
        value = np.where(ask, self.tau, p)  # what the choice is worth to the reference
        good = value >= np.maximum(self.best, self.tau) - REFERENCE_TIE
        return good, np.where(ask, 0.0, p)

    def score(self, counts: np.ndarray, prior: float | str, domain: Domain
              ) -> tuple[float, float]:
        good, success = self.judge(counts, prior, domain)
        return float(np.mean(good)), float(success.mean())


def replay_order(bank: Bank, seed: int) -> dict[tuple[int, int, int], np.ndarray]:
    """Each row's bank outcomes in the seeded order a replayed exploration draws them."""
    rng = np.random.default_rng(seed)
    return {key: out[rng.permutation(len(out))] for key, out in sorted(bank.outcomes.items())}


def uniform_counts(bank: Bank, order: dict, n: int) -> np.ndarray:
    """Counts of the first ``n`` replayed trials of every row."""
    counts = np.zeros_like(bank.counts)
    for (k, s, a), out in order.items():
        counts[k, s, a] = np.bincount(out[:n], minlength=counts.shape[-1])
    return counts


def draw_replayed(picks: Iterable[tuple[int, int, int]], *, counts: np.ndarray,
                  used: np.ndarray, order: dict, per_row: int) -> int:
    """Add each picked row's next replayed bank outcome to ``counts`` (in place, as
    ``used`` counts what each row has drawn); a row picked twice in a batch whose bank
    trials ran out is skipped. Returns how many trials were drawn."""
    drawn = 0
    for k, s, a in picks:
        if used[k, s, a] >= per_row:  # chosen twice in a batch, none left
            continue
        counts[k, s, a, order[k, s, a][used[k, s, a]]] += 1
        used[k, s, a] += 1
        drawn += 1
    return drawn


def directed_counts(bank: Bank, order: dict, budgets: np.ndarray, planner: TrialChooser) -> list:
    """Counts of a replayed directed exploration after each of ``budgets`` (ascending)."""
    counts = np.zeros_like(bank.counts)
    used = np.zeros(bank.rows.shape, dtype=np.int64)
    snapshots, total = [], 0
    for budget in budgets:
        while total < budget:
            rows = planner.rows & (used < bank.per_row)  # the bank's trials run out
            if not rows.any():
                break
            picks = choose_trials(counts, rows=rows, prior=planner.belief(counts),
                                  targets=planner.targets, tau=planner.tau,
                                  weights=planner.weights, objective=planner.objective,
                                  batch=int(min(planner.batch, budget - total)))
            total += draw_replayed(picks, counts=counts, used=used, order=order,
                                   per_row=bank.per_row)
        snapshots.append(counts.copy())
    return snapshots


def study(bank: Bank, *, per_row: Sequence[int] = STUDY_PER_ROW,
          seeds: Sequence[int] = tuple(range(10)), prior: float | str = DEFAULT_PRIOR,
          tau: float = 0.5, batch: int = DEFAULT_BATCH,
          objective: str = DEFAULT_OBJECTIVE, belief: float | str = DEFAULT_BELIEF
          ) -> StudyResult:
    """Uniform (``n`` trials per row for ``n`` in ``per_row``) vs directed exploration
    (for ``objective``, see likeme.core.uncertainty.objectives) at the same total budgets, over
    ``seeds``; see the module docstring. ``prior``: the decisions' pseudo-count; ``belief``: the
    directed choices' (a pseudo-count or "aimed", likeme.loops.explore.directed)."""
    d = bank.domain
    kinds = [d.kinds[k] for k in sorted({k for k, _, _ in bank.outcomes})]
    states = [d.states[s] for s in sorted({s for _, s, _ in bank.outcomes})]
    planner = TrialChooser(d, kinds=kinds, states=states, actions=d.actions, focus=None,
                      prior=belief, tau=tau, batch=batch,
                      objective=objective)
    planner.rows &= bank.rows  # only what the bank has trials of
    n_rows = int(planner.rows.sum())
    budgets = np.array([n * n_rows for n in per_row])
    judge = Judge(bank, tau)
    names = ("uniform", "uniform, prior 0", "directed", "directed, prior 0")
    acc = {s: np.zeros((len(seeds), len(budgets))) for s in names}
    suc = {s: np.zeros((len(seeds), len(budgets))) for s in names}
    for i, seed in enumerate(seeds):
        order = replay_order(bank, seed)
        directed = directed_counts(bank, order, budgets, planner)
        for j, n in enumerate(per_row):
            uniform = uniform_counts(bank, order, n)
            for name, counts, p in (("uniform", uniform, prior),
                                    ("uniform, prior 0", uniform, 0.0),
                                    ("directed", directed[j], prior),
                                    ("directed, prior 0", directed[j], 0.0)):
                acc[name][i, j], suc[name][i, j] = judge.score(counts, p, d)
    return StudyResult(budgets=budgets, accuracy=acc, success=suc, seeds=tuple(seeds),
                       prior=prior, tau=tau, reference_per_row=bank.per_row)


_STYLE = {"uniform": ("#1f77b4", "o-"), "uniform, prior 0": ("#7f7f7f", "s--"),
          "directed": ("#d62728", "^-"), "directed, prior 0": ("#ff9896", "v--")}


def study_figure(result: StudyResult, path: str | Path) -> Path:
    """Decision accuracy and goal-based success against trials, mean ± s.e. over seeds."""
    from likeme.experiments.figures import new_figure, save_figure

    fig = new_figure(figsize=(10, 4))
    axes = fig.subplots(1, 2)
    for ax, what, label in ((axes[0], "accuracy", "decision accuracy vs reference"),
                            (axes[1], "success", "goal-based success (reference world)")):
        for name in result.accuracy:
            colour, style = _STYLE.get(name, ("black", "-"))
            m, e = result.mean(what, name), result.sem(what, name)
            prior = result.prior if isinstance(result.prior, str) else f"{result.prior:g}"
            label_name = name if name != "uniform" else f"uniform, prior {prior}"
            ax.plot(result.budgets, m, style, color=colour, label=label_name, ms=4)
            ax.fill_between(result.budgets, m - e, m + e, color=colour, alpha=0.15)
        ax.set(xlabel="exploration trials in all", ylabel=label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"uniform vs directed exploration: {len(result.seeds)} seeds, reference "
                 f"{result.reference_per_row} trials per row, tau = {result.tau:g}",
                 fontsize=10)
    fig.tight_layout()
    return save_figure(fig, Path(path))


def study_table(result: StudyResult) -> str:
    """The study as a Markdown table: mean ± s.e. per strategy and budget."""
    names = list(result.accuracy)
    lines = ["| trials | " + " | ".join(f"accuracy {n}" for n in names) + " | "
             + " | ".join(f"success {n}" for n in names) + " |",
             "|---:|" + "---:|" * (2 * len(names))]
    for j, b in enumerate(result.budgets):
        cells = [f"{result.mean(w, n)[j]:.3f} ± {result.sem(w, n)[j]:.3f}"
                 for w in ("accuracy", "success") for n in names]
        lines.append(f"| {int(b)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"



def exploration_study(out: Path, records: Sequence[dict[str, Any]], domain: Domain, *,
                      seeds: int, tau: float, robot: str = "simulator") -> tuple[Path, Path, str]:
    """Run the study on a bank's records; write ``exploration.png`` and ``exploration.md``
    into ``out``; return their paths and the report's HTML section (``robot``: whose
    trials the bank holds, as the text names it)."""
    import html

    from likeme.base.files import write_atomic

    bank = bank_from_records(records, domain)
    per_row = [n for n in STUDY_PER_ROW if n <= bank.per_row] or [bank.per_row]
    result = study(bank, per_row=per_row, seeds=tuple(range(seeds)), tau=tau)
    figure = study_figure(result, Path(out) / "exploration.png")
    table = study_table(result)
    md = write_atomic(Path(out) / "exploration.md",
                      f"# Exploration study ({seeds} seeds, bank of {bank.per_row} trials per "
                      f"row)\n\n{table}")
    section = ("<h2>Exploration study: uniform vs directed</h2><img src=exploration.png>"
               f"<p>Both strategies replay a bank of {bank.per_row} "
               f"{html.escape(robot, quote=False)} trials per row "
               f"({seeds} seeds, each drawing the rows' trials in its own order); accuracy "
               "is agreement with the decisions of the model learned from the whole bank."
               f"</p><pre>{html.escape(table)}</pre>")
    return figure, md, section
