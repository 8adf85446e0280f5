"""The continuous self-model: learned from the ScriptedRobot's trials, stored, and the count
model's special case."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from likeme.base.errors import ModelFileError
from likeme.continuous import learn_continuous, load_continuous, region_table
from likeme.continuous.store import KEY, save_model
from likeme.core import learn
from likeme.loops.param_trials import draw_params, explore_continuous
from likeme.testing import ScriptedRobot


def test_exploration_records_positions_and_resumes(tmp_path: Path, spec) -> None:
    log = tmp_path / "a.jsonl"
    first = explore_continuous(ScriptedRobot(domain=spec), log=log, trials=2, seed=5,
                               kinds=["pear"])
    again = explore_continuous(ScriptedRobot(domain=spec), log=log, trials=3, seed=5,
                               kinds=["pear"])
    assert (first.ran, again.ran, again.kept) == (8, 4, 8)
    whole = tmp_path / "b.jsonl"
    explore_continuous(ScriptedRobot(domain=spec), log=whole, trials=3, seed=5, kinds=["pear"])

    def records(path):
        lines = [json.loads(x) for x in path.read_text().splitlines()[1:]]
        return sorted(json.dumps({k: v for k, v in r.items() if k != "wall_seconds"},
                                  sort_keys=True) for r in lines)

    assert records(log) == records(whole)        # resumed = run at once, same bits
    rec = json.loads(whole.read_text().splitlines()[1])
    assert set(rec["params"]) == {"x", "y"} and len(rec["start_xy"]) == 2
    assert np.hypot(*np.subtract(rec["start_xy"], rec["true_start_xy"])) < 0.02


def test_parameters_are_space_filling_and_in_range(spec) -> None:
    ranges = dict(spec.actions["push_along"].ranges)
    pts = np.array([[*draw_params(ranges, seed=1, index=i).values()] for i in range(64)])
    lo, hi = np.array([r[0] for r in ranges.values()]), np.array([r[1] for r in ranges.values()])
    assert np.all((pts >= lo) & (pts <= hi))
    u = (pts - lo) / (hi - lo)
    counts = np.histogram2d(u[:, 0], u[:, 1], bins=4, range=[[0, 1], [0, 1]])[0]
    assert counts.min() >= 2          # 64 Sobol points: every one of 16 cells holds 4


def test_the_model_file_round_trips(tmp_path: Path, small_model, small_log) -> None:
    path = tmp_path / "m.json"
    save_model(path, counts=learn(small_log, domain=small_model.spec.domain),
                     continuous=small_model)
    back = load_continuous(path)
    assert back is not None and list(back.actions_) == list(small_model.actions_)
    start, params = np.array([[0.1, 0.2]]), np.array([[0.2, -0.3]])
    a, b = (m.actions_[("lemon", "place_at")].predict(start, params) for m in
            (small_model, back))
    np.testing.assert_allclose(a.mean, b.mean, rtol=1e-12)
    np.testing.assert_allclose(a.p_modes, b.p_modes, rtol=1e-12)
    from likeme.core import load_model
    assert load_model(path).counts.sum() == 144        # the count model beside it


@pytest.mark.parametrize(("edit", "says"), [
    (lambda c: c.update(version=9), "unsupported version 9"),
    (lambda c: c["actions"][0].update(kind="apple"), "kind 'apple' is not one of"),
    (lambda c: c["actions"][0]["params"].__setitem__(0, [0.9, 0.0]),
     "params.x = 0.9 is outside place_at's range"),
    (lambda c: c["actions"][0]["gps"]["completed"].update(noise=-1),
     "needs positive finite signal, noise"),
    (lambda c: c["actions"][0]["end"].__setitem__(0, [float("nan"), 0]), "is not finite"),
])
def test_a_bad_model_file_is_refused(tmp_path: Path, small_model, edit, says) -> None:
    data = {"format": "likeme-model", KEY: small_model.to_dict()}
    edit(data[KEY])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ModelFileError, match=says):
        load_continuous(path)


@pytest.mark.slow
def test_integrated_over_the_regions_it_is_the_count_model(tmp_path: Path, spec) -> None:
    log = tmp_path / "big.jsonl"
    explore_continuous(ScriptedRobot(domain=spec), log=log, trials=40, seed=11)
    model = learn_continuous(log, spec)
    counts = learn(log, domain=spec.domain).counts
    dom = spec.domain
    worst = 0.0
    for (kind, action), rows in region_table(model, seed=0).items():
        for state, row in rows.items():
            c = counts[dom.index("kind", kind), dom.index("state", state),
                       dom.index("action", action)]
            n = c.sum()
            p = c / n
            se = np.sqrt(np.maximum(p * (1 - p), 1 / n) / n)     # sampling noise of counts
            worst = max(worst, float(np.max(np.abs(row - p) / se)))
            assert np.all(np.abs(row - p) <= 3 * se), (kind, action, state, row, p)
    assert worst > 0           # the two are estimated independently, not copied
