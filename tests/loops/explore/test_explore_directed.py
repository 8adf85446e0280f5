"""Directed exploration on the real simulator: a run killed after any line (and a torn
line) resumes to exactly the uninterrupted log (minus wall_seconds); choices depend only
on the log; the budget rule; and the value of information it ranks rows by."""

from __future__ import annotations

import json

import numpy as np
import pytest

from likeme.core import DataError, Domain, learn
from likeme.core.uncertainty.objectives import choose_trials
from likeme.core.uncertainty.value import row_values
from likeme.loops.explore import ExploreSettings
from likeme.loops.explore.directed import (
    DirectedSettings,
    TrialChooser,
    check_belief,
    explore_directed,
)
from tests.one_decision import one_decision

WHAT = dict(kinds=["chicken"], states=["left"], actions=["push_right", "place_right"])
BUDGET = 6


def _directed(table, log, *, budget=BUDGET, seed=11, **directed):
    """The test's directed exploration: two rows, rounds of 2."""
    return explore_directed(lambda: table, settings=ExploreSettings(log=log, seed=seed, **WHAT),
                            directed=DirectedSettings(budget=budget, batch=2, **directed))


def _canonical(path) -> list[str]:
    """Log lines in order (not sorted: a directed log is written in round order), without
    the wall-clock field."""
    return [json.dumps({k: v for k, v in json.loads(line).items() if k != "wall_seconds"},
                       sort_keys=True) for line in path.read_text().splitlines()]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory, table):
    log = tmp_path_factory.mktemp("full") / "log.jsonl"
    result = _directed(table, log)
    assert result.ran == BUDGET and result.reused == 0 and result.rounds == BUDGET // 2
    return log


def test_log_is_tagged_and_learnable(uninterrupted):
    records = [json.loads(line) for line in uninterrupted.read_text().splitlines()][1:]
    assert "round" not in json.loads(uninterrupted.read_text().splitlines()[0])  # header
    assert [r["round"] for r in records] == [0, 0, 1, 1, 2, 2]
    assert {r["plan"] for r in records} == {"self-discovery"}
    assert {(r["action"], r["trial"]) for r in records[:2]} == {("push_right", 0),
                                                              ("place_right", 0)}
    for action in ("push_right", "place_right"):  # each row numbered 0, 1, ... in order
        trials = [r["trial"] for r in records if r["action"] == action]
        assert trials == list(range(len(trials)))
    assert learn(uninterrupted).counts.sum() == BUDGET


@pytest.mark.slow
@pytest.mark.parametrize("kept", [1, 3])  # killed mid-round, after a torn line
def test_killed_after_any_line_resumes_to_the_same_log(uninterrupted, tmp_path, table, kept):
    log = tmp_path / "log.jsonl"
    lines = uninterrupted.read_bytes().split(b"\n")  # a header, then the trials
    log.write_bytes(b"\n".join(lines[:kept + 1]) + b"\n" + lines[kept + 1][:25])  # torn
    result = _directed(table, log)
    assert result.ran == BUDGET - kept and result.reused == kept
    assert result.torn_line == kept + 2
    assert _canonical(log) == _canonical(uninterrupted)
    again = _directed(table, log)
    assert again.ran == 0 and _canonical(log) == _canonical(uninterrupted)


def test_budget_below_first_trials_and_other_settings_are_refused(uninterrupted, tmp_path,
                                                                 table):
    with pytest.raises(DataError, match=r"--budget 1 is below the 2 .* need a first trial"):
        _directed(table, tmp_path / "x.jsonl", budget=1)
    assert not (tmp_path / "x.jsonl").exists() or (tmp_path / "x.jsonl").read_text() == ""
    log = tmp_path / "log.jsonl"
    lines = uninterrupted.read_text().splitlines()
    log.write_text("\n".join(lines[:4]) + "\n")  # the header, a partial round 1
    with pytest.raises(DataError, match="another --seed"):
        _directed(table, log, seed=12)


@pytest.mark.parametrize("prior", [1.0, "aimed"])
def test_choices_depend_only_on_the_counts(prior):
    dom = Domain.default()
    planner = TrialChooser(dom, kinds=dom.kinds, states=dom.start_states, actions=dom.actions,
                      focus=None, prior=prior, tau=0.5, batch=4)
    rng = np.random.default_rng(5)
    records = [{"kind": k, "state": s, "action": a, "trial": t,
                "next_state": dom.states[int(rng.integers(len(dom.states)))]}
               for k in dom.kinds for s in dom.start_states for a in dom.actions
               for t in range(3)]
    first = planner.next_trials(records, 4)
    assert planner.next_trials(list(reversed(records)), 4) == first  # order of lines is irrelevant
    assert all(spec.trial == 3 for spec in first[:1])


def test_a_belief_is_a_pseudo_count_or_aimed():
    assert check_belief("aimed") == "aimed" and check_belief("0.5") == 0.5
    with pytest.raises(DataError, match="--belief must be a number in 0..1000000, aimed, "
                                        "shared, shared-tilt or shared-alike, got .eb."):
        check_belief("eb")
    with pytest.raises(DataError, match="--belief shared-alike needs the domain"):
        check_belief("shared-alike")  # explore_directed resolves it with the robot's domain


def test_value_of_information_targets_the_close_call():
    # one decision (goal "right" from "left", tau 0.5): row a reached it 5 of 10 times (on
    # the act-or-ask line), b 1 of 10, c 0 of 40 (it cannot change the decision)
    dom, counts, weights = one_decision([[5, 5], [9, 1], [40, 0]])
    score, want = row_values(counts, prior=1.0, targets=np.array([1]), tau=0.5,
                             weights=weights)
    assert score[0, 0, 0] > 100 * score[0, 0, 1] > 0
    assert score[0, 0, 2] == 0  # even 16 successes in a row leave it below 0.5
    assert np.all(score[0, 1] == 0)  # a state no decision starts from
    assert np.all(want >= 1)
    rows = np.zeros(dom.shape[:3], dtype=bool)
    rows[0, 0] = True
    assert choose_trials(counts, rows=rows, prior=1.0, targets=np.array([1]), tau=0.5,
                         weights=weights, batch=1) == [(0, 0, 0)]


def test_demonstration_directed_tries_only_the_rows_that_decide_it():
    dom = Domain.default()
    focus = ("lemon", "left", "off_table")
    planner = TrialChooser(dom, kinds=dom.kinds, states=["left"], actions=dom.actions, focus=focus,
                      prior=0.5, tau=0.5, batch=8)
    k, s = dom.index("kind", "lemon"), dom.index("state", "left")
    assert planner.rows.sum() == len(dom.actions) and planner.rows[k, s].all()
    assert planner.weights.sum() == 1 and planner.weights[k, s, 2] == 1
    # every lemon row from left tried 4 times: all outcomes stay left except two close calls
    records = [{"kind": "lemon", "state": "left", "action": a, "trial": t,
                "next_state": "left"} for a in dom.actions for t in range(4)]
    for r in records:
        if r["action"] in ("push_off_table", "place_off_table") and r["trial"] < 2:
            r["next_state"] = "off_table"
    picks = planner.next_trials(records, 8)
    assert {p.action for p in picks} <= {"push_off_table", "place_off_table"}
    assert all(p.kind == "lemon" and p.state == "left" and p.trial >= 4 for p in picks)
    with pytest.raises(DataError, match="unknown goal"):
        explore_directed(settings=ExploreSettings(log="unused.jsonl"),
                         directed=DirectedSettings(budget=6, focus=("lemon", "left", "moon")))


@pytest.mark.slow
def test_thompson_run_killed_mid_round_resumes_to_the_same_log(tmp_path, table):
    full = tmp_path / "full.jsonl"
    _directed(table, full, objective="thompson")
    log = tmp_path / "log.jsonl"
    lines = full.read_bytes().split(b"\n")
    log.write_bytes(b"\n".join(lines[:4]) + b"\n")  # killed after round 1's first trial
    result = _directed(table, log, objective="thompson")
    assert result.ran == BUDGET - 3 and _canonical(log) == _canonical(full)


def test_the_aimed_belief_writes_off_rows_that_aim_where_the_object_already_is():
    # after one trial of every row (an action aimed elsewhere reached its aim or stayed,
    # one aimed at the object's own state stayed), the aimed belief's stay pool says such
    # rows stay: they are worth no trial, where the elsewhere pool alone leaves them some
    from likeme.core.learning.aimed_prior import aimed_pseudocounts, aims
    from likeme.core.uncertainty.objectives import row_scores
    from likeme.loops.explore.directed import DEFAULT_PRIOR

    dom = Domain.default()
    planner = TrialChooser(dom, kinds=dom.kinds, states=dom.start_states, actions=dom.actions,
                      focus=None, prior="aimed", tau=0.5, batch=4)
    aim = aims(dom)
    rng = np.random.default_rng(3)
    records = [{"kind": k, "state": s, "action": a, "trial": 0, "next_state":
                dom.states[int(aim[dom.index("action", a)])] if rng.random() < 0.6 else s}
               for k in dom.kinds for s in dom.start_states for a in dom.actions]
    counts = planner.counts(records)
    belief = planner.belief(counts)
    assert np.array_equal(belief, aimed_pseudocounts(counts, aim, base=DEFAULT_PRIOR,
                                                     stay=True))
    own = np.zeros(dom.shape[:3], dtype=bool)
    for a, t in enumerate(aim):
        own[:, t, a] = t >= 0
    own &= planner.rows
    args = dict(targets=planner.targets, tau=0.5, weights=planner.weights)
    assert np.all(row_scores(counts, prior=belief, **args)[own] == 0)
    assert row_scores(counts, prior=belief, **args)[planner.rows & ~own].max() > 0
    without = aimed_pseudocounts(counts, aim, base=DEFAULT_PRIOR)
    assert row_scores(counts, prior=without, **args)[own].max() > 0
    picks = planner.next_trials(records, 4)
    assert not any(own[dom.index("kind", p.kind), dom.index("state", p.state),
                       dom.index("action", p.action)] for p in picks)


def test_explore_names_its_belief_belief_and_points_prior_there(tmp_path, capsys):
    """explore's belief is --belief; --prior (the decision prior of learn, infer and
    evaluate) is one line naming --belief, exit 2, before any trial runs."""
    from likeme.cli import main

    log = tmp_path / "x.jsonl"
    assert main(["explore", "--budget", "4", "--prior", "1", "--log", str(log)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--belief 1" in err and "--prior" in err, err
    assert main(["explore", "--trials", "1", "--belief", "1", "--log", str(log)]) == 2
    assert "--belief needs --budget" in capsys.readouterr().err
    assert not log.exists()
