"""The closed tidy loop (likeme.tidy_loop) on the scripted robot: every step recorded,
the person's answer used when the robot asks, the job finished under the rule."""

from __future__ import annotations

from pathlib import Path

from likeme.core import learn
from likeme.core.rules import RuleSet
from likeme.core.scene import Scene
from likeme.testing import ScriptedRobot
from likeme.tidy_loop import tidy_scene

TIDY = Path(__file__).resolve().parents[1] / "examples" / "domains" / "tidy.toml"


def _setup():
    robot = ScriptedRobot(domain=TIDY)
    spec = robot.domain
    model = learn("gambit", domain=spec.domain)
    rules = RuleSet.from_dict(spec.domain, spec.rules)
    return robot, model, rules


def test_two_fruits_moved_left_finish_the_table() -> None:
    robot, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, [
        {"name": "p", "kind": "pear", "initial": "right", "final": "left"},
        {"name": "l", "kind": "lemon", "initial": "right", "final": "left"},
        {"name": "p2", "kind": "pear", "initial": "right"},
        {"name": "c", "kind": "chicken", "initial": "right"}])
    asked = []
    ep = tidy_scene(model, robot, rules, scene, seed=0,
                    answer=lambda q, post: asked.append(q) or "fruit_left")
    assert ep.posterior.rule in ("fruit_left", "all_left")
    assert (ep.question is None) == (not asked)
    assert ep.rule == ("fruit_left" if asked else ep.posterior.rule)
    assert "p2" in {s.name for s in ep.steps}  # the untouched pear is the robot's job
    assert all(s.truth == s.seen for s in ep.steps)
    assert ep.final == {n: robot.state(n) for n in scene.names}
    want = {n: rules.target_of(ep.rule, k) for n, k in zip(scene.names,
            (o.kind for o in scene.objects), strict=True)}
    assert ep.complete == all(ep.final[n] == t for n, t in want.items() if t is not None)
    assert ep.helps == bool(asked) + sum(s.what == "ask" for s in ep.steps)


def test_an_object_of_unsure_kind_is_asked_for() -> None:
    robot, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, [
        {"name": "p", "kind": "pear", "initial": "right", "final": "left"},
        {"name": "l", "kind": "lemon", "initial": "right", "final": "left"},
        {"name": "q", "kind": "pear", "initial": "right"}])
    ep = tidy_scene(model, robot, rules, scene, seed=1, unsure={"q"},
                    answer=lambda q, post: "fruit_left")
    assert ep.steps[0].name == "q" and ep.steps[0].what == "ask"
    assert ep.final["q"] == "left" == robot.state("q")
    assert ep.complete


def test_an_object_whose_reading_is_uncertain_is_asked_about_even_in_place() -> None:
    robot, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, [
        {"name": "p", "kind": "pear", "initial": "right", "final": "left"},
        {"name": "l", "kind": "lemon", "initial": "right", "final": "left"},
        {"name": "q", "kind": "pear", "initial": "left"}])  # seems in place already
    trusted = tidy_scene(model, robot, rules, scene, seed=1, answer=lambda q, post: "fruit_left")
    assert "q" not in {s.name for s in trusted.steps}
    ep = tidy_scene(model, robot, rules, scene, seed=1, doubted={"q"},
                    answer=lambda q, post: "fruit_left")
    assert (ep.steps[0].name, ep.steps[0].what) == ("q", "ask")
    assert ep.final["q"] == "left" == robot.state("q") and ep.complete
