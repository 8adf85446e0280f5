"""Goal-based imitation in the loop, on the real simulator and perception (and on the
scripted robot, where a reading perception doubts is asked for in every loop). That the
simulator's every interesting demonstration is read right and its goal inferred is
asserted on the demonstrations of ``tests/experiments/test_reproduce.py``."""

from __future__ import annotations

from dataclasses import replace

import pytest

from likeme.core import Costs, decide, learn
from likeme.loops.imitate import (
    APPROACHES,
    Demonstration,
    ImitateSettings,
    Seen,
    choose,
    imitate,
)
from likeme.testing import ScriptedRobot


@pytest.fixture(scope="module")
def gambit():
    return learn("gambit")  # the paper's model: its Fig. 6(a) infers every goal right


@pytest.mark.slow
def test_interactive_never_acts_below_tau(table, gambit):
    # pear right -> left: the best action's predicted success is 0.4 in the paper's model
    shown = Demonstration(kind="pear", initial="right", final="left", motion="push")
    episodes = [imitate(gambit, table, demonstration=shown,
                        settings=ImitateSettings(costs=Costs.from_tau(tau)), seed=2)
                for tau in (0.5, 0.3)]
    for ep in episodes:
        assert ep.decision.tau in (0.5, 0.3)
        if ep.performer == "robot":
            assert ep.decision.p_success >= ep.decision.tau and ep.outcome is not None
            assert ep.decision.action is not None and not ep.decision.ask_human
        else:
            assert ep.decision.p_success < ep.decision.tau and ep.outcome is None
    asked, acted = episodes
    assert asked.decision.p_success < 0.5 and asked.performer == "human"
    assert asked.result == "left" and asked.result_true == "left" and asked.success
    assert acted.performer == "robot" and acted.decision.action == asked.decision.action
    assert acted.result_true == acted.outcome["final_state"]


@pytest.mark.slow
def test_robot_object_elsewhere_uses_its_own_start(table, gambit):
    ep = imitate(gambit, table, demonstration=Demonstration(
        kind="chicken", initial="right", final="off_table", motion="place", robot_from="left"),
        seed=3)
    assert ep.seen.initial == "right" and ep.target == "off_table"
    assert ep.current == "left" and ep.decision.current == "left"
    expected = decide(gambit, kind="chicken", initial="right", final="off_table",
                      current="left")
    assert ep.decision.action == expected.action
    assert ep.decision.p_success == pytest.approx(expected.p_success)
    assert ep.performer == ("human" if expected.ask_human else "robot")
    d = ep.to_dict()
    assert d["decision"]["goal"] == ep.decision.goal and d["current"] == "left"


#: pear left -> right: the paper's model is confident (push_right, P = 1.0), so only the
#: doubt of perception makes the robot ask.
DOUBTED = Seen("left", "right", "push", 24, 0, 0.45, ("rests near a line between states",))


def test_an_uncertain_reading_is_asked_for_by_the_interactive_robot_only(gambit):
    spec = ScriptedRobot().domain
    for approach in APPROACHES:
        once = ImitateSettings.one_step(approach, tau=0.5)
        sure = choose(gambit, spec, kind="pear", seen=replace(DOUBTED, doubts=()),
                      current="left", settings=once, intended="right")
        doubt = choose(gambit, spec, kind="pear", seen=DOUBTED, current="left", settings=once,
                       intended="right")
        assert sure[0].reason == "confident" and doubt[0].reason == "perception-uncertain"
        if approach == "interactive":
            assert sure[1].what == "act" and doubt[1].what == "ask"
            assert doubt[1].target == "right"  # the person does what they meant
        else:  # the baselines never ask: they do as before
            assert doubt[1] == sure[1]


@pytest.mark.parametrize("horizon, confidence", [(1, None), (2, None), (1, 0.9)])
def test_every_loop_asks_the_person_about_an_uncertain_reading(gambit, horizon, confidence):
    costs = Costs.from_tau(0.5, horizon=horizon)
    how = (ImitateSettings(costs=costs) if confidence is None else
           ImitateSettings(rule="one_step", costs=costs, confidence=confidence))
    ep = imitate(gambit, ScriptedRobot(), demonstration=Demonstration(kind="pear", seen=DOUBTED),
                 settings=how, seed=4)
    assert ep.decision.reason == "perception-uncertain" and ep.performer == "human"
    assert ep.outcome is None and ep.result_true == "right" and ep.success
    if confidence is None:  # the closed loop records the step and why
        assert [(m["do"], m["reason"]) for m in ep.steps] == [("ask", "perception-uncertain")]
        assert ep.ended == "asked"
    d = ep.to_dict()
    assert d["seen"]["uncertain"] and tuple(d["seen"]["doubts"]) == DOUBTED.doubts
    trusted = imitate(gambit, ScriptedRobot(), demonstration=Demonstration(
        kind="pear", seen=replace(DOUBTED, doubts=())), settings=how, seed=4)
    assert trusted.performer == "robot" and trusted.decision.reason == "confident"
