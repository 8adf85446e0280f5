"""`likeme infer --scene` through a real subprocess: the rule posterior and the tidy plan,
rules from a domain file, and the bad inputs (one stderr line, exit 2)."""

from __future__ import annotations

import json

import pytest

from likeme.core import Domain
from tests.commands.cli_run import likeme

PAPER = Domain.default()
PEAR, LEMON, CHICKEN = PAPER.kinds
A, B, OUT = PAPER.states


@pytest.fixture(scope="module")
def files(tmp_path_factory, gambit_model):
    d = tmp_path_factory.mktemp("scene")
    model = gambit_model
    scene = d / "scene.json"
    scene.write_text(json.dumps({"objects": [
        {"name": "p1", "kind": PEAR, "initial": B, "final": A},
        {"name": "l1", "kind": LEMON, "initial": B, "final": A},
        {"name": "p2", "kind": PEAR, "initial": B},
        {"name": "c1", "kind": CHICKEN, "initial": B}]}))
    rules = d / "rules.toml"
    rules.write_text(
        f'states = ["{A}", "{B}", "{OUT}"]\nkinds = ["{PEAR}", "{LEMON}", "{CHICKEN}"]\n'
        'actions = [' + ", ".join(f'"{a}"' for a in PAPER.actions) + "]\n"
        f'start_states = ["{A}", "{B}"]\n'
        f'[rules.fruit_{A}]\ntarget = "{A}"\nkinds = ["{PEAR}", "{LEMON}"]\n'
        f'[rules.all_{A}]\ntarget = "{A}"\n'
        f'[rules.all_{OUT}]\ntarget = "{OUT}"\n')
    return model, scene, rules


def test_scene_gives_rules_and_a_plan(files) -> None:
    model, scene, rules = files
    proc = likeme("infer", model, "--scene", scene, "--domain", rules, "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert set(out["rules"]) == {f"fruit_{A}", f"all_{A}", f"all_{OUT}"}
    assert sum(out["rules"].values()) == pytest.approx(1.0)
    assert out["rules"][f"all_{OUT}"] < 0.01
    plan = out["plan"]
    todo = {t["name"] for t in plan["tasks"]}
    assert "p2" in todo  # the untouched pear is finished by the robot
    assert ("c1" in todo) == (out["rule"] == f"all_{A}")
    text = likeme("infer", model, "--scene", scene, "--domain", rules)
    assert text.returncode == 0 and "P(rule | demonstration)" in text.stdout
    assert "P(the table ends tidy)" in text.stdout


def test_default_rules_are_the_goals(files) -> None:
    model, scene, _ = files
    out = json.loads(likeme("infer", model, "--scene", scene, "--json").stdout)
    assert set(out["rules"]) == set(PAPER.goal_names)
    assert out["rule"] == A and out["decisive"] and out["ask"] is None


@pytest.mark.parametrize(("objects", "needle"), [
    ([{"name": "x", "kind": "ghost", "initial": A}], "unknown kind 'ghost'"),
    ([{"name": "x", "kind": PEAR, "initial": A}] * 2, "two objects are named 'x'"),
])
def test_bad_scene_is_one_line(files, tmp_path, objects, needle) -> None:
    model = files[0]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"objects": objects}))
    proc = likeme("infer", model, "--scene", bad)
    assert proc.returncode == 2 and needle in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_scene_and_kind_do_not_mix(files) -> None:
    model, scene, _ = files
    proc = likeme("infer", model, "--scene", scene, "--kind", PEAR)
    assert proc.returncode == 2 and "--scene replaces" in proc.stderr
