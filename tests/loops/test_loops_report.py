"""What the loops report is what they did, on a domain of other names (tests/domains/lab.toml):
the episode's one decision is the one acted on (with the H-step goal posterior), a rule
never undoes a demonstrated move without asking, and every question counts as a request
for help."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from likeme.core import Costs, Model
from likeme.core.decisions.pursuit import infer_goal
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.loops.imitate import Demonstration, ImitateSettings, imitate
from likeme.loops.tidy_loop import TidySettings, tidy_scene, undoing
from likeme.spec import load_domain
from likeme.testing import ScriptedRobot

LAB = Path(__file__).parents[1] / "domains" / "lab.toml"
TRIALS = 10  # per (kind, state, action) row of the hand-made counts


def _counts(spec) -> np.ndarray:
    """Every action reaches its target, except carrying to the floor from near, which
    lands on the far half as often (a robot that is clumsy at the edge)."""
    dom = spec.domain
    counts = np.zeros(dom.shape, dtype=np.int64)
    for a, name in enumerate(dom.actions):
        counts[:, :, a, dom.index("state", spec.actions[name].target)] = TRIALS
    near, far, floor = (dom.index("state", s) for s in ("near", "far", "floor"))
    put_floor = dom.index("action", "put_floor")
    counts[:, near, put_floor, floor] = counts[:, near, put_floor, far] = TRIALS // 2
    counts[:, floor] = 0
    counts[:, floor, :, floor] = TRIALS   # nothing leaves the floor
    return counts


def test_a_rule_that_would_undo_a_demonstrated_move_is_asked_about_and_counted():
    spec = load_domain(LAB)
    counts = _counts(spec)
    model = Model.from_counts(counts, spec.domain)
    robot = ScriptedRobot(domain=spec, counts=counts)
    scene = Scene.from_dict(spec.domain, {"objects": [
        {"name": "c", "kind": "cup", "initial": "near", "final": "floor"},
        {"name": "b", "kind": "box", "initial": "near", "final": "far"}]})
    # no rule tables: one rule per goal; "floor" explains both moves best (P = 0.61 here,
    # against "far" 0.39), decisive at this threshold
    rules = RuleSet.from_dict(spec.domain, {"threshold": 0.55})
    questions = []

    def person(question, post):
        questions.append(question)
        return post.rule

    reports = TidySettings(camera=False)
    ep = tidy_scene(model, robot, rules, scene, seed=0, answer=person, settings=reports)
    assert ep.posterior.decisive and ep.rule == "floor"
    assert undoing(scene, {"c": "floor", "b": "floor"}) == ["b"]
    assert questions == [ep.question] and ep.question.startswith("did you mean 'floor'?")
    assert "box" not in ep.question and "b back from far to floor" in ep.question
    assert ep.helps == 1 + sum(s.what == "ask" for s in ep.steps) >= 1
    silent = tidy_scene(model, robot, rules, scene, seed=0, settings=reports)   # no answer
    assert silent.question == ep.question and silent.helps >= 1


def test_imitate_over_two_steps_reports_the_decision_it_acted_on():
    spec = load_domain(LAB)
    counts = _counts(spec)
    model = Model.from_counts(counts, spec.domain)
    robot = ScriptedRobot(domain=spec, counts=counts)
    costs = Costs.from_mapping({"horizon": 2}, actions=spec.domain.actions)
    shown = Demonstration(kind="box", initial="near", final="floor", motion="slide")
    ep = imitate(model, robot, demonstration=shown, settings=ImitateSettings(costs=costs),
                 seed=1)
    d, first = ep.decision, ep.steps[0]
    assert (first["do"] == "ask") == d.ask_human and first["state"] == d.current
    assert first["do"] == "ask" or first["action"] == d.action
    posterior, goal = infer_goal(model, kind="box", initial=ep.seen.initial,
                                 final=ep.seen.final, horizon=2)
    assert d.goal == goal == ep.plan["goal"] and d.goal_posterior == posterior
    assert d.reason == ep.plan["reason"]
    one = imitate(model, robot, demonstration=shown, seed=1)  # one step: the paper's, unchanged
    assert one.decision.goal_posterior == infer_goal(model, kind="box", initial=one.seen.initial,
                                                     final=one.seen.final)[0]
