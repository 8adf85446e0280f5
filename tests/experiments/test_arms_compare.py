"""One person, several bodies, reduced: two arms explore a little each, learn their own
models, and the comparison lines their decisions up demonstration by demonstration."""

from __future__ import annotations

import json

import pytest

from likeme.base.errors import DataError
from likeme.core import demonstrations
from likeme.experiments.arms import compare_arms
from likeme.experiments.settings import ReproduceSettings

ARMS = ["gambit", "jaco"]


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("arms")
    return compare_arms(out=out, arms=ARMS, settings=ReproduceSettings(
        trials=1, executions=0, kinds=["lemon"], seed=3))


@pytest.mark.slow
def test_each_arm_learns_its_own_model_from_its_own_trials(compared):
    for arm in ARMS:
        run = compared.runs[arm]
        assert run.explored is not None and (compared.out / arm / "explore.jsonl").is_file()
        header = json.loads((compared.out / arm / "explore.jsonl").open().readline())
        assert header["spec"].get("robot", {}).get("arm") == (None if arm == "gambit" else arm)
    a, b = (compared.runs[arm].model.transitions.counts_ for arm in ARMS)
    assert a.sum() == b.sum() and (a != b).any()  # as many trials, different outcomes


@pytest.mark.slow
def test_rows_line_up_the_decisions(compared):
    domain = compared.runs[ARMS[0]].model.domain
    assert len(compared.rows) == len(demonstrations(domain))  # one kind
    for row in compared.rows:
        choices = {(c["action"], c["ask"]) for c in row["arms"].values()}
        assert set(row["arms"]) == set(ARMS) and row["differ"] == (len(choices) > 1)
    data = json.loads(compared.files["arms.json"].read_text())
    assert data["arms"] == ARMS and set(data["table1"]) == set(ARMS)
    md = compared.files["arms.md"].read_text()
    assert all(f"## {arm}" in md for arm in ARMS)
    assert compared.files["fig5-arms.png"].stat().st_size > 0


def test_each_arm_once(tmp_path):
    with pytest.raises(DataError, match="give each arm once"):
        compare_arms(out=tmp_path, arms=["jaco", "jaco"])


def test_cli_arms_refuses_a_shared_model(tmp_path, capsys):
    from likeme.cli import main

    assert main(["reproduce", "--arms", "gambit", "jaco", "--model", "gambit",
                 "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "each arm explores and learns its own model; drop --model" in err
