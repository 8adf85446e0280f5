"""Goal-based imitation in the loop, on the real simulator and perception."""

from __future__ import annotations

import pytest

from likeme.core import decide, demonstrations, learn
from likeme.imitate import imitate, watch_demonstration


@pytest.fixture(scope="module")
def gambit():
    return learn("gambit")  # the paper's model: its Fig. 6(a) infers every goal right


@pytest.mark.parametrize("motion", ["place", "push"])
def test_goal_inference_is_right_for_every_interesting_demonstration(table, gambit, motion):
    for initial, final in demonstrations(gambit.domain):
        seen = watch_demonstration(table, kind="chicken", initial=initial, final=final,
                                   motion=motion, seed=5)
        assert (seen.initial, seen.final) == (initial, final), (initial, final, motion, seen)
        d = decide(gambit, kind="chicken", initial=seen.initial, final=seen.final)
        assert gambit.domain.goals[d.goal] == final
        assert seen.motion == motion


def test_interactive_never_acts_below_tau(table, gambit):
    # pear right -> left: the best action's predicted success is 0.4 in the paper's model
    episodes = [imitate(gambit, table, kind="pear", initial="right", final="left",
                        motion="push", tau=tau, seed=2) for tau in (0.5, 0.3)]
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


def test_robot_object_elsewhere_uses_its_own_start(table, gambit):
    ep = imitate(gambit, table, kind="chicken", initial="right", final="off_table",
                 motion="place", robot_from="left", seed=3)
    assert ep.seen.initial == "right" and ep.target == "off_table"
    assert ep.current == "left" and ep.decision.current == "left"
    expected = decide(gambit, kind="chicken", initial="right", final="off_table",
                      current="left")
    assert ep.decision.action == expected.action
    assert ep.decision.p_success == pytest.approx(expected.p_success)
    assert ep.performer == ("human" if expected.ask_human else "robot")
    d = ep.to_dict()
    assert d["decision"]["goal"] == ep.decision.goal and d["current"] == "left"
