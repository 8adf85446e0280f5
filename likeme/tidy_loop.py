"""The closed tidy loop: apply a rule to every object on the table, act or ask, look
again, re-plan -- one loop for ``likeme imitate --scene`` and the tidy experiment.

    from likeme.tidy_loop import tidy_scene
    episode = tidy_scene(model, robot, rules, scene, seed=0)
    for step in episode.steps: print(step.name, step.what, step.seen, step.truth)

``tidy_scene`` puts the scene's objects where the person left them (their ``final``
states), infers the rule (exact posterior, :func:`likeme.core.rule_inference`), asks
"did you mean ...?" when it is not decisive (``answer`` is the person: a callable given
the question and the posterior, returning a rule name; without one the MAP rule stands),
then ``finish`` runs the loop: from the states known now, plan every open object with the
steps it has left, do the next step of the task of highest expected utility (act, or ask
the person, who then moves it), and again, until nothing is open. As in the planner's
model, an object the robot's own action left where none of its actions can bring it to
the target has failed (it is not handed to the person afterwards); one that was there
from the start is asked for. The states come from the robot's ground-truth hook when it
has one (``robot.state``), else from what its actions report (``Outcome.final_state``).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, replace
from typing import Any

from likeme.core import Costs, Model
from likeme.core.rule_inference import RulePosterior, outcome_given_target, rule_posterior
from likeme.core.rules import RuleSet
from likeme.core.scene import Scene
from likeme.core.tidy import TidyPlanner
from likeme.robot import true_state

__all__ = ["TidyStep", "TidyEpisode", "finish", "tidy_scene", "question"]


@dataclass(frozen=True)
class TidyStep:
    """One step: object ``name`` (``kind``), ``what`` ("act" or "ask"), the ``action``
    (None when asking), the ``target``, the state ``seen`` afterwards and the ground
    ``truth`` (None without the robot's hook)."""

    name: str
    kind: str
    what: str
    action: str | None
    target: str
    seen: str
    truth: str | None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "what": self.what,
                "action": self.action, "target": self.target, "seen": self.seen,
                "truth": self.truth}


@dataclass(frozen=True)
class TidyEpisode:
    """The job: the ``posterior`` over rules, the ``question`` asked (None when decisive),
    the ``rule`` applied, ``predicted`` P(complete) of the plan at the start, the
    ``steps``, each object's ``final`` state and whether every covered object ends where
    the rule wants it (``complete``)."""

    posterior: RulePosterior
    question: str | None
    rule: str | None
    predicted: float | None
    steps: tuple[TidyStep, ...]
    final: Mapping[str, str]
    complete: bool

    @property
    def helps(self) -> int:
        return (self.question is not None) + sum(s.what == "ask" for s in self.steps)

    def to_dict(self) -> dict[str, Any]:
        return {"rules": self.posterior.as_dict(), "question": self.question,
                "rule": self.rule, "predicted": self.predicted,
                "steps": [s.to_dict() for s in self.steps], "final": dict(self.final),
                "complete": self.complete, "helps": self.helps}


def question(post: RulePosterior) -> str | None:
    """"did you mean ...?" when the MAP rule is not decisive, else None."""
    if post.rule is None:
        return "what should I do? (no rule explains this demonstration)"
    if post.decisive:
        return None
    other = post.runner_up()
    return f"did you mean {post.rule!r}" + (f" or {other!r}?" if other else "?")


def _states(robot: Any, known: Mapping[str, str]) -> dict[str, str]:
    return {n: true_state(robot, n) or s for n, s in known.items()}


def finish(robot: Any, tidy: TidyPlanner, kinds: Mapping[str, str],
           targets: Mapping[str, str], *, costs: Costs, motion: str,
           current: Mapping[str, str]) -> tuple[TidyStep, ...]:
    """The closed loop (see the module) from ``current`` states; returns its steps."""
    used = dict.fromkeys(targets, 0)
    seen = {n: current[n] for n in targets}
    steps: list[TidyStep] = []
    d = tidy.planner_.domain
    while True:
        now = _states(robot, seen)
        best = None
        for name in targets:
            if now[name] == targets[name] or used[name] >= costs.horizon:
                continue
            alive = tidy.planner_.alive_[d.index("kind", kinds[name]),
                                         d.index("state", now[name]),
                                         d.index("goal", targets[name])]
            if used[name] and not alive:
                continue
            left = replace(costs, horizon=costs.horizon - used[name])
            plan = tidy.planner_.plan(kind=kinds[name], current=now[name], goal=targets[name],
                                      costs=left)
            if best is None or plan.expected_utility > best[1].expected_utility:
                best = (name, plan)
        if best is None:
            return tuple(steps)
        name, plan = best
        if plan.ask:
            robot.demonstrate(name, motion=motion, target=targets[name])
            seen[name], used[name], action = targets[name], costs.horizon, None
        else:
            seen[name] = robot.act(name, plan.action).final_state
            used[name] += 1
            action = plan.action
        steps.append(TidyStep(name=name, kind=kinds[name], what="act" if action else "ask",
                              action=action, target=targets[name], seen=seen[name],
                              truth=true_state(robot, name)))


def tidy_scene(model: Model, robot: Any, rules: RuleSet, scene: Scene, *,
               costs: Costs | None = None, motion: str | None = None, seed: int = 0,
               answer: Callable[[str, RulePosterior], str] | None = None,
               unsure: Collection[str] = (), doubted: Collection[str] = ()) -> TidyEpisode:
    """Set the robot up with the scene's objects where they ended, infer the rule, ask when
    not decisive, finish the job (see the module). ``unsure``: objects whose kind the
    camera could not tell apart (``ambiguous``): the robot asks the person to put each
    where the rule wants its most probable kind, before its own work. ``doubted``: objects
    whose reading perception flagged ``uncertain`` (e.g. resting on a line between
    states): asked about likewise, even when they seem to be where the rule wants them."""
    costs = costs or Costs()
    motion = motion or robot.domain.motion(lifted=True) or model.domain.motions[0]
    robot.reset({o.name: (o.kind, o.final) for o in scene.objects}, seed=seed)
    post = rule_posterior(rules, scene, outcome=outcome_given_target(
        model.transitions, horizon=costs.horizon))
    asked = question(post)
    rule = post.rule
    if asked is not None and answer is not None:
        rule = answer(asked, post)
        rules.index(rule)  # an unknown name: the error lists the rules
    kinds = {o.name: o.kind for o in scene.objects}
    current = {o.name: o.final for o in scene.objects}
    if rule is None:
        return TidyEpisode(post, asked, None, None, (), current, False)
    tidy = TidyPlanner(model, costs=costs)
    targets = rule_targets(rules, rule, kinds)
    predicted = tidy.plan(rules, rule, {n: (kinds[n], current[n]) for n in kinds}).p_complete
    asked_for = [n for n in scene.names if n in targets and (
        n in set(doubted) or (n in set(unsure) and current[n] != targets[n]))]
    steps: tuple[TidyStep, ...] = ()
    for name in asked_for:
        robot.demonstrate(name, motion=motion, target=targets[name])
        current[name] = targets[name]
        steps += (TidyStep(name=name, kind=kinds[name], what="ask", action=None,
                           target=targets[name], seen=targets[name],
                           truth=true_state(robot, name)),)
    rest = {n: t for n, t in targets.items() if n not in asked_for}
    steps += finish(robot, tidy, kinds, rest, costs=costs, motion=motion, current=current)
    final = _states(robot, {**current, **{s.name: s.seen for s in steps}})
    return TidyEpisode(post, asked, rule, predicted, steps, final,
                       all(final[n] == t for n, t in targets.items()))


def rule_targets(rules: RuleSet, rule: str, kinds: Mapping[str, str]) -> dict[str, str]:
    """name -> the state ``rule`` wants for each object it covers."""
    return {n: t for n, k in kinds.items() if (t := rules.target_of(rule, k)) is not None}
