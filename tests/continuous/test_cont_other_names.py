"""The continuous commands on a stranger's domain: every state, action, kind and motion of
the shipped continuous domain renamed (the skills and their parameters are the robot's,
so they stay), end to end through the CLI: explore, learn, infer, imitate, reproduce."""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import pytest

from likeme.cli import main

ROBOT = "likeme.testing:ScriptedRobot"
#: the shipped name -> the stranger's (whole words of the domain file)
RENAMED = {"left": "north", "right": "south", "off_table": "floor",
           "place_left": "set_north", "place_right": "set_south", "place_off_table": "set_floor",
           "push_left": "shove_north", "push_right": "shove_south",
           "push_off_table": "shove_floor", "place_at": "set_down_at", "push_along": "slide",
           "kinds.pear": "kinds.mug", "kinds.lemon": "kinds.ball", "kinds.chicken": "kinds.duck",
           "motions.place": "motions.carry", "motions.push": "motions.nudge"}


def _run(capsys, *argv: object) -> str:
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = int(exc.code or 0)
    out = capsys.readouterr()
    assert code == 0, out.err
    return out.out


@pytest.fixture
def domain(tmp_path: Path) -> Path:
    text = resources.files("likeme").joinpath("data/domains/continuous.toml").read_text()
    body = "\n".join(line.split("#")[0] for line in text.splitlines())  # no comments
    for old, new in RENAMED.items():
        body = re.sub(rf"(?<!\w){re.escape(old)}(?!\w)", new, body)
    names = "\n".join(line for line in body.splitlines() if not line.startswith("builtin"))
    for old in ("left", "right", "off_table", "place_at", "push_along", "chicken"):
        assert not re.search(rf"\b{old}\b", names), old   # only the bodies stay the paper's
    path = tmp_path / "stranger.toml"
    path.write_text(body)
    return path


@pytest.mark.slow
def test_every_continuous_command_speaks_the_domains_names(tmp_path, capsys, domain) -> None:
    log, model = tmp_path / "e.jsonl", tmp_path / "m.json"
    _run(capsys, "explore", "--domain", domain, "--robot", ROBOT, "--trials", "6",
         "--workers", "1", "--log", log, "--quiet")
    assert "continuous model: 72 trials with positions" in _run(capsys, "learn", log, "-o",
                                                                 model)
    r = json.loads(_run(capsys, "infer", model, "--kind", "duck", "--from", "0.1,0.2",
                        "--to", "-0.1,-0.15", "--json"))
    assert r["action"]["name"] in ("set_down_at", "slide")
    assert abs(r["goal"]["mean"][0] + 0.1) < 0.05 and abs(r["goal"]["mean"][1] + 0.15) < 0.05
    out = _run(capsys, "imitate", model, "--domain", domain, "--robot", ROBOT, "--kind",
               "ball", "--from", "north", "--to", "-0.1,-0.2")
    assert "ball" in out and ("robot: set_down_at" in out or "robot: slide" in out
                              or "ask" in out)
    out = _run(capsys, "reproduce", "--continuous", "1", "--trials", "2", "--domain", domain,
               "--workers", "1", "--out", tmp_path / "rep", "--quiet")
    summary = json.loads((tmp_path / "rep" / "continuous.json").read_text())
    assert {(c["kind"], c["motion"]) for c in summary["cells"]} == {
        (k, m) for k in ("mug", "ball", "duck") for m in ("carry", "nudge")}
