"""The closed loop: on a robot without physics (ScriptedRobot, whose actions follow a known
transition table) executed outcomes match the plan's predictions within binomial noise and
H = 1 is Algorithm 2's one act-or-ask; on the simulator every step is recorded."""

from __future__ import annotations

import math

import numpy as np
import pytest

from likeme.core import Costs, Model, Planner, learn
from likeme.loops.imitate import Demonstration, ImitateSettings, imitate
from likeme.loops.pursue import ENDINGS, pursue
from likeme.loops.trial import OBJECT, perceive_state, start_scene
from likeme.spec import load_domain
from likeme.testing import ScriptedRobot

RUNS = 60


@pytest.fixture(scope="module")
def four():
    spec = load_domain("examples/domains/four-regions.toml")
    d = spec.domain
    c = np.zeros(d.shape, dtype=np.int64)
    for k in range(len(d.kinds)):
        for s in range(len(d.states)):
            for a in range(len(d.actions)):
                c[k, s, a, s] = 10  # everything else leaves the object put
        pr, pl = d.index("action", "push_right"), d.index("action", "push_left")
        left, centre, right = (d.index("state", x) for x in ("left", "centre", "right"))
        c[k, left, pr] = 0
        c[k, left, pr, [centre, left]] = [8, 2]
        c[k, centre, pr] = 0
        c[k, centre, pr, [right, centre]] = [7, 3]
        c[k, right, pl] = 0
        c[k, right, pl, centre] = 10
        c[k, centre, pl] = 0
        c[k, centre, pl, left] = 10
    return spec, Model.from_counts(c, d)


@pytest.mark.slow
def test_two_push_plan_executes_as_predicted(four):
    spec, model = four
    robot = ScriptedRobot(domain=spec, counts=model.counts)
    planner = Planner(model)
    costs = Costs(reward=1.0, ask=0.5, fail=0.5, horizon=2)
    kind = spec.domain.kinds[0]
    ends = []
    for m in range(RUNS):
        background = start_scene(robot, kind, "left", seed=1000 + m)
        current = perceive_state(robot, background)
        p = pursue(robot, planner, kind=kind, goal="right", costs=costs, background=background,
                   current=current, human=lambda s, t: robot.demonstrate(
                       "object", motion="place", target=t), truth=lambda: robot.state("object"))
        assert p.plan.now == "push_right" and len(p.moves) in (1, 2)
        assert all(mv.seen == mv.truth for mv in p.moves)
        ends.append((p.ended, p.performer))
        if p.moves[0].seen == "left":  # the first push failed: the policy asks
            assert p.moves[1].do == "ask" and p.ended == "asked"
    first = p.plan
    for (ended, performer), want in ((("done", "robot"), first.p_self),
                                     (("asked", "human"), first.p_ask),
                                     (("horizon", "robot"), first.p_fail)):
        got = ends.count((ended, performer)) / RUNS
        assert abs(got - want) <= 3 * math.sqrt(want * (1 - want) / RUNS) + 1e-9, (ended, got)


def test_imitate_closed_loop_records_every_step(four):
    spec, model = four
    robot = ScriptedRobot(domain=spec, counts=model.counts)
    kind = spec.domain.kinds[0]
    shown = Demonstration(kind=kind, initial="left", final="right", motion="push")
    one = imitate(model, robot, demonstration=shown, seed=4)
    assert len(one.steps) == 1 and one.performer == "human"  # H = 1: no single push does it
    assert one.decision.reason == "impossible" and one.ended == "asked"
    two = imitate(model, robot, demonstration=shown,
                  settings=ImitateSettings(costs=Costs(ask=0.5, fail=0.5, horizon=2)), seed=4)
    assert two.plan["now"] == "push_right" and two.steps[0]["action"] == "push_right"
    assert two.steps[-1]["seen"] == two.result and two.success == (two.result == "right")
    d = two.to_dict()
    assert d["ended"] in ("done", "asked", "horizon") and d["steps"][0]["state"] == "left"


def test_pursue_on_the_simulator_records_every_step(table):
    # The paper's pear: push_left moves it right -> left with p = 0.4. tau = 0.7: with three
    # steps the robot pushes, pushes again if the pear is still right, then asks.
    model = learn("gambit")
    costs = Costs(reward=1.0, ask=0.6, fail=1.0, horizon=3)
    asked = []

    def human(state, target):
        asked.append((state, target))
        table.demonstrate(OBJECT, motion="place", target=target)

    for seed in (7, 8):
        background = start_scene(table, "pear", "right", seed=seed)
        current = perceive_state(table, background)
        p = pursue(table, Planner(model), kind="pear", goal="left", costs=costs,
                   background=background, current=current, human=human,
                   truth=lambda: table.state(OBJECT))
        assert p.plan.now == "push_left" and p.ended in ENDINGS and 1 <= len(p.moves) <= 3
        assert [m.steps_left for m in p.moves] == [3, 2, 1][:len(p.moves)]
        for m in p.moves[:-1]:  # it goes on only while the pear is still right
            assert m.do == "act" and m.seen == "right" and m.reason == "confident"
        last = p.moves[-1]
        assert last.seen == perceive_state(table, background)
        if p.ended == "asked":
            assert last.do == "ask" and asked[-1] == (last.state, "left")
            assert p.performer == "human" and last.steps_left == 1
        elif p.ended == "done":
            assert last.do == "act" and last.seen == "left" and p.performer == "robot"
        else:  # off the table: no action of the robot's reaches left from there
            assert p.ended == "failed" and last.seen == "off_table"
        assert p.to_dict()["moves"][0]["action"] == "push_left"
