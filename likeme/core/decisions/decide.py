"""Decision: Algorithm 2 -- infer the goal, choose the MAP action, act or ask the human."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

from likeme.base.fast import assemble
from likeme.core.decisions.act_or_ask import REASONS, act_or_ask, asks
from likeme.core.decisions.inference import check_tau, goal_from_likelihood_1
from likeme.core.uncertainty.posterior import check_confidence

if TYPE_CHECKING:
    from likeme.core.learning.model import Model

__all__ = ["Decision", "decide", "REASONS"]


@dataclass(frozen=True)
class Decision:
    """One goal-based imitation decision.

    ``goal`` is ``g_MAP`` of ``goal_posterior`` (a demonstration no goal explains takes the
    goal aiming at ``final``, posterior 1; None, all-zero posterior and reason ``impossible``
    if no goal of a custom domain aims there). ``action`` is ``a_MAP`` of ``action_posterior`` =
    ``P(A | X_i=current, G=goal)``, or None when no action can reach the goal (then the
    posterior is all 0, ``p_success`` 0, reason ``impossible``). ``p_success`` is
    ``P(X_f=target(goal) | current, action)``, the mean of its exact Beta posterior;
    ``p_lower`` its lower credible bound at level ``confidence`` (both None when no
    confidence is given). ``reason``: ``confident`` (p >= tau, and p_lower >= tau with a
    confidence), ``uncertain`` (p < tau: a risky outcome), ``unsure`` (p >= tau > p_lower:
    more trials would settle it), ``impossible``, ``unexplored`` (the action was never
    tried from ``current``; its probability is the prior's), ``perception-uncertain`` (what
    the robot saw of the demonstration is flagged uncertain: it asks whatever the model
    says). ``ask_human`` is reason != confident.
    """

    kind: str
    initial: str
    final: str
    current: str
    goal: str | None
    goal_posterior: dict[str, float]
    action: str | None
    action_posterior: dict[str, float]
    p_success: float
    ask_human: bool
    reason: str
    tau: float
    p_lower: float | None = None
    confidence: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dict of every field (None -> null)."""
        return asdict(self)


def decide(model: Model, *, kind: str, initial: str, final: str, tau: float = 0.5,
           current: str | None = None, confidence: float | None = None,
           seen_sure: bool = True) -> Decision:
    """Algorithm 2 for one demonstration ``initial -> final`` of object ``kind``.

    ``current`` is the robot's object's state (default: ``initial``); the robot may face the
    object somewhere else than the human did, the goal still says where it should end.
    ``confidence`` in (0, 1): act only if the lower credible bound of the success also
    clears ``tau`` (None: the paper's rule on the mean). ``seen_sure=False``: perception
    flagged the demonstration uncertain, so the robot asks (``perception-uncertain``).
    """
    tau = check_tau(tau)
    confidence = check_confidence(confidence)
    gm = model.goals
    d = gm.domain
    k = d.index("kind", kind)
    i = d.index("state", initial)
    f = d.index("state", final)
    current = initial if current is None else current
    c = d.index("state", current)
    post, g = goal_from_likelihood_1(gm.goal_likelihood(k, i, f).tolist(), f, gm.fallback_goal_)
    goal_posterior = dict(zip(d.goal_names, post, strict=True))
    if g < 0 or not gm.reachable_[k, c, g]:
        code = act_or_ask(0.0, tau=tau, reachable=False, seen_sure=seen_sure)
        return _decision(kind, initial, final, current, None if g < 0 else d.goal_names[g],
                         goal_posterior, None, dict.fromkeys(d.actions, 0.0), 0.0, True,
                         REASONS[code], tau, None if confidence is None else 0.0, confidence)
    p = float(gm.plan_p_success_[k, c, g])
    lower = None if confidence is None else float(gm.plan_p_lower(confidence)[k, c, g])
    code = act_or_ask(p, tau=tau, explored=bool(gm.plan_explored_[k, c, g]), lower=lower,
                      seen_sure=seen_sure)
    row = gm.action_given_goal_[k, c, g]
    return _decision(
        kind, initial, final, current, d.goal_names[g], goal_posterior,
        d.actions[int(gm.plan_action_[k, c, g])],
        dict(zip(d.actions, row.tolist(), strict=True)),
        p, asks(code), REASONS[code], tau, lower, confidence)


def _decision(kind: str, initial: str, final: str, current: str, goal: str | None,
              goal_posterior: dict[str, float], action: str | None,
              action_posterior: dict[str, float], p_success: float, ask_human: bool,
              reason: str, tau: float, p_lower: float | None,
              confidence: float | None) -> Decision:
    """A :class:`Decision` of every field, without the frozen dataclass's ``__init__``
    (:func:`likeme.base.fast.assemble`: a fifth of one decision's time)."""
    return assemble(
        Decision, kind=kind, initial=initial, final=final, current=current, goal=goal,
        goal_posterior=goal_posterior, action=action, action_posterior=action_posterior,
        p_success=p_success, ask_human=ask_human, reason=reason, tau=tau, p_lower=p_lower,
        confidence=confidence)
