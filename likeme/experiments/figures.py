"""The paper's figures from any model: Fig. 5 (the learned transition model) and
Fig. 6 (a) goal inference, (b) action inference, (c) final-state prediction."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from likeme.base.errors import DomainError
from likeme.base.extras import require
from likeme.base.files import write_atomic
from likeme.core import Domain, Model, decide, demonstrations

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["fig5", "fig6", "short_labels", "letters", "aims", "save_figure", "new_figure"]


def new_figure(**kwargs: Any) -> Figure:
    """A bare matplotlib Figure (no pyplot, no global state); MissingExtraError naming the
    ``report`` extra without matplotlib."""
    return require("matplotlib.figure", extra="report", what="the report's figures").Figure(
        **kwargs)

_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]


def letters(names: Sequence[str]) -> dict[str, str]:
    """A one-character label per name, in order: the first letter or digit of the name
    that no earlier name took (upper case); the whole name when none is left. The paper's
    motions place, push -> P, U; its states left, right, off_table -> L, R, O."""
    out: dict[str, str] = {}
    for name in names:
        free = [c for c in name.upper() if c.isalnum() and c not in out.values()]
        out[name] = free[0] if free else name
    return out


def aims(domain: Domain) -> dict[str, tuple[str, str]]:
    """action -> (motion, state) it repeats (the domain's mimic table), for the actions
    that mimic a motion toward a state (the first such pair in domain order)."""
    out: dict[str, tuple[str, str]] = {}
    for motion in domain.motions:
        for state in domain.states:
            try:
                out.setdefault(domain.mimic(motion=motion, final=state), (motion, state))
            except DomainError:
                continue  # no action mimics this motion toward this state
    return out


def short_labels(domain: Domain) -> dict[str, str]:
    """action -> axis label: its motion's letter and its target state's (the paper's PL,
    UO, ...), for an action that mimics a motion toward a state; other actions, or every
    action when two labels would coincide, by name."""
    m, s = letters(domain.motions), letters(domain.states)
    aimed = aims(domain)
    out = {a: m[aimed[a][0]] + s[aimed[a][1]] if a in aimed else a for a in domain.actions}
    return out if len(set(out.values())) == len(out) else {a: a for a in domain.actions}


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` as a PNG through the one atomic writer, and close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)  # a bare Figure: no pyplot, no global state
    return write_atomic(path, buf.getvalue())


def fig5(model: Model, path: str | Path, *, kinds: Sequence[str] | None = None) -> Path:
    """A row per kind, a column per initial state, stacked bars per action coloured by
    final state; actions that would leave the object where it is are not drawn, and
    unexplored (state, action) pairs are hatched grey."""
    dom, tm = model.domain, model.transitions
    kinds = tuple(dom.kinds if kinds is None else kinds)
    states = [s for s in dom.states
              if tm.explored_[[dom.index("kind", k) for k in kinds], dom.index("state", s)].any()]
    states = states or list(dom.start_states)
    label, aimed = short_labels(dom), aims(dom)
    fig = new_figure(figsize=(3.2 * len(states) + 1.5, 2.2 * len(kinds) + 0.6))
    axes = fig.subplots(len(kinds), len(states), squeeze=False, sharey=True)
    for r, kind in enumerate(kinds):
        ki = dom.index("kind", kind)
        for c, state in enumerate(states):
            ax, si = axes[r][c], dom.index("state", state)
            actions = [a for a in dom.actions if aimed.get(a, ("", ""))[1] != state]
            x = np.arange(len(actions))
            bottom = np.zeros(len(actions))
            for fi, final in enumerate(dom.states):
                p = np.array([tm.probs_[ki, si, dom.index("action", a), fi] for a in actions])
                ax.bar(x, p, bottom=bottom, color=_COLOURS[fi % 6], label=final, width=0.7)
                bottom += p
            for xi, a in zip(x, actions, strict=True):
                if not tm.explored_[ki, si, dom.index("action", a)]:
                    ax.bar(xi, 1.0, color="#dddddd", hatch="//", width=0.7)
            ax.set_xticks(x, [label[a] for a in actions], fontsize=8)
            ax.set_ylim(0, 1.05)
            if r == 0:
                ax.set_title(f"X_i = {state}", fontsize=10)
            if c == 0:
                ax.set_ylabel(f"{kind}\nP(X_f | X_i, A)", fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles[:len(dom.states)], labels[:len(dom.states)], title="X_f",
               loc="upper right", fontsize=8)
    fig.suptitle("Fig. 5: learned transition model", fontsize=11)
    fig.tight_layout(rect=(0, 0, 0.88, 0.95))
    return save_figure(fig, Path(path))


def fig6(model: Model, path: str | Path, *, tau: float = 0.5,
         kinds: Sequence[str] | None = None) -> Path:
    """(a) goal posterior per interesting demonstration, true goal starred; (b) action
    posterior per initial state and goal, MAP starred; (c) predicted probability of
    reaching the desired state, with the threshold tau drawn."""
    dom = model.domain
    kinds = tuple(dom.kinds if kinds is None else kinds)
    demos = demonstrations(dom)
    goal_of = {target: goal for goal, target in dom.goals.items()}
    fig = new_figure(figsize=(2.4 * len(demos) + 1, 2.0 * (2 * len(kinds) + 1) + 1))
    subs = fig.subfigures(3, 1, height_ratios=[len(kinds), len(kinds), 1.2])
    assert isinstance(subs, np.ndarray)   # 3 x 1: an array of subfigures, never one
    sub_a, sub_b, sub_c = subs
    ax_a = sub_a.subplots(len(kinds), len(demos), squeeze=False, sharey=True)
    ax_b = sub_b.subplots(len(kinds), len(demos), squeeze=False, sharey=True)
    ax_c = sub_c.subplots(1, len(kinds), squeeze=False, sharey=True)[0]
    goals, actions = list(dom.goals), list(dom.actions)
    label, letter = short_labels(dom), letters(dom.states)
    for r, kind in enumerate(kinds):
        p_success, acts = [], []
        for c, (initial, final) in enumerate(demos):
            d = decide(model, kind=kind, initial=initial, final=final, tau=tau)
            _bars(ax_a[r][c], goals, [d.goal_posterior[g] for g in goals],
                  star=goal_of.get(final), labels=goals)
            _bars(ax_b[r][c], actions, [d.action_posterior[a] for a in actions],
                  star=d.action, labels=[label[a] for a in actions])
            for ax, what in ((ax_a[r][c], "G"), (ax_b[r][c], "A")):
                if r == 0:
                    ax.set_title(f"{initial} -> {final}", fontsize=9)
                if c == 0:
                    ax.set_ylabel(f"{kind}\nP({what} | ...)", fontsize=8)
            p_success.append(d.p_success)
            acts.append(not d.ask_human)
        ax = ax_c[r]
        colours = ["#2ca02c" if act else "#999999" for act in acts]  # green: it acts
        ax.bar(np.arange(len(demos)), p_success, color=colours, width=0.6)
        ax.axhline(tau, color="red", lw=1.5)
        ax.set_xticks(np.arange(len(demos)), [f"{letter[i]}->{letter[f]}"
                                              for i, f in demos], fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_xlabel(kind, fontsize=9)
    ax_c[0].set_ylabel("P(X_f = goal | x, a_MAP)", fontsize=8)
    sub_a.suptitle("(a) goal inference: P(G | x_i, x_f), true goal *", fontsize=10)
    sub_b.suptitle("(b) action inference: P(A | x_i, G = g_MAP), MAP action *", fontsize=10)
    sub_c.suptitle(f"(c) final state prediction, red line: tau = {tau}", fontsize=10)
    sub_c.subplots_adjust(bottom=0.3, top=0.78)
    return save_figure(fig, Path(path))


def _bars(ax: Axes, names: list[str], values: list[float], *, star: str | None,
          labels: list[str]) -> None:
    x = np.arange(len(names))
    ax.bar(x, values, color="#1f77b4", width=0.7)
    if star in names:
        i = names.index(star)
        ax.text(i, min(values[i] + 0.03, 0.98), "*", ha="center", fontsize=14, color="red")
    ax.set_xticks(x, labels, fontsize=7, rotation=0 if len(names) > 3 else 0)
    ax.set_ylim(0, 1.1)
