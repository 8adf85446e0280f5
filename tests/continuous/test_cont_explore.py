"""likeme explore on a domain with parameterised actions: those run with positions."""

from __future__ import annotations

import json

from likeme.cli import main
from likeme.continuous import read_trials

DOMAIN = "likeme/data/domains/continuous.toml"
ROBOT = "likeme.testing:ScriptedRobot"


def _explore(capsys, log, *extra: str) -> str:
    try:
        code = main(["explore", "--domain", DOMAIN, "--robot", ROBOT, "--log", str(log),
                     "--quiet", "--workers", "1", "--kinds", "pear", *extra])
    except SystemExit as exc:
        code = int(exc.code or 0)
    out = capsys.readouterr()
    assert code == 0, out.err
    return out.out


def test_explore_runs_the_ranged_actions_with_positions_and_resumes(tmp_path, capsys,
                                                                    spec) -> None:
    log = tmp_path / "x.jsonl"
    out = _explore(capsys, log, "--trials", "2")
    # 1 kind x 2 start states x 8 actions x 2 trials, 2 of the actions with ranges
    assert "explored 32 trials: 32 run now, 0 reused" in out
    rows = [json.loads(line) for line in log.read_text().splitlines()[1:]]
    ranged = {a for a, s in spec.actions.items() if s.ranges}
    assert {r["action"] for r in rows if "params" in r} == ranged
    assert all("start_xy" not in r for r in rows if r["action"] not in ranged)
    out = _explore(capsys, log, "--trials", "3")
    assert "explored 48 trials: 16 run now, 32 reused" in out
    trials = read_trials(log, spec)
    assert sorted(trials) == [("pear", a) for a in sorted(ranged)]
    assert all(len(t.modes) == 6 for t in trials.values())
