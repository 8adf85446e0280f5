"""The closed tidy loop: apply a rule to every object on the table, act or ask, look
again, re-plan -- one loop for ``likeme imitate --scene`` and the tidy experiment.

    from likeme.loops.tidy_loop import tidy_scene
    from likeme.loops.settings import TidySettings
    episode = tidy_scene(model, robot, rules, scene, settings=TidySettings(), seed=0)
    for step in episode.steps: print(step.name, step.what, step.seen, step.truth)

``tidy_scene`` puts the scene's objects where the person left them (their ``final``
states), infers the rule (exact posterior, :func:`likeme.core.tidying.rule_inference`), asks
"did you mean ...?" when it is not decisive (``answer`` is the person: a callable given
the question and the posterior, returning a rule name; without one the MAP rule stands),
then ``finish`` runs the loop: from the states known now, plan every open object with the
steps it has left, do the next step of the task of highest expected utility (act, or ask
the person, who then moves it), and again, until nothing is open. As in the planner's
model, an object the robot's own action left where none of its actions can bring it to
the target has failed (it is not handed to the person afterwards); one that was there
from the start is asked for.

The states the loop decides from are what the robot sees: on a robot with a camera
(``observe``), after each action or hand-over it looks at the table again
(:class:`likeme.loops.table_view.TableView`: segmentation, each object's state by the domain's
regions, its kind by the appearance model when one is given, identities kept from look
to look); on a robot without one, what its action reported (``Outcome.final_state``) or,
after asking, the state the person was asked for. Each step records its ``source``
("camera", "reported" or "person"); the robot's ground truth (``robot.state``, when it
offers the hook) is recorded beside it as ``truth`` and never drives a decision.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, replace
from typing import Any

from likeme.base.errors import FrameError
from likeme.core import Costs, Model
from likeme.core.tidying.rule_inference import RulePosterior, outcome_given_target, rule_posterior
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.core.tidying.tidy import TidyPlanner
from likeme.loops.settings import TidySettings
from likeme.loops.table_view import Look, TableView, has_camera
from likeme.loops.trial import demonstrating
from likeme.robot import Robot, true_state
from likeme.robot.boundary import checked

__all__ = ["TidyStep", "TidyEpisode", "finish", "first_look", "tidy_scene", "question",
           "rule_targets", "undoing", "SOURCES", "TidySettings", "DEFAULT_TIDY"]

#: Where a step's ``seen`` state came from: the camera, the action's report, or the
#: state the person was asked to put the object in (a robot without a camera).
SOURCES = ("camera", "reported", "person")
#: How the robot tidies unless told (likeme.loops.settings.TidySettings).
DEFAULT_TIDY = TidySettings()


@dataclass(frozen=True)
class TidyStep:
    """One step: object ``name`` (``kind``), ``what`` ("act" or "ask"), the ``action``
    (None when asking), the ``target``, the state ``seen`` afterwards, its ``source``
    (one of SOURCES), the ground ``truth`` (None without the robot's hook), and with the
    camera the kind the appearance model saw (``seen_kind``, ``kind_p``; None without a
    model) and every object's state seen (``states``)."""

    name: str
    kind: str
    what: str
    action: str | None
    target: str
    seen: str
    truth: str | None
    source: str = "reported"
    seen_kind: str | None = None
    kind_p: float | None = None
    states: Mapping[str, str] | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "what": self.what,
                "action": self.action, "target": self.target, "seen": self.seen,
                "source": self.source, "truth": self.truth, "seen_kind": self.seen_kind,
                "kind_p": self.kind_p,
                "states": None if self.states is None else dict(self.states)}


@dataclass(frozen=True)
class TidyEpisode:
    """The job: the ``posterior`` over rules, the ``question`` asked (None when decisive),
    the ``rule`` applied, ``predicted`` P(complete) of the plan at the start, the
    ``steps``, each object's ``final`` state as seen and whether every covered object is
    seen where the rule wants it (``complete``); ``truth``: the final states by the
    robot's ground truth (None without the hook), for scoring."""

    posterior: RulePosterior
    question: str | None
    rule: str | None
    predicted: float | None
    steps: tuple[TidyStep, ...]
    final: Mapping[str, str]
    complete: bool
    truth: Mapping[str, str] | None = None

    @property
    def helps(self) -> int:
        return (self.question is not None) + sum(s.what == "ask" for s in self.steps)

    def to_dict(self) -> dict[str, Any]:
        return {"rules": self.posterior.as_dict(), "question": self.question,
                "rule": self.rule, "predicted": self.predicted,
                "steps": [s.to_dict() for s in self.steps], "final": dict(self.final),
                "complete": self.complete, "helps": self.helps,
                "truth": None if self.truth is None else dict(self.truth)}


def question(post: RulePosterior) -> str | None:
    """"did you mean ...?" when the MAP rule is not decisive, else None."""
    if post.rule is None:
        return "what should I do? (no rule explains this demonstration)"
    if post.decisive:
        return None
    other = post.runner_up()
    return f"did you mean {post.rule!r}" + (f" or {other!r}?" if other else "?")


def undoing(scene: Scene, targets: Mapping[str, str]) -> list[str]:
    """Names of the objects the person moved that ``targets`` would move away from where
    the person put them (undoing a demonstrated move), in scene order."""
    return [o.name for o in scene.objects
            if o.moved and targets.get(o.name, o.final) != o.final]


def _undo_question(rule: str, scene: Scene, targets: Mapping[str, str],
                   undo: list[str]) -> str:
    """"did you mean ...?" before a rule undoes a demonstrated move: the robot never
    undoes the person's work without asking."""
    o = next(o for o in scene.objects if o.name == undo[0])
    more = f" (and {len(undo) - 1} more you moved)" if len(undo) > 1 else ""
    return (f"did you mean {rule!r}? it would move the {o.name} back from {o.final} to "
            f"{targets[o.name]}{more}")


def _truth(robot: Robot, names: Collection[str]) -> dict[str, str] | None:
    """The ground truth of ``names`` (for the record), None without the robot's hook."""
    out = {n: true_state(robot, n) for n in names}
    known = {n: v for n, v in out.items() if v is not None}
    return known if len(known) == len(out) else None


def _next(tidy: TidyPlanner, kinds: Mapping[str, str], targets: Mapping[str, str],
          now: Mapping[str, str], used: Mapping[str, int], costs: Costs) -> Any:
    """(name, plan) of the open task of highest expected utility, None when none is."""
    d = tidy.planner_.domain
    best = None
    for name in targets:
        if now[name] == targets[name] or used[name] >= costs.horizon:
            continue
        alive = tidy.planner_.alive_[d.index("kind", kinds[name]), d.index("state", now[name]),
                                     d.index("goal", targets[name])]
        if used[name] and not alive:
            continue
        left = replace(costs, horizon=costs.horizon - used[name])
        plan = tidy.planner_.plan(kind=kinds[name], current=now[name], goal=targets[name],
                                  costs=left)
        if best is None or plan.expected_utility > best[1].expected_utility:
            best = (name, plan)
    return best


def _look(view: TableView | None, **how: Any) -> Look | None:
    """A look at the table, None without a camera or when the frame is unusable (then
    the step goes by what was reported)."""
    if view is None:
        return None
    try:
        return view.look(**how)
    except FrameError:
        return None


def _seen(look: Look | None, name: str, fallback: str, fallback_source: str,
          now: dict[str, str]) -> tuple[str, str]:
    """The acted-on object's state and source; ``now`` updated from the look."""
    if look is None:
        now[name] = fallback
        return fallback, fallback_source
    for n, sighting in look.objects.items():
        if sighting.state is not None:
            now[n] = sighting.state
    state = look.objects[name].state
    if state is None:  # unseen in a domain with no state outside the table
        now[name] = fallback
        return fallback, fallback_source
    return state, "camera"


def finish(robot: Robot, tidy: TidyPlanner, kinds: Mapping[str, str],
           targets: Mapping[str, str], *, costs: Costs, motion: str,
           current: Mapping[str, str], view: TableView | None = None) -> tuple[TidyStep, ...]:
    """The closed loop (see the module) from ``current`` states; returns its steps.
    ``view``: the robot's camera on the table (None: the actions' reports)."""
    used = dict.fromkeys(targets, 0)
    now = dict(current)
    steps: list[TidyStep] = []
    while (best := _next(tidy, kinds, targets, now, used, costs)) is not None:
        name, plan = best
        if plan.ask:
            demonstrating(robot).demonstrate(name, motion=motion, target=targets[name])
            used[name], action, reported, how = costs.horizon, None, targets[name], "person"
        else:
            reported = robot.act(name, plan.action).final_state
            used[name] += 1
            action, how = plan.action, "reported"
        look = _look(view, moved={name})
        seen, source = _seen(look, name, reported, how, now)
        sighting = None if look is None else look.objects[name]
        steps.append(TidyStep(name=name, kind=kinds[name], what="act" if action else "ask",
                              action=action, target=targets[name], seen=seen,
                              truth=true_state(robot, name), source=source,
                              seen_kind=None if sighting is None else sighting.kind,
                              kind_p=None if sighting is None else sighting.kind_p,
                              states=None if look is None else dict(now)))
    return tuple(steps)


def first_look(view: TableView | None, current: Mapping[str, str]) -> dict[str, str]:
    """The states believed at the start: the camera's first look, hinted by ``current``
    (where the person left each object); ``current`` itself without a camera."""
    look = _look(view, hints=current)
    if look is None:
        return dict(current)
    return {n: s.state if s.state is not None else current[n] for n, s in look.objects.items()}


def tidy_scene(model: Model, robot: Robot, rules: RuleSet, scene: Scene, *,
               settings: TidySettings = DEFAULT_TIDY, seed: int = 0,
               answer: Callable[[str, RulePosterior], str] | None = None,
               unsure: Collection[str] = (), doubted: Collection[str] = ()) -> TidyEpisode:
    """Set the robot up with the scene's objects where they ended, infer the rule, ask when
    not decisive, finish the job (see the module), as ``settings`` say
    (likeme.loops.settings.TidySettings). ``answer``: the person's answer to the robot's
    question (None: its most probable rule stands). ``unsure``: objects whose kind the
    camera could not tell apart (``ambiguous``): the robot asks the person to put each
    where the rule wants its most probable kind, before its own work. ``doubted``: objects
    whose reading perception flagged ``uncertain`` (e.g. resting on a line between
    states): asked about likewise, even when they seem to be where the rule wants them."""
    robot = checked(robot)
    costs, appearance = settings.costs, settings.appearance
    motion = settings.motion or robot.domain.motion(lifted=True) or model.domain.motions[0]
    robot.reset({o.name: (o.kind, o.final) for o in scene.objects}, seed=seed)
    post = rule_posterior(rules, scene, outcome=outcome_given_target(
        model.transitions, horizon=costs.horizon))
    asked = question(post)
    rule = post.rule
    if asked is not None and answer is not None:
        rule = answer(asked, post)
        rules.index(rule)  # an unknown name: the error lists the rules
    kinds = {o.name: o.kind for o in scene.objects}
    if rule is None:
        current = {o.name: o.final for o in scene.objects}
        return TidyEpisode(post, asked, None, None, (), current, False,
                           _truth(robot, kinds))
    view = (TableView(robot, kinds=kinds, appearance=appearance)
            if settings.camera and has_camera(robot) else None)
    current = first_look(view, {o.name: o.final for o in scene.objects})
    tidy = TidyPlanner(model, costs=costs)
    targets = rule_targets(rules, rule, kinds)
    undo = undoing(scene, targets)
    if asked is None and undo:   # never undo a demonstrated move without asking
        asked = _undo_question(rule, scene, targets, undo)
        if answer is not None:
            rule = answer(asked, post)
            rules.index(rule)
            targets = rule_targets(rules, rule, kinds)
    predicted = tidy.plan(rules, rule, {n: (kinds[n], current[n]) for n in kinds}).p_complete
    asked_for = [n for n in scene.names if n in targets and (
        n in set(doubted) or (n in set(unsure) and current[n] != targets[n]))]
    steps: tuple[TidyStep, ...] = ()
    for name in asked_for:
        robot.demonstrate(name, motion=motion, target=targets[name])
        look = _look(view, moved={name})
        seen, source = _seen(look, name, targets[name], "person", current)
        steps += (TidyStep(name=name, kind=kinds[name], what="ask", action=None,
                           target=targets[name], seen=seen, truth=true_state(robot, name),
                           source=source),)
    rest = {n: t for n, t in targets.items() if n not in asked_for}
    steps += finish(robot, tidy, kinds, rest, costs=costs, motion=motion, current=current,
                    view=view)
    final = dict(current)
    for st in steps:
        final.update(st.states or {st.name: st.seen})
    return TidyEpisode(post, asked, rule, predicted, steps, final,
                       all(final[n] == t for n, t in targets.items()), _truth(robot, kinds))


def rule_targets(rules: RuleSet, rule: str, kinds: Mapping[str, str]) -> dict[str, str]:
    """name -> the state ``rule`` wants for each object it covers."""
    return {n: t for n, k in kinds.items() if (t := rules.target_of(rule, k)) is not None}
