"""The parameterised call on the ScriptedRobot, and its conformance check."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.base.errors import DataError, LikemeError
from likeme.robot import ParameterisedRobot
from likeme.robot.check import ConformanceError
from likeme.robot.check_params import check_parameterised
from likeme.testing import ScriptedRobot


def test_the_scripted_robot_conforms(spec) -> None:
    robot = ScriptedRobot(domain=spec)
    assert isinstance(robot, ParameterisedRobot)
    check_parameterised(robot)
    check_parameterised(ScriptedRobot())          # no parameterised actions: passes


def test_a_place_lands_near_its_point(spec) -> None:
    robot = ScriptedRobot(domain=spec)
    ends = []
    for seed in range(20):
        robot.reset({"o": ("pear", "left")}, seed=seed)
        out = robot.act_with("o", "place_at", {"x": 0.1, "y": -0.2})
        if out.completed:
            ends.append(robot.position("o"))
            assert out.final_state == "right"
    assert len(ends) >= 15
    assert np.abs(np.mean(ends, axis=0) - [0.1, -0.2]).max() < 0.005


def test_out_of_range_and_unknown_are_refused(spec) -> None:
    robot = ScriptedRobot(domain=spec)
    robot.reset({"o": ("pear", "left")}, seed=0)
    with pytest.raises(DataError, match=r"params.x = 0.9 is outside place_at's range"):
        robot.act_with("o", "place_at", {"x": 0.9, "y": 0.0})
    with pytest.raises(LikemeError, match="place_at, push_along"):
        robot.act_with("o", "place_left", {"x": 0.0, "y": 0.0})


class _Careless(ScriptedRobot):
    def act_with(self, name, action, params):       # performs anything
        return super().act_with(name, action, {k: 0.0 if k != "distance" else 0.1
                                               for k in params})


def test_the_check_has_teeth(spec) -> None:
    with pytest.raises(ConformanceError, match="outside its range .* was performed"):
        check_parameterised(_Careless(domain=spec))


@pytest.mark.slow
def test_the_simulator_conforms_and_places_at_a_point(spec) -> None:
    from likeme.world import Tabletop
    table = Tabletop(domain=spec)
    try:
        check_parameterised(table)
        done = []
        for seed in range(4):
            table.reset({"object": ("lemon", "left")}, seed=seed)
            if table.act_with("object", "place_at", {"x": 0.1, "y": -0.2}).completed:
                done.append(table.position("object"))
        assert done, "no place completed in 4 seeded tries"
        assert max(np.hypot(x - 0.1, y + 0.2) for x, y in done) < 0.05
    finally:
        table.close()


@pytest.mark.slow
def test_the_simulated_human_puts_an_object_at_a_point(spec) -> None:
    from likeme.perception import Background, detect
    from likeme.world import Tabletop
    table = Tabletop(domain=spec)
    try:
        for motion, (kind, state, point) in zip(spec.motions, (
                ("pear", "left", (0.12, -0.25)), ("lemon", "right", (-0.1, -0.3))),
                strict=True):
            table.reset({"obj": (kind, state)}, seed=3)
            background = Background.from_frames([table.observe_background()])
            frames = table.demonstrate_at("obj", motion=motion, point=point)
            assert len(frames) > 5
            assert np.hypot(*(np.asarray(table.position("obj")) - point)) < 0.01
            seen = detect(table.observe(), camera=table.camera, background=background,
                          domain=spec)
            assert np.hypot(*(np.asarray(seen[0].centroid) - point)) < 0.03
            assert table.state("obj") == spec.state_of(point)
    finally:
        table.close()
