"""The loops' settings objects: frozen, checked on construction (one line naming the value
and the valid choices), and the rule imitate runs is the one they name."""

from __future__ import annotations

import dataclasses

import pytest

from likeme.base.errors import DataError, UnknownNameError
from likeme.core import Costs, learn
from likeme.loops.explore import ExecutorSettings, ExploreSettings
from likeme.loops.explore.directed import DirectedSettings
from likeme.loops.imitate import Demonstration, ImitateSettings, Seen, imitate
from likeme.loops.settings import APPROACHES, RULES, TidySettings
from likeme.testing import ScriptedRobot


def test_settings_are_frozen_and_keep_names_as_tuples(tmp_path):
    what = ExploreSettings(log=str(tmp_path / "x.jsonl"), kinds=["pear"], states="left")
    assert what.kinds == ("pear",) and what.states == ("left",) and what.log.name == "x.jsonl"
    with pytest.raises(dataclasses.FrozenInstanceError):
        what.trials = 3  # type: ignore[misc]
    assert DirectedSettings(budget=6, tau="0.25", belief="1").tau == 0.25


@pytest.mark.parametrize("make, error, text", [
    (lambda: ExploreSettings(log="x.jsonl", trials=0), DataError, "trials"),
    (lambda: ExploreSettings(log="x.jsonl", seed=1.5), DataError, "seed"),
    (lambda: DirectedSettings(budget=0), DataError, "--budget"),
    (lambda: DirectedSettings(budget=4, batch=True), DataError, "--batch"),
    (lambda: DirectedSettings(budget=4, belief="flat"), DataError, "--belief"),
    (lambda: DirectedSettings(budget=4, objective="speed"), DataError, "--objective"),
    (lambda: DirectedSettings(budget=4, tau=2), DataError, "tau"),
    (lambda: ExecutorSettings(kind="slurm"), UnknownNameError, "local, ray"),
    (lambda: ImitateSettings(approach="copy"), UnknownNameError, ", ".join(APPROACHES)),
    (lambda: ImitateSettings(rule="both"), UnknownNameError, ", ".join(RULES)),
    (lambda: ImitateSettings(approach="goal_based"), DataError, "one_step"),
    (lambda: ImitateSettings(confidence=0.9), DataError, "one_step"),
    (lambda: Demonstration(kind="pear", initial="left"), DataError, "initial and final"),
    (lambda: Demonstration(kind="pear", initial="left", final="right",
                           seen=Seen("left", "right", "push", 1, 0)), DataError, "not both"),
    (lambda: TidySettings(costs=0.5), DataError, "Costs"),
])
def test_bad_settings_are_one_line_errors(make, error, text):
    with pytest.raises(error, match=text) as info:
        make()
    assert "\n" not in str(info.value)


def test_the_rule_named_is_the_rule_run():
    model, shown = learn("gambit"), Demonstration(kind="pear", initial="left", final="right",
                                                  motion="place")
    closed = imitate(model, ScriptedRobot(), demonstration=shown, seed=1)
    once = imitate(model, ScriptedRobot(), demonstration=shown, seed=1,
                   settings=ImitateSettings(rule="one_step", costs=Costs.from_tau(0.5)))
    assert closed.ended == "done" and len(closed.steps) == 1
    assert once.ended is None and once.steps == ()
    assert (once.decision.action, once.result_true) == (closed.decision.action,
                                                        closed.result_true)
    base = ImitateSettings.one_step("goal_based", tau=0.3)
    assert (base.rule, base.approach, base.tau) == ("one_step", "goal_based", 0.3)
    goal = imitate(model, ScriptedRobot(), demonstration=shown, seed=1, settings=base)
    assert goal.approach == "goal_based" and goal.decision.tau == 0.3
