"""Exploring for the teacher over a sequence of demonstrations (scripted robot, real
planner): each demonstration joins the record, the belief the trials are chosen with is the
record's predictive, each demonstration's trials are their own plan, and a bad
demonstration leaves the record as it was."""

from __future__ import annotations

import json

import numpy as np
import pytest

from likeme.base.errors import DataError, UnknownNameError
from likeme.core import Domain
from likeme.core.uncertainty.teacher import allowed_cells, demonstration_counts, teacher_weights
from likeme.loops.explore.directed import DEFAULT_BATCH, DEFAULT_BELIEF, TrialChooser
from likeme.loops.explore.log import read_log
from likeme.loops.teacher_loop import teacher_plan, teacher_step, watched
from likeme.testing import ScriptedRobot

D = Domain.default()
ROWS = 36  # the paper domain's (kind, start state, action) rows


def test_each_demonstration_updates_the_belief_and_spends_its_own_trials(tmp_path):
    log, demos = tmp_path / "explore.jsonl", tmp_path / "demos.jsonl"
    seq = [("lemon", "left", "right"), ("lemon", "left", "right"), ("pear", "right", "left")]
    steps = [teacher_step(ScriptedRobot, log=log, demonstrations=demos, demo=demo,
                          budget=ROWS if i == 0 else 8, domain=D, seed=3)
             for i, demo in enumerate(seq)]
    assert watched(demos, D) == seq
    assert [json.loads(line)["kind"] for line in demos.read_text().splitlines()] == [
        "lemon", "lemon", "pear"]
    for n, step in enumerate(steps, start=1):
        expected = teacher_weights(demonstration_counts(D, seq[:n]), allowed_cells(D))
        assert np.array_equal(step.weights, expected) and step.demonstrations == n
        assert step.result is not None and step.result.plan == teacher_plan(n)
    assert steps[1].likely[0][:3] == ("lemon", "left", "right")
    records = read_log(log).records
    plans = [r["plan"] for r in records]
    assert plans.count(teacher_plan(1)) == ROWS and plans.count(teacher_plan(2)) == 8
    assert plans.count(teacher_plan(3)) == 8 and len(records) == ROWS + 16
    # the second demonstration's first round is what the planner chooses with its belief
    before = [r for r in records if r["plan"] == teacher_plan(1)]
    planner = TrialChooser(D, kinds=D.kinds, states=D.start_states, actions=D.actions, focus=None,
                      prior=DEFAULT_BELIEF, tau=0.5, batch=DEFAULT_BATCH,
                      teacher=steps[1].weights)
    chosen = [(r["kind"], r["state"], r["action"]) for r in records
              if r["plan"] == teacher_plan(2)][:DEFAULT_BATCH]
    assert [tuple(t)[:3] for t in planner.next_trials(before, DEFAULT_BATCH)] == chosen
    alike = TrialChooser(D, kinds=D.kinds, states=D.start_states, actions=D.actions, focus=None,
                    prior=DEFAULT_BELIEF, tau=0.5, batch=DEFAULT_BATCH)
    assert not np.array_equal(alike.weights, planner.weights)
    assert "teacher: 3 demonstrations watched" in steps[2].lines()[0]


def test_budget_zero_only_records_and_a_bad_demonstration_changes_nothing(tmp_path):
    log, demos = tmp_path / "explore.jsonl", tmp_path / "demos.jsonl"
    step = teacher_step(ScriptedRobot, log=log, demonstrations=demos,
                        demo=("chicken", "left", "off_table"), budget=0, domain=D)
    assert step.result is None and step.ran == 0 and not log.exists()
    assert len(step.lines()) == 1
    before = demos.read_text()
    with pytest.raises(UnknownNameError):
        teacher_step(ScriptedRobot, log=log, demonstrations=demos,
                     demo=("teapot", "left", "right"), budget=0, domain=D)
    assert demos.read_text() == before
    with pytest.raises(DataError, match="--budget 4 is below the 36"):
        teacher_step(ScriptedRobot, log=log, demonstrations=demos,
                     demo=("pear", "left", "right"), budget=4, domain=D)
