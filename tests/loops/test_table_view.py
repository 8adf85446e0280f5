"""Looking again (likeme.loops.table_view) on the scripted robot's ray-cast frames: names kept
from look to look, the object acted on found wherever it went, an object off the table
seen as outside, an unseen untouched one kept where it was."""

from __future__ import annotations

from likeme.loops.explore.appearance_trials import fit_appearance
from likeme.loops.table_view import TableView, has_camera
from likeme.testing import ScriptedRobot

ROBOT = ScriptedRobot()
PEAR, LEMON, CHICKEN = ROBOT.domain.domain.kinds
A, B, OUT = ROBOT.domain.domain.states
OBJECTS = {"p": (PEAR, A), "l": (LEMON, B), "c": (CHICKEN, B)}


def _view(appearance=None) -> tuple[ScriptedRobot, TableView]:
    robot = ScriptedRobot()
    robot.reset(OBJECTS, seed=4)
    return robot, TableView(robot, kinds={n: k for n, (k, _) in OBJECTS.items()},
                            appearance=appearance)


def test_names_follow_the_objects_through_actions() -> None:
    looks = fit_appearance(ScriptedRobot(), trials=2, seed=1)
    robot, view = _view(looks)
    first = view.look(hints={n: s for n, (_, s) in OBJECTS.items()})
    assert first.states == {n: robot.state(n) for n in OBJECTS}
    for name, sighting in first.objects.items():  # touching ones are kept, not named
        assert sighting.kind == (OBJECTS[name][0] if sighting.seen else None)
    assert sum(s.seen for s in first.objects.values()) >= 1
    for name, action in (("l", "place_left"), ("p", "place_off_table"), ("c", "place_left")):
        robot.act(name, action)
        seen = view.look(moved={name})
        assert seen.states == {n: robot.state(n) for n in OBJECTS}, (name, action)
    assert not seen.objects["p"].seen and seen.states["p"] == OUT  # off the table, not seen


def test_without_looks_identity_comes_from_where_they_were() -> None:
    robot, view = _view()
    view.look(hints={n: s for n, (_, s) in OBJECTS.items()})
    robot.act("p", "place_right")
    seen = view.look(moved={"p"})
    assert seen.states == {n: robot.state(n) for n in OBJECTS}
    assert all(s.kind is None for s in seen.objects.values())
    assert has_camera(robot) and not has_camera(object())
