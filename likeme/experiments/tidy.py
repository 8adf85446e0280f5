"""The tidy-up experiment: a person tidies part of a table, the robot infers the rule and
finishes the job with its own body, asking where its model says it would likely fail.

Each case is seeded: 3 to 5 objects of mixed kinds on the table (start states), a hidden
rule drawn from the domain's rules (by their prior) among those that leave at least two
objects out of place, and the person moves 1 to n - 1 of those n objects where the rule
wants them, one after the other; the robot watches each move through its camera
(:func:`likeme.perception.watch`). Then, for each approach:

- ``rules`` (likeme): ``P(rule | demonstration)``; when the MAP rule is not decisive the
  robot asks "did you mean ...?" (a help request; the person names the hidden rule), then
  plans every object (:class:`likeme.core.tidying.tidy.TidyPlanner`) and runs the closed loop:
  the task of highest expected utility first, act or ask, look again, re-plan;
- ``repeat``: repeat the demonstrated moves only: every untouched object of a
  demonstrated kind gets the motion the person used, toward the final state it saw
  (the trajectory baseline of Table I, per kind);
- ``goals``: per-object goals without rules: each demonstrated object's goal is inferred
  as in the paper, and untouched objects of the same kind are planned toward it.

A case is *complete* when every object ends where the hidden rule wants it, by the
robot's ground truth (``robot.state``: the scorer's, never the robot's). What the robot
decides from is what its camera sees: the person's moves are one recording, watched by
:func:`likeme.perception.scene_watch.watch_scene` (every move, each object's initial and
final state and, with an appearance model, its kind), and after each of its own actions
the loop looks at the table again (:class:`likeme.loops.table_view.TableView`). The closed
loop itself is :func:`likeme.loops.tidy_loop.finish`, the one ``likeme imitate --scene`` runs.

The robot acts on objects by name (the ``Robot`` protocol), so what was watched is
matched to the names: the i-th move seen is the i-th object the person was asked to
move, and an object seen untouched is matched to an untouched one of the kind and state
seen (same-kind, same-state objects are interchangeable for the rule and the plan).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from likeme.base.errors import UnknownNameError
from likeme.core import Costs, DataError, Model
from likeme.core.decisions.pursuit import infer_goal
from likeme.core.tidying.rule_inference import outcome_given_target, rule_posterior
from likeme.core.tidying.rules import UNCOVERED, RuleSet
from likeme.core.tidying.scene import Scene, SceneObject
from likeme.core.tidying.tidy import TidyPlanner
from likeme.experiments.frame_list import FrameList
from likeme.loops.table_view import TableView, has_camera
from likeme.loops.tidy_loop import finish, first_look, rule_targets, undoing
from likeme.loops.trial import demonstrating
from likeme.perception.appearance import AppearanceModel
from likeme.perception.scene_watch import SceneWatch, join_demonstrations, watch_scene
from likeme.robot import Robot, true_state

__all__ = ["TidyCase", "TidyRun", "TIDY_APPROACHES", "tidy_cases", "run_case"]

TIDY_APPROACHES = ("rules", "repeat", "goals")
#: Objects on the table in a case (the issue's 3 to 5).
MIN_OBJECTS, MAX_OBJECTS = 3, 5
#: Draws of a scene before a case gives up finding one with two objects out of place.
_MAX_DRAWS = 200


@dataclass(frozen=True)
class TidyCase:
    """A seeded case: ``objects`` name -> (kind, start state), the hidden ``rule``, and
    the names the person moves (``demonstrated``, in order)."""

    seed: int
    objects: Mapping[str, tuple[str, str]]
    rule: str
    demonstrated: tuple[str, ...]


@dataclass(frozen=True)
class TidyRun:
    """One approach on one case: the rule it went by (``None`` for the baselines), whether
    it was the hidden one, ``complete``, ``helps`` (requests: "did you mean", and objects
    handed to the person), the robot's own ``actions``, the ``predicted`` P(complete)
    from the plan at the start, and ``explaining``: how many rules put every object the
    person moved where it was seen to end (rules only); ``sources``: how many steps'
    states came from each source (``likeme.loops.tidy_loop.SOURCES``); ``disagreements``: steps
    whose state seen differs from the ground truth (recorded, never used)."""

    approach: str
    case: TidyCase
    rule: str | None
    rule_correct: bool | None
    complete: bool
    helps: int
    actions: int
    predicted: float | None
    final: Mapping[str, str] = field(default_factory=dict)
    explaining: int | None = None
    sources: Mapping[str, int] = field(default_factory=dict)
    disagreements: int = 0


def _out_of_place(rules: RuleSet, r: int, objects: Mapping[str, tuple[str, str]]) -> list[str]:
    d = rules.domain
    out = []
    for name, (kind, state) in objects.items():
        t = int(rules.targets[r, d.index("kind", kind)])
        if t != UNCOVERED and d.states[t] != state:
            out.append(name)
    return out


def tidy_cases(rules: RuleSet, *, n_cases: int, seed: int,
               start_states: Sequence[str] | None = None) -> list[TidyCase]:
    """``n_cases`` seeded cases (the same seed, the same cases)."""
    d = rules.domain
    starts = tuple(start_states or d.start_states)
    cases = []
    for j in range(n_cases):
        rng = np.random.default_rng([seed, j])
        for _ in range(_MAX_DRAWS):
            n = int(rng.integers(MIN_OBJECTS, MAX_OBJECTS + 1))
            objects = {f"o{i}": (str(rng.choice(d.kinds)), str(rng.choice(starts)))
                       for i in range(n)}
            r = int(rng.choice(len(rules), p=rules.prior))
            todo = _out_of_place(rules, r, objects)
            if len(todo) >= 2:
                break
        else:
            raise DataError(f"tidy: no scene of {MIN_OBJECTS}-{MAX_OBJECTS} objects leaves "
                            f"two out of place under the rules {', '.join(rules.names)}")
        m = int(rng.integers(1, len(todo)))
        shown = tuple(str(x) for x in rng.permutation(todo)[:m])
        cases.append(TidyCase(seed=int(seed * 100_003 + j), objects=objects,
                              rule=rules.names[r], demonstrated=shown))
    return cases


def _demonstrate(robot: Robot, rules: RuleSet, case: TidyCase, motion: str,
                 appearance: AppearanceModel | None) -> tuple[Scene, dict[str, str]]:
    """The person moves each demonstrated object where the hidden rule wants it, one
    after the other, in one recording; the robot watches it. Returns what it saw as a
    scene (named as in the module) and the motion it saw for each moved object."""
    robot.reset(dict(case.objects), seed=case.seed)
    empty = robot.observe_background()
    parts = []
    for name in case.demonstrated:
        target = rules.target_of(case.rule, case.objects[name][0])
        assert target is not None  # a case demonstrates only objects its rule covers
        parts.append(demonstrating(robot).demonstrate(name, motion=motion, target=target))
    camera = replace(robot.camera, max_objects=max(robot.camera.max_objects,
                                                   len(case.objects)))
    seen = watch_scene(FrameList(camera, empty, join_demonstrations(parts)),
                       appearance=appearance, domain=robot.domain)
    named = _names(seen, case, appearance is not None)
    objs = [SceneObject(name=n, kind=k, initial=i, final=f)
            for n, (k, i, f, _) in named.items()]
    return Scene.from_objects(rules.domain, objs), {n: m for n, (*_, m) in named.items()}


def _names(seen: SceneWatch, case: TidyCase,
           looks: bool) -> dict[str, tuple[str, str, str, str]]:
    """name -> (kind seen, initial, final, motion) of the objects watched (see the
    module); without an appearance model the kind is the case's."""
    out: dict[str, tuple[str, str, str, str]] = {}
    moved = list(seen.moves)
    for obj, name in zip(moved, case.demonstrated, strict=False):
        out[name] = _row(obj, case.objects[name][0], looks)
    taken = {id(o) for o in moved[:len(out)]}
    rest = [o for o in seen.objects if id(o) not in taken]
    free = [n for n in case.objects if n not in out]
    for obj in rest:
        row = _row(obj, None, looks)
        fits = [n for n in free if (not looks or case.objects[n][0] == row[0])
                and case.objects[n][1] == row[1]] or free
        if fits:
            name = fits[0]
            free.remove(name)
            out[name] = _row(obj, case.objects[name][0], looks)
    return {n: out[n] for n in case.objects if n in out}


def _row(obj: Any, kind: str | None, looks: bool) -> tuple[str, str, str, str]:
    k = obj.guess.kind if looks and obj.guess is not None else kind
    return (k or "", obj.track.initial, obj.end, obj.motion)


def _truth(robot: Robot, names: Sequence[str]) -> dict[str, str]:
    out = {}
    for name in names:
        s = true_state(robot, name)
        if s is None:
            raise DataError("the tidy experiment needs the robot's ground-truth hook "
                            "(robot.state(name)); see likeme.robot.GroundTruth")
        out[name] = s
    return out


def _explaining(rules: RuleSet, scene: Scene) -> int:
    moved = scene.final != scene.initial
    aimed = rules.targets[:, scene.kinds] == scene.final[None, :]
    return int((aimed | ~moved[None, :]).all(axis=1).sum())


def _goal_targets(model: Model, scene: Scene, costs: Costs) -> dict[str, str]:
    """Per-object goals without rules: each moved object's inferred goal, given to every
    object of its kind (the first demonstrated object of a kind decides)."""
    by_kind: dict[str, str] = {}
    for o in scene.objects:
        if o.moved and o.kind not in by_kind:
            _, goal = infer_goal(model, kind=o.kind, initial=o.initial, final=o.final,
                                 horizon=costs.horizon)
            if goal is not None:
                by_kind[o.kind] = model.domain.goals[goal]
    return {o.name: by_kind[o.kind] for o in scene.objects if o.kind in by_kind}


def _repeat(robot: Robot, model: Model, scene: Scene, motions: Mapping[str, str]) -> int:
    """Repeat the demonstrated moves only: every untouched object of a demonstrated kind
    gets the motion seen, toward the final state seen. Returns the actions run."""
    d = model.domain
    moves: dict[str, tuple[str, str]] = {}
    for o in scene.objects:
        if o.moved and o.kind not in moves and o.name in motions:
            moves[o.kind] = (motions[o.name], o.final)
    n = 0
    for o in scene.objects:
        if not o.moved and o.kind in moves and moves[o.kind][0] in d.motions:
            robot.act(o.name, d.mimic(motion=moves[o.kind][0], final=moves[o.kind][1]))
            n += 1
    return n


def run_case(model: Model, robot: Robot, rules: RuleSet, case: TidyCase, *,
             approach: str = "rules", costs: Costs | None = None,
             motion: str | None = None, appearance: AppearanceModel | None = None) -> TidyRun:
    """Run ``approach`` (one of TIDY_APPROACHES) on ``case`` with ``robot`` (a Robot,
    Demonstrator and GroundTruth on the model's domain). ``motion``: how the person moves
    objects (default the domain's lifting motion); ``appearance``: the kinds' looks (None:
    the robot is told each object's kind)."""
    if approach not in TIDY_APPROACHES:
        raise UnknownNameError("approach", approach, TIDY_APPROACHES)
    costs = costs or Costs()
    motion = motion or robot.domain.motion(lifted=True) or model.domain.motions[0]
    scene, motions = _demonstrate(robot, rules, case, motion, appearance)
    kinds = {o.name: o.kind for o in scene.objects}
    tidy = TidyPlanner(model, costs=costs)
    rule, correct, helps, predicted, actions, explaining = None, None, 0, None, 0, None
    sources: dict[str, int] = {}
    wrong = 0
    if approach == "repeat":
        actions = _repeat(robot, model, scene, motions)
    else:
        view = (TableView(robot, kinds=kinds, appearance=appearance)
                if has_camera(robot) else None)
        now = first_look(view, {o.name: o.final for o in scene.objects})
        if approach == "rules":
            post = rule_posterior(rules, scene, outcome=outcome_given_target(
                model.transitions, horizon=costs.horizon))
            # asked: the person says (a decisive posterior has a rule: p > 0)
            rule = post.rule if post.decisive and post.rule is not None else case.rule
            targets = rule_targets(rules, rule, kinds)
            asks = not post.decisive or bool(undoing(scene, targets))  # never undo unasked
            rule, helps = (case.rule if asks else rule), helps + asks
            correct = post.rule == case.rule
            explaining = _explaining(rules, scene)
            targets = rule_targets(rules, rule, kinds)
            predicted = tidy.plan(rules, rule, {n: (kinds[n], now[n]) for n in kinds}).p_complete
        else:
            targets = _goal_targets(model, scene, costs)
        steps = finish(robot, tidy, kinds, targets, costs=costs, motion=motion,
                       current=now, view=view)
        helps += sum(st.what == "ask" for st in steps)
        actions = sum(st.what == "act" for st in steps)
        sources = dict(Counter(st.source for st in steps))
        wrong = sum(st.truth is not None and st.truth != st.seen for st in steps)
    final = _truth(robot, list(case.objects))
    want = rule_targets(rules, case.rule, {n: k for n, (k, _) in case.objects.items()})
    return TidyRun(approach=approach, case=case, rule=rule, rule_correct=correct,
                   complete=all(final[n] == t for n, t in want.items()), helps=helps,
                   actions=actions, predicted=predicted, final=final, explaining=explaining,
                   sources=sources, disagreements=wrong)
