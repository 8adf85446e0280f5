"""The closed loop on the simulator: plan, act, perceive, re-plan, ask; every step recorded."""

from __future__ import annotations

from likeme.core import Costs, Planner, learn
from likeme.explore import OBJECT, perceive_state, start_scene
from likeme.pursue import ENDINGS, pursue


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
