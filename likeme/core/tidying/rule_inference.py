"""P(rule | demonstration): the rule behind a tidy-up, inferred "like me".

The person is modelled with the robot's own model, as the paper does for one object.
Under a rule ``r``, independently for every object ``n`` of kind ``k`` that starts in
``x_i``:

- if ``r`` covers ``k`` (target ``t``), the person acts on it with probability ``p_act``,
  pursuing ``t`` the way the robot would: the object ends in ``x_f`` with
  ``L(x_f | x_i, t) = Σ_a P(a | x_i, X_f=t) P(x_f | x_i, a)`` (Fig. 2d's likelihood);
  otherwise it stays where it was;
- if ``r`` does not cover ``k``, a stray move (probability ``p_stray``) puts it in any
  state with equal chance; otherwise it stays.

So the factor of an object is ``(1 - p_act)[x_f = x_i] + p_act L(x_f | x_i, t)`` when
covered and ``(1 - p_stray)[x_f = x_i] + p_stray / n_states`` when not, and

    P(r | scene) ∝ P(r) Π_n factor(r, n),

exact by enumeration (the rule set is finite). What the person did *not* do counts: an
untouched object that already satisfies ``r`` keeps ``L(x_i | x_i, t)`` large, evidence
for ``r``; an untouched object that violates ``r`` has only ``1 - p_act``, weak evidence
against it (the person may not have finished). With one moved object and the default
rules (one per goal) the posterior is exactly the paper's ``P(G | x_i, x_f)``.

A scene no rule explains (every product 0) takes, like the paper's unexplained
demonstration, the first rule that puts the most moved objects where they ended, with
posterior 1 (all 0 and no rule if none puts any there).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from likeme.core.decisions.inference import argmax_first
from likeme.core.decisions.pursuit import pursuit_likelihood
from likeme.core.learning.transitions import TransitionModel
from likeme.core.tidying.rules import UNCOVERED, RuleSet
from likeme.core.tidying.scene import Scene

__all__ = ["RulePosterior", "outcome_given_target", "rule_posterior", "satisfied"]


def outcome_given_target(transitions: TransitionModel, *, horizon: int = 1) -> np.ndarray:
    """``L[k, i, f, t]``: P(an object of kind k that starts in i ends in f | it is pursued
    toward state t the way the robot would, for up to ``horizon`` steps), ``(n_kinds,
    n_states, n_states, n_states)`` (:func:`likeme.core.decisions.pursuit.pursuit_likelihood` with
    one target per state). At ``horizon=1`` it is Fig. 2d's
    ``Σ_a P(a | x_i, X_f=t) P(x_f | x_i, a)``; a start from which nothing reaches ``t``
    has ``L[k, i, :, t] = 0``."""
    probs = transitions.probs_
    return pursuit_likelihood(probs, np.arange(probs.shape[-1]), horizon)


def satisfied(rules: RuleSet, kinds: np.ndarray, states: np.ndarray) -> np.ndarray:
    """``(n_rules, n_objects)`` bool: the object (kind, state) satisfies the rule (an
    uncovered kind always does)."""
    t = rules.targets[:, kinds]
    return (t == UNCOVERED) | (t == states[None, :])


@dataclass(frozen=True)
class RulePosterior:
    """``P(rule | scene)`` over a rule set.

    names      rule names
    probs      (n_rules,) posterior, sums to 1
    rule       the MAP rule (ties: the earlier); None if the scene is unexplained and no
               rule aims any moved object where it ended
    p          its posterior (0 without a rule)
    decisive   ``p >= threshold``: apply it; else ask "did you mean ...?"
    explained  some rule gives the scene a nonzero likelihood
    """

    names: tuple[str, ...]
    probs: np.ndarray
    rule: str | None
    p: float
    decisive: bool
    explained: bool

    def as_dict(self) -> dict[str, float]:
        return {n: float(p) for n, p in zip(self.names, self.probs, strict=True)}

    def runner_up(self) -> str | None:
        """The second most probable rule (for "did you mean A or B?"), None if one rule."""
        if len(self.names) < 2:
            return None
        order = np.argsort(-self.probs, kind="stable")
        return self.names[int(order[1])]


def _factors(rules: RuleSet, outcome: np.ndarray, scene: Scene) -> np.ndarray:
    k, i, f = scene.kinds, scene.initial, scene.final
    t = rules.targets[:, k]  # (R, N)
    stayed = (f == i)[None, :]
    lik = outcome[k[None, :], i[None, :], f[None, :], np.where(t == UNCOVERED, 0, t)]
    n_states = outcome.shape[1]
    covered = (1.0 - rules.p_act) * stayed + rules.p_act * lik
    stray = (1.0 - rules.p_stray) * stayed + rules.p_stray / n_states
    return np.where(t == UNCOVERED, stray, covered)


def rule_posterior(rules: RuleSet, scene: Scene, *, outcome: np.ndarray) -> RulePosterior:
    """``P(rule | scene)`` (see the module docstring). ``outcome`` is
    :func:`outcome_given_target` of the robot's model (or an H-step policy's outcome
    distribution of the same shape)."""
    factors = _factors(rules, outcome, scene)
    with np.errstate(divide="ignore"):
        logw = np.log(rules.prior) + np.log(factors).sum(axis=1)
    explained = bool(np.isfinite(logw).any())
    if explained:
        w = np.exp(logw - logw.max())
        probs = w / w.sum()
    else:
        moved = scene.final != scene.initial
        aimed = rules.targets[:, scene.kinds] == scene.final[None, :]
        score = (aimed & moved[None, :]).sum(axis=1).astype(float)
        probs = np.zeros(len(rules))
        if score.max() > 0:
            probs[int(argmax_first(score))] = 1.0
    best = int(argmax_first(probs)) if probs.any() else None
    p = float(probs[best]) if best is not None else 0.0
    probs.setflags(write=False)
    return RulePosterior(names=rules.names, probs=probs,
                         rule=None if best is None else rules.names[best], p=p,
                         decisive=best is not None and p >= rules.threshold,
                         explained=explained)
