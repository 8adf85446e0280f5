"""The tidy-up experiment on the MuJoCo-free ScriptedRobot: seeded cases, the three
approaches, the closed loop, and `likeme reproduce --tidy` through a real subprocess."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from likeme.core import Costs, learn
from likeme.core.tidying.rules import RuleSet
from likeme.experiments.tidy import run_case, tidy_cases
from likeme.experiments.tidy_report import tidy_experiment, write_tidy
from likeme.testing import ScriptedRobot


@pytest.fixture(scope="module")
def setting():
    model = learn("gambit")
    d = model.domain
    a, b, _ = d.states
    pear, lemon, chicken = d.kinds
    rules = RuleSet.from_dict(d, {
        "all_a": {"target": a}, "all_b": {"target": b},
        "fruit_a": {"target": a, "kinds": [pear, lemon]},
        "sort": {"map": {pear: a, lemon: b, chicken: a}}})
    return model, rules


def test_cases_are_seeded_and_partial(setting) -> None:
    _, rules = setting
    cases = tidy_cases(rules, n_cases=12, seed=3)
    assert cases == tidy_cases(rules, n_cases=12, seed=3)
    for c in cases:
        assert 3 <= len(c.objects) <= 5
        out = [n for n, (k, s) in c.objects.items()
               if (t := rules.target_of(c.rule, k)) is not None and t != s]
        assert 1 <= len(c.demonstrated) < len(out)  # 1 to n - 1 of the n out of place
        assert set(c.demonstrated) <= set(out)


@pytest.mark.slow
def test_rules_finish_what_the_baselines_do_not(setting, tmp_path) -> None:
    model, rules = setting
    costs = Costs.from_tau(0.5, horizon=2)
    s = tidy_experiment(model, ScriptedRobot, rules, cases=6, seed=0, costs=costs)
    assert s.completion["rules"] >= max(s.completion["repeat"], s.completion["goals"]) + 0.3
    assert s.helps["repeat"] == 0  # repeating the moves never asks
    again = tidy_experiment(model, ScriptedRobot, rules, cases=6, seed=0, costs=costs)
    assert again.to_dict() == s.to_dict()  # deterministic under the seed
    files = write_tidy(tmp_path, s)
    assert json.loads(files["tidy.json"].read_text())["cases"] == 6
    assert files["tidy.png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_case_run_by_hand(setting) -> None:
    model, rules = setting
    case = tidy_cases(rules, n_cases=1, seed=5)[0]
    robot = ScriptedRobot()
    run = run_case(model, robot, rules, case, approach="rules",
                   costs=Costs.from_tau(0.5, horizon=2))
    assert run.rule in rules.names and 0.0 <= run.predicted <= 1.0
    want = {n: rules.target_of(case.rule, k) for n, (k, _) in case.objects.items()}
    done = all(run.final[n] == t for n, t in want.items() if t is not None)
    assert run.complete == done


def test_reproduce_tidy_through_the_cli(tmp_path) -> None:
    out = tmp_path / "r"
    proc = subprocess.run(
        [sys.executable, "-m", "likeme.cli", "reproduce", "--trials", "1", "--workers", "1",
         "--executions", "0", "--tidy", "2", "--robot", "likeme.testing:ScriptedRobot",
         "--out", str(out), "--quiet"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "tidy-up: completed" in proc.stdout
    assert (out / "tidy.png").exists() and "Tidying a table" in (out / "report.html").read_text()
    # the exploration recorded the appearance samples the tidy-up's looks were fitted on
    records = [json.loads(x) for x in (out / "explore.jsonl").read_text().splitlines()[1:]]
    assert all("appearance" in r for r in records)
    tidy = json.loads((out / "tidy.json").read_text())
    assert tidy["sources"].get("camera", 0) > 0 and set(tidy["sources"]) <= {"camera"}
    bad = subprocess.run([sys.executable, "-m", "likeme.cli", "reproduce", "--model", "gambit",
                          "--tidy", "-1", "--out", str(out)], capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode == 2 and "--tidy must be a whole number in 0..100000" in bad.stderr
