"""The closed tidy loop (likeme.loops.tidy_loop) on the scripted robot: every step recorded,
the person's answer used when the robot asks, the job finished under the rule."""

from __future__ import annotations

from pathlib import Path

from likeme.core import learn
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.loops.tidy_loop import TidySettings, tidy_scene
from likeme.testing import ScriptedRobot

TIDY = Path(__file__).resolve().parents[2] / "examples" / "domains" / "tidy.toml"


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


SCENE = [{"name": "p", "kind": "pear", "initial": "right", "final": "left"},
         {"name": "l", "kind": "lemon", "initial": "right", "final": "left"},
         {"name": "p2", "kind": "pear", "initial": "right"},
         {"name": "l2", "kind": "lemon", "initial": "right"},
         {"name": "c", "kind": "chicken", "initial": "left"}]


class _LyingTruth(ScriptedRobot):
    """Ground truth that always says "right": it must change nothing the loop decides."""

    def state(self, name: str) -> str:
        return "right"


class _Blind:
    """A robot without a camera: only the arm, the person and the truth."""

    def __init__(self) -> None:
        self._inner = ScriptedRobot(domain=TIDY)
        self.domain = self._inner.domain

    def reset(self, objects, *, seed=None):
        self._inner.reset(objects, seed=seed)

    def act(self, name, action):
        return self._inner.act(name, action)

    def demonstrate(self, name, *, motion, target):
        return self._inner.demonstrate(name, motion=motion, target=target)

    def state(self, name):
        return self._inner.state(name)


def _looks():
    from likeme.loops.explore.appearance_trials import fit_appearance

    return fit_appearance(ScriptedRobot(domain=TIDY), trials=2, seed=4)


def test_the_loop_sees_through_the_camera_and_never_by_ground_truth() -> None:
    robot, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, SCENE)
    looks = _looks()
    ep = tidy_scene(model, robot, rules, scene, seed=2, settings=TidySettings(appearance=looks),
                    answer=lambda q, post: "fruit_left")
    assert ep.steps and all(s.source == "camera" for s in ep.steps)
    assert all(s.seen == s.truth for s in ep.steps)  # the ray-caster's camera reads right
    for s in ep.steps:  # the appearance model names the object acted on
        assert s.seen_kind == s.kind and s.kind_p > 0.9
        assert set(s.states) == set(scene.names)
    assert ep.truth == {n: robot.state(n) for n in scene.names} == dict(ep.final)
    liar = _LyingTruth(domain=TIDY)
    again = tidy_scene(model, liar, rules, scene, seed=2,
                       settings=TidySettings(appearance=looks),
                       answer=lambda q, post: "fruit_left")
    strip = [(s.name, s.what, s.action, s.seen, s.source) for s in ep.steps]
    assert [(s.name, s.what, s.action, s.seen, s.source) for s in again.steps] == strip
    assert dict(again.final) == dict(ep.final) and again.truth != ep.truth


def test_without_a_camera_the_loop_goes_by_what_actions_report() -> None:
    _, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, SCENE)
    blind = _Blind()
    ep = tidy_scene(model, blind, rules, scene, seed=2, answer=lambda q, post: "fruit_left")
    assert ep.steps
    assert {s.source for s in ep.steps} <= {"reported", "person"}
    assert all((s.source == "person") == (s.what == "ask") for s in ep.steps)
    assert all(s.states is None and s.seen_kind is None for s in ep.steps)
    assert all(s.seen == s.truth for s in ep.steps)  # the scripted arm reports the truth


class _BadFrames(ScriptedRobot):
    """A camera whose frames after the first are unusable (a real camera's glitch)."""

    looks = 0

    def observe(self):
        _BadFrames.looks += 1
        frame = super().observe()
        if _BadFrames.looks == 1:
            return frame
        from dataclasses import replace

        return replace(frame, depth=frame.depth[:, :10])  # not the camera's size


def test_an_unusable_frame_falls_back_to_what_was_reported() -> None:
    _, model, rules = _setup()
    scene = Scene.from_objects(rules.domain, SCENE)
    ep = tidy_scene(model, _BadFrames(domain=TIDY), rules, scene, seed=2,
                    answer=lambda q, post: "fruit_left")
    assert ep.steps and {s.source for s in ep.steps} <= {"reported", "person"}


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
