"""The experiments' settings objects: frozen, checked on construction (one line naming the
value and the valid range), and what they name is what reproduce runs."""

from __future__ import annotations

import dataclasses

import pytest

from likeme.base.errors import DataError
from likeme.core import learn
from likeme.experiments import ReproduceSettings, StudySettings, predicted_table, reproduce
from likeme.experiments.executed import executed_table
from likeme.testing import ScriptedRobot


def test_settings_are_frozen_and_keep_kinds_as_a_tuple():
    run = ReproduceSettings(kinds=["pear"], tau="0.25", prior="eb", confidence="0.9")
    assert run.kinds == ("pear",) and run.tau == 0.25 and run.confidence == 0.9
    assert run.prior == "eb" and ReproduceSettings(kinds="lemon").kinds == ("lemon",)
    assert ReproduceSettings(prior="1").prior == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.trials = 3  # type: ignore[misc]
    assert StudySettings() == StudySettings(trials=0, seeds=10, tidy=0)


@pytest.mark.parametrize("make, text", [
    (lambda: ReproduceSettings(trials=0), "trials must be a whole number in 1..1000000"),
    (lambda: ReproduceSettings(executions=-1), "executions must be a whole number in 0.."),
    (lambda: ReproduceSettings(executions=2.0), "executions"),
    (lambda: ReproduceSettings(tau=1.5), "tau must be in"),
    (lambda: ReproduceSettings(seed=True), "seed must be a whole number"),
    (lambda: ReproduceSettings(prior=-1), "prior must be a number"),
    (lambda: ReproduceSettings(prior="flat"), "aimed, shared or shared-tilt"),
    (lambda: ReproduceSettings(confidence=1), "confidence must be strictly between"),
    (lambda: StudySettings(trials=-1), "study trials"),
    (lambda: StudySettings(seeds=0), "study seeds must be a whole number >= 1"),
    (lambda: StudySettings(tidy=-2), "tidy must be a whole number in 0.."),
])
def test_bad_settings_are_one_line_errors(make, text):
    with pytest.raises(DataError, match=text) as info:
        make()
    assert "\n" not in str(info.value)


def test_the_threshold_named_is_the_one_reproduced(tmp_path):
    gambit = learn("gambit")
    run = ReproduceSettings(executions=0, tau=0.75, kinds=["lemon"])
    result = reproduce(out=tmp_path, model=gambit, settings=run)
    assert result.executed is None and list(result.predicted) == ["lemon"]
    assert result.predicted == predicted_table(gambit, tau=0.75, kinds=["lemon"])
    assert result.predicted != predicted_table(gambit, tau=0.5, kinds=["lemon"])
    assert "Threshold tau = 0.75. Executions per demonstration: 0." in (
        tmp_path / "report.html").read_text()


def test_the_executed_table_needs_an_execution():
    with pytest.raises(DataError, match="executions must be >= 1"):
        executed_table(learn("gambit"), ScriptedRobot,
                       settings=ReproduceSettings(executions=0))
