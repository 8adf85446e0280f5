"""The tidy-up experiment: a person tidies part of a table, the robot infers the rule and
finishes the job with its own body, asking where its model says it would likely fail.

Each case is seeded: 3 to 5 objects of mixed kinds on the table (start states), a hidden
rule drawn from the domain's rules (by their prior) among those that leave at least two
objects out of place, and the person moves 1 to n - 1 of those n objects where the rule
wants them, one after the other; the robot watches each move through its camera
(:func:`likeme.perception.watch`). Then, for each approach:

- ``rules`` (likeme): ``P(rule | demonstration)``; when the MAP rule is not decisive the
  robot asks "did you mean ...?" (a help request; the person names the hidden rule), then
  plans every object (:class:`likeme.core.tidy.TidyPlanner`) and runs the closed loop:
  the task of highest expected utility first, act or ask, look again, re-plan;
- ``repeat``: repeat the demonstrated moves only: every untouched object of a
  demonstrated kind gets the motion the person used, toward the final state it saw
  (the trajectory baseline of Table I, per kind);
- ``goals``: per-object goals without rules: each demonstrated object's goal is inferred
  as in the paper, and untouched objects of the same kind are planned toward it.

A case is *complete* when every object ends where the hidden rule wants it. Object states
in the loop come from the robot's ground-truth hook (``robot.state``): its camera reads
each demonstration, but telling several objects apart after each of its own actions is
left to the appearance model (``likeme.perception.appearance``), not yet in this loop.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from likeme.core import Costs, DataError, Model
from likeme.core.errors import UnknownNameError
from likeme.core.pursuit import infer_goal
from likeme.core.rule_inference import outcome_given_target, rule_posterior
from likeme.core.rules import UNCOVERED, RuleSet
from likeme.core.scene import Scene, SceneObject
from likeme.core.tidy import TidyPlanner
from likeme.perception import Background, watch
from likeme.robot import true_state

STILL = "none"  # the motion perception reports for an object that did not move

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
    person moved where it was seen to end (rules only)."""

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


def _demonstrate(robot: Any, rules: RuleSet, case: TidyCase,
                 motion: str) -> tuple[Scene, dict[str, str]]:
    """The person moves each demonstrated object where the hidden rule wants it; the robot
    watches each move. Returns what it saw as a scene (untouched objects unmoved) and the
    motion it saw for each moved object."""
    robot.reset(dict(case.objects), seed=case.seed)
    background = Background.from_frames([robot.observe_background()])
    seen: dict[str, tuple[str, str]] = {}
    motions: dict[str, str] = {}
    for name in case.demonstrated:
        target = rules.target_of(case.rule, case.objects[name][0])
        frames = robot.demonstrate(name, motion=motion, target=target)
        w = watch(frames, camera=robot.camera, background=background, domain=robot.domain)
        moved = [t for t in w.objects if t.motion != STILL]
        if moved:  # one object moves per demonstration: the largest move is the person's
            seen[name] = (moved[0].initial, moved[0].final)
            motions[name] = moved[0].motion
    objs = [SceneObject(name=n, kind=k, initial=seen.get(n, (s, s))[0],
                        final=seen.get(n, (s, s))[1]) for n, (k, s) in case.objects.items()]
    return Scene.from_objects(rules.domain, objs), motions


def _truth(robot: Any, names: Sequence[str]) -> dict[str, str]:
    out = {}
    for name in names:
        s = true_state(robot, name)
        if s is None:
            raise DataError("the tidy experiment needs the robot's ground-truth hook "
                            "(robot.state(name)); see likeme.robot.GroundTruth")
        out[name] = s
    return out


def _finish(robot: Any, tidy: TidyPlanner, kinds: Mapping[str, str],
            targets: Mapping[str, str], costs: Costs, motion: str) -> tuple[int, int]:
    """The closed loop: from the states true now, plan every open object with the steps it
    has left, do the next step of the task of highest expected utility (act, or ask the
    person, who then moves it), and again, until nothing is open. As in the planner's
    model, an object the robot's own action left where none of its actions can bring it
    to the target has failed (it is not handed to the person afterwards); one that was
    there from the start is asked for. Returns (helps, actions)."""
    used = dict.fromkeys(targets, 0)
    helps = actions = 0
    d = tidy.planner_.domain
    while True:
        now = _truth(robot, list(targets))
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
            return helps, actions
        name, plan = best
        if plan.ask:
            robot.demonstrate(name, motion=motion, target=targets[name])
            helps += 1
            used[name] = costs.horizon
        else:
            robot.act(name, plan.action)
            actions += 1
            used[name] += 1


def _explaining(rules: RuleSet, scene: Scene) -> int:
    moved = scene.final != scene.initial
    aimed = rules.targets[:, scene.kinds] == scene.final[None, :]
    return int((aimed | ~moved[None, :]).all(axis=1).sum())


def _rule_targets(rules: RuleSet, rule: str, kinds: Mapping[str, str]) -> dict[str, str]:
    return {n: t for n, k in kinds.items() if (t := rules.target_of(rule, k)) is not None}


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


def _repeat(robot: Any, model: Model, scene: Scene, motions: Mapping[str, str]) -> int:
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


def run_case(model: Model, robot: Any, rules: RuleSet, case: TidyCase, *,
             approach: str = "rules", costs: Costs | None = None,
             motion: str | None = None) -> TidyRun:
    """Run ``approach`` (one of TIDY_APPROACHES) on ``case`` with ``robot`` (a Robot,
    Demonstrator and GroundTruth on the model's domain). ``motion``: how the person moves
    objects (default the domain's lifting motion)."""
    if approach not in TIDY_APPROACHES:
        raise UnknownNameError("approach", approach, TIDY_APPROACHES)
    costs = costs or Costs()
    motion = motion or robot.domain.motion(lifted=True) or model.domain.motions[0]
    scene, motions = _demonstrate(robot, rules, case, motion)
    kinds = {n: k for n, (k, _) in case.objects.items()}
    tidy = TidyPlanner(model, costs=costs)
    rule, correct, helps, predicted, actions, explaining = None, None, 0, None, 0, None
    if approach == "repeat":
        actions = _repeat(robot, model, scene, motions)
    else:
        if approach == "rules":
            post = rule_posterior(rules, scene, outcome=outcome_given_target(
                model.transitions, horizon=costs.horizon))
            rule = post.rule if post.decisive else case.rule  # asked: the person says
            helps += not post.decisive
            correct = post.rule == case.rule
            explaining = _explaining(rules, scene)
            targets = _rule_targets(rules, rule, kinds)
            now = _truth(robot, list(kinds))
            predicted = tidy.plan(rules, rule, {n: (kinds[n], now[n]) for n in kinds}).p_complete
        else:
            targets = _goal_targets(model, scene, costs)
        more_helps, actions = _finish(robot, tidy, kinds, targets, costs, motion)
        helps += more_helps
    final = _truth(robot, list(kinds))
    want = _rule_targets(rules, case.rule, kinds)
    return TidyRun(approach=approach, case=case, rule=rule, rule_correct=correct,
                   complete=all(final[n] == t for n, t in want.items()), helps=helps,
                   actions=actions, predicted=predicted, final=final, explaining=explaining)
