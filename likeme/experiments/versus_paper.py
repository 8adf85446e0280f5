"""The report's account of how a model's rows and rates differ from the paper's robot's
(only on the domain the paper measured: ``likeme.experiments.paper``)."""

from __future__ import annotations

import html
from typing import Any

import numpy as np

from likeme.core import Model, learn
from likeme.experiments.paper import PaperTable

__all__ = ["versus_paper", "gambit_distance"]


def _gambit_like(model: Model) -> Any:
    """The Gambit robot's transitions when ``model`` speaks its states and actions (in its
    order); else None: rows of another domain have nothing to compare with."""
    learned = learn("gambit")
    dom, theirs = model.domain, learned.domain
    if (dom.states, dom.actions) != (theirs.states, theirs.actions):
        return None
    return learned.transitions


def gambit_distance(model: Model) -> dict[str, float]:
    """Per kind, the mean total-variation distance between this model's transition rows and
    the Gambit robot's (the paper's data), over the (state, action) pairs both explored;
    empty for a model of another domain."""
    gambit = _gambit_like(model)
    if gambit is None:
        return {}
    tm, dom = model.transitions, model.domain
    out = {}
    for kind in dom.kinds:
        if kind not in gambit.domain.kinds:
            continue
        ki, gi = dom.index("kind", kind), gambit.domain.index("kind", kind)
        both = tm.explored_[ki] & gambit.explored_[gi]
        if both.any():
            tv = 0.5 * np.abs(tm.probs_[ki] - gambit.probs_[gi]).sum(axis=-1)
            out[kind] = float(tv[both].mean())
    return out


def _largest_rows(model: Model, robot: str, limit: int = 4) -> str:
    """The transition rows where this robot and the Gambit differ most, as a list."""
    gambit = _gambit_like(model)
    if gambit is None:
        return ""
    tm, dom = model.transitions, model.domain
    rows = []
    for kind in dom.kinds:
        if kind not in gambit.domain.kinds:
            continue
        ki, gi = dom.index("kind", kind), gambit.domain.index("kind", kind)
        for si, state in enumerate(dom.states):
            for ai, action in enumerate(dom.actions):
                if tm.explored_[ki, si, ai] and gambit.explored_[gi, si, ai]:
                    p, g = tm.probs_[ki, si, ai], gambit.probs_[gi, si, ai]
                    tv = 0.5 * float(np.abs(p - g).sum())
                    rows.append((tv, kind, state, action, p, g))
    rows.sort(key=lambda r: -r[0])

    def fmt(p: np.ndarray) -> str:
        return ", ".join(f"{s} {v:.1f}" for s, v in zip(dom.states, p, strict=True) if v > 0)

    items = [f"<li>{k}, {a} from {s}: here {fmt(p)}; {robot} {fmt(g)} (distance {tv:.2f})</li>"
             for tv, k, s, a, p, g in rows[:limit] if tv > 0]
    return "<p>Largest differences:</p><ul>" + "".join(items) + "</ul>" if items else ""


def versus_paper(model: Model, paper: PaperTable) -> str:
    """The "predicted vs paper" account: how far this robot's rows are from the paper
    robot's (when the model speaks its states and actions)."""
    distance = gambit_distance(model)
    robot = html.escape(paper.robot, quote=False)
    return ("<h3>Predicted vs paper</h3>"
            f"<p>The paper's table comes from the {robot}'s own 10 trials per state and "
            "action; ours from this robot's exploration. Rates differ as far as the two "
            "robots' transition models differ. Mean total-variation distance between our "
            f"rows and the {robot}'s, per kind: "
            + (", ".join(f"{k} {v:.3f}" for k, v in distance.items()) or "n/a")
            + ". With 10 trials a row, even two explorations of the same robot differ by up "
            "to about 0.2 on its uncertain rows.</p>" + _largest_rows(model, robot)
            + "<p>The goal-based rates follow: where our robot is surer of its best action "
            f"than the {robot} was, predicted goal-based and interactive rates are higher.</p>"
            f"<p class=note>{html.escape(paper.note)}</p>")
