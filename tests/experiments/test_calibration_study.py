"""Calibration (reliability diagram, ECE, threshold sweep) and the exploration study, on
the paper's Gambit counts as the world (no simulation: these are the numbers' code)."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core import decide, demonstrations, learn
from likeme.experiments.calibration import N_BINS, reliability, threshold_sweep
from likeme.experiments.executed import DemoRun, ExecutedTable
from likeme.experiments.exploration import bank_from_records, study
from likeme.experiments.holdout import replayed_ece
from likeme.loops.imitate import Deed, Seen


def _executed(model, rate_of):
    """An ExecutedTable of the paper's demonstrations with executed rates ``rate_of(p)``."""
    d, probs = model.domain, model.transitions.probs_
    demos = []
    for kind in d.kinds:
        for motion in d.motions:
            for i, f in demonstrations(d):
                dec = decide(model, kind=kind, initial=i, final=f)
                traj = d.mimic(motion=motion, final=f)
                k, ii, ff = d.index("kind", kind), d.index("state", i), d.index("state", f)
                p_traj = probs[k, ii, d.index("action", traj), ff]
                rates = {"trajectory": rate_of(p_traj), "goal_based": rate_of(dec.p_success),
                         "interactive": 1.0 if dec.ask_human else rate_of(dec.p_success)}
                act = Deed("act", dec.action) if dec.action else Deed("nothing")
                deeds = {"trajectory": [Deed("act", traj)], "goal_based": [act],
                         "interactive": [Deed("ask", target=f) if dec.ask_human else act]}
                demos.append(DemoRun(kind, motion, i, f, Seen(i, f, motion, 1, 0), [dec], deeds,
                                     rates))
    return ExecutedTable(rates={}, demos=demos, runs=0, reused=0, disagreements=0)


def test_perfect_predictions_have_zero_ece_and_a_bias_shows_exactly():
    model = learn("gambit")
    rel = reliability(model, _executed(model, lambda p: p), executions=10)
    assert rel.ece == pytest.approx(0.0, abs=1e-12) and rel.total % 10 == 0
    assert rel.runs.shape == (N_BINS,)
    biased = reliability(model, _executed(model, lambda p: max(p - 0.1, 0.0)), executions=10)
    # brute force: every distinct run's |executed - predicted|, weighted by runs
    runs = {}
    d = model.domain
    for demo in _executed(model, lambda p: p).demos:
        for a in {demo.decision.action, demo.deeds["trajectory"][0].action} - {None}:
            p = model.transitions.proba(demo.kind, demo.initial, a)[demo.final]
            runs[(demo.kind, demo.initial, a, demo.final)] = p
    pred = np.array(list(runs.values()))
    bins = np.minimum((pred * N_BINS).astype(int), N_BINS - 1)
    gap = sum(abs(np.mean(np.maximum(pred[bins == b] - 0.1, 0)) - np.mean(pred[bins == b]))
              * np.sum(bins == b) for b in set(bins)) / len(pred)
    assert biased.ece == pytest.approx(gap, abs=1e-12) and 0.05 < biased.ece <= 0.1
    assert d.kinds  # the domain had demonstrations


def test_threshold_sweep_runs_from_acting_always_to_asking_always():
    model = learn("gambit")
    sweep = threshold_sweep(_executed(model, lambda p: p))
    certain = np.mean([d.decision.p_success == 1.0 for d in _executed(model, lambda p: p).demos])
    assert sweep.asks[0] < sweep.asks[-1] == pytest.approx(1.0 - certain)  # p = 1 still acts
    assert np.all(np.diff(sweep.asks) >= 0)  # a higher tau never asks less
    assert sweep.success[-1] == pytest.approx(1.0)  # the human (and p = 1) always succeed
    asks, success = sweep.at(0.5)
    assert 0 < asks < 1 and 0 < success <= 1


def _world_records(model, per_row, seed):
    d, probs = model.domain, model.transitions.probs_
    rng = np.random.default_rng(seed)
    records = []
    for k, kind in enumerate(d.kinds):
        for s in d.start_states:
            si = d.index("state", s)
            for a, action in enumerate(d.actions):
                for t, nxt in enumerate(rng.choice(len(d.states), size=per_row,
                                                   p=probs[k, si, a])):
                    records.append({"kind": kind, "state": s, "action": action,
                                    "next_state": d.states[int(nxt)], "trial": t})
    return records


def test_study_replays_a_bank_and_more_trials_help():
    gambit = learn("gambit")
    bank = bank_from_records(_world_records(gambit, 60, seed=4), gambit.domain)
    assert bank.per_row == 60 and bank.rows.sum() == 36
    result = study(bank, per_row=(1, 3, 6), seeds=range(3), batch=12)
    assert result.budgets.tolist() == [36, 108, 216]
    for name in ("uniform", "uniform, prior 0", "directed"):
        acc = result.mean("accuracy", name)
        assert acc.shape == (3,) and np.all((0 <= acc) & (acc <= 1))
    # at one trial per row the strategies coincide: directed starts with every row once
    assert np.array_equal(result.accuracy["directed"][:, 0], result.accuracy["uniform"][:, 0])
    assert result.mean("accuracy", "uniform")[2] > result.mean("accuracy", "uniform")[0]
    assert result.mean("accuracy", "directed")[2] > result.mean("accuracy", "directed")[0]
    again = study(bank, per_row=(1, 3), seeds=[2], batch=12)  # seeded: the same again
    assert all(np.array_equal(again.accuracy[n][0], result.accuracy[n][2, :2])
               for n in result.accuracy)


def test_replayed_ece_falls_with_trials_and_stays_above_its_noise_floor():
    gambit = learn("gambit")
    bank = bank_from_records(_world_records(gambit, 100, seed=5), gambit.domain)
    few = replayed_ece(bank, per_row=5, seeds=range(6), executions=40)
    many = replayed_ece(bank, per_row=60, seeds=range(6), executions=40)
    assert few.ece.shape == few.floor.shape == (6,)
    assert few.ece.mean() > many.ece.mean() + 0.01  # more trials, better calibrated
    assert np.all(few.floor > 0) and few.ece.mean() > few.floor.mean()
    assert 0.0 <= few.share_within <= many.share_within <= 1.0
    eb = replayed_ece(bank, per_row=5, seeds=range(2), prior="eb")
    again = replayed_ece(bank, per_row=5, seeds=range(2), prior="eb")
    assert np.array_equal(eb.ece, again.ece) and np.array_equal(eb.floor, again.floor)
