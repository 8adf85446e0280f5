"""Table I: hypothetical success rates of trajectory, goal-based and interactive imitation.

For each kind and demonstration motion, the mean over the interesting demonstrations
(start in ``domain.start_states``, end in another state) of the model's predicted success:

- ``trajectory``: the robot repeats the demonstrated motion toward the final state
  (``domain.mimic(motion, final)``, e.g. ``push_left``), success ``P(x_f | x_i, that action)``;
  a domain where no action mimics a motion toward a demonstration's final state is refused
  (:func:`check_mimic` names the ``[mimic]`` entry to add);
- ``goal_based``: the decided action ``a_MAP`` (Algorithm 2), success ``p_success``;
- ``interactive``: as goal-based, but a demonstration where the robot asks the human counts
  as success 1 (the human does it).

Goal-based decisions depend only on (initial, final), not on the motion the human used,
so ``goal_based`` and ``interactive`` are the same for ``place`` and ``push``. On the
Gambit robot's counts this reproduces the paper's Table I in 17 of 18 cells; the paper
prints 0.725 for pear / push / interactive, where the method gives 0.825 -- the value of
pear / place / interactive, which by the above it must equal. Pear's goal-based
successes are 1.0, 0.7, 0.4 and 0.6 (left->right, left->off_table, right->left,
right->off_table; mean 0.675); only right->left (push_left, p = 0.4 < 0.5) asks, so
interactive = (1.0 + 0.7 + 1 + 0.6) / 4 = 0.825 for either motion.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from likeme.base.errors import DomainError
from likeme.core.domain import Domain

if TYPE_CHECKING:
    from likeme.core.learning.model import Model

__all__ = ["evaluate", "demonstrations", "check_mimic", "unmimicked", "APPROACHES"]

APPROACHES = ("trajectory", "goal_based", "interactive")


def demonstrations(domain: Domain) -> list[tuple[str, str]]:
    """The interesting demonstrations ``(initial, final)``: start in ``start_states``,
    end in another state; in domain order."""
    return [(i, f) for i in domain.start_states for f in domain.states if f != i]


def unmimicked(domain: Domain) -> list[tuple[str, str]]:
    """``(motion, final)`` of every motion and demonstration final state that no action
    mimics (the trajectory baseline could not repeat it), in domain order."""
    finals = dict.fromkeys(f for _, f in demonstrations(domain))
    out = []
    for motion in domain.motions:
        for final in finals:
            try:
                domain.mimic(motion=motion, final=final)
            except DomainError:
                out.append((motion, final))
    return out


def check_mimic(domain: Domain, *, where: str = "domain") -> None:
    """DomainError naming the first motion and final state no action mimics, and the
    ``[mimic]`` entry that would fix it; nothing when every one is mimicked."""
    missing = unmimicked(domain)
    if not missing:
        return
    motion, final = missing[0]
    more = f" ({len(missing) - 1} more pair(s) like it)" if len(missing) > 1 else ""
    raise DomainError(f"{where}: no action mimics motion {motion!r} toward {final!r}{more}; "
                      "the trajectory baseline repeats the demonstrated motion: add "
                      f"[mimic.{motion}] {final} = \"ACTION\" to the domain file, ACTION one "
                      f"of: {', '.join(domain.actions)}")


def _mimic_index(domain: Domain, motion: str, final: str) -> int:
    return domain.index("action", domain.mimic(motion=motion, final=final))


def evaluate(model: Model, *, tau: float = 0.5,
             confidence: float | None = None) -> dict[str, dict[str, dict[str, float]]]:
    """``{kind: {motion: {"trajectory", "goal_based", "interactive"}}}`` at threshold ``tau``
    (the paper's "hypothetical success rate"); empty per kind if there is no demonstration.
    ``confidence``: interactive also asks when the lower credible bound is below ``tau``."""
    d = model.domain
    check_mimic(d, where="evaluate")
    batch = model.goals.decide_all(tau=tau, confidence=confidence)
    demos = demonstrations(d)
    probs = model.transitions.probs_
    p_goal = batch.at_initial("p_success")  # (K, S_i, S_f)
    ask = batch.at_initial("ask_human")
    out: dict[str, dict[str, dict[str, float]]] = {}
    if not demos:
        return {kind: {} for kind in d.kinds}
    ii = np.array([d.index("state", i) for i, _ in demos])
    ff = np.array([d.index("state", f) for _, f in demos])
    goal_based = p_goal[:, ii, ff]  # (K, n_demos)
    interactive = np.where(ask[:, ii, ff], 1.0, goal_based)
    for k, kind in enumerate(d.kinds):
        out[kind] = {}
        for motion in d.motions:
            aa = np.array([_mimic_index(d, motion, f) for _, f in demos])
            traj = probs[k, ii, aa, ff]
            out[kind][motion] = {"trajectory": float(traj.mean()),
                                 "goal_based": float(goal_based[k].mean()),
                                 "interactive": float(interactive[k].mean())}
    return out
