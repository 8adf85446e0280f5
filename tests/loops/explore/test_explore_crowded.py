"""Exploration with distractors and appearance samples, on the scripted robot: seeded,
recorded, resumable like ordinary exploration; learning reads only the object tried;
``fit-appearance --log`` fits the same model as a pass of its own would."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from likeme.base.errors import DataError
from likeme.core import learn
from likeme.loops.explore import ExploreSettings, explore
from likeme.loops.explore.appearance_trials import collect_appearance, samples_from_log
from likeme.loops.explore.crowded import MAX_DISTRACTORS, distractors
from likeme.testing import ScriptedRobot

KW = dict(kinds=["pear", "chicken"], actions=["push_right", "place_off_table"], trials=3,
          seed=5)


def _rows(path) -> list[str]:
    rows = []
    for line in path.read_text().splitlines():
        record = json.loads(line)
        record.pop("wall_seconds", None)
        rows.append(json.dumps(record, sort_keys=True))
    return sorted(rows)


@pytest.fixture(scope="module")
def crowded(tmp_path_factory):
    log = tmp_path_factory.mktemp("crowded") / "log.jsonl"
    result = explore(ScriptedRobot, settings=ExploreSettings(log=log, distractors=2,
                                                             appearance=True, **KW))
    return log, result


def test_distractors_are_seeded_recorded_and_away_from_the_object(crowded) -> None:
    log, result = crowded
    spec = ScriptedRobot().domain
    assert len(result.records) == 2 * 2 * 2 * 3
    for r in result.records:
        want = distractors(spec, count=2, seed=r["seed"], away_from=r["state"])
        assert r["distractors"] == [list(v) for v in want.values()]
        assert all(s != r["state"] for _, s in r["distractors"])  # another start state
    kinds = {k for r in result.records for k, _ in r["distractors"]}
    assert len(kinds) >= 2  # drawn, not fixed
    header = json.loads(log.read_text().splitlines()[0])
    assert header["distractors"] == 2
    # the camera tells the object tried from the distractors on nearly every trial
    assert result.n_disagreements <= len(result.records) // 6


def test_killed_then_resumed_equals_uninterrupted(crowded, tmp_path) -> None:
    log, _ = crowded
    lines = log.read_text().splitlines(keepends=True)
    cut = tmp_path / "cut.jsonl"
    cut.write_text("".join(lines[:6]) + lines[6][:25])  # a torn last line
    again = explore(ScriptedRobot, settings=ExploreSettings(log=cut, distractors=2,
                                                            appearance=True, **KW))
    assert again.torn_line == 7 and again.reused == 5
    assert _rows(cut) == _rows(log)
    with pytest.raises(DataError, match="--distractors 2"):
        explore(ScriptedRobot, settings=ExploreSettings(log=cut, distractors=1, **KW))


def test_learning_reads_the_object_tried_only(crowded, tmp_path) -> None:
    log, result = crowded
    model = learn(str(log))
    assert int(model.counts.sum()) == len(result.records)
    d = model.domain
    for r in result.records:
        k, s, a = d.index("kind", r["kind"]), d.index("state", r["state"]), \
            d.index("action", r["action"])
        assert model.counts[k, s, a].sum() == 3


def test_appearance_from_the_exploration_log_tells_kinds_apart(crowded) -> None:
    log, _ = crowded
    kinds = ScriptedRobot().domain.domain.kinds
    samples = samples_from_log(log, kinds)
    assert {"pear", "chicken"} <= set(samples.labels)
    assert len(samples.labels) > 24  # distractors of one kind in a region are labelled too
    looks = samples.fit(kinds)
    fresh = collect_appearance(ScriptedRobot(), trials=2, seed=9)
    guessed = [looks.guess(x).kind for x in fresh.features]
    assert guessed == list(fresh.labels)


def test_bad_distractor_counts_are_refused() -> None:
    spec = ScriptedRobot().domain
    for bad in (-1, MAX_DISTRACTORS + 1, 1.5, True):
        with pytest.raises(DataError, match="--distractors"):
            distractors(spec, count=bad, seed=0)


@pytest.mark.slow
def test_cli_explore_with_distractors_then_fit_appearance_from_its_log(tmp_path) -> None:
    log, out = tmp_path / "log.jsonl", tmp_path / "looks.json"
    run = [sys.executable, "-m", "likeme.cli"]
    robot = ["--robot", "likeme.testing:ScriptedRobot"]
    explored = subprocess.run([*run, "explore", *robot, "--distractors", "1", "--appearance",
                               "--actions", "place_left", "--trials", "1", "--workers", "1",
                               "--quiet", "--log", str(log)],
                              capture_output=True, text=True, timeout=300)
    assert explored.returncode == 0, explored.stderr
    fitted = subprocess.run([*run, "fit-appearance", "--log", str(log), "--out", str(out)],
                            capture_output=True, text=True, timeout=300)
    assert fitted.returncode == 0, fitted.stderr
    assert set(json.loads(out.read_text())["kinds"]) == {"pear", "lemon", "chicken"}
    assert np.isfinite(json.loads(out.read_text())["means"]).all()
