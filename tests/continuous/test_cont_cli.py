"""The commands with positions: learn, infer, reproduce --continuous."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from likeme.cli import main
from likeme.core import learn, load_model


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as exc:           # argparse and the error handler exit
        code = int(exc.code or 0)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_learn_writes_both_models_and_infer_decides(tmp_path, capsys, small_log) -> None:
    model = tmp_path / "m.json"
    code, out, _ = _run(capsys, "learn", str(small_log), "-o", str(model))
    assert code == 0 and "continuous model: 144 trials with positions" in out
    assert load_model(model).counts.sum() == 144
    code, out, _ = _run(capsys, "infer", str(model), "--kind", "pear", "--from", "0.1,0.2",
                        "--to", "0.15,-0.25", "--robot-from", "-0.1,0.3", "--json")
    assert code == 0
    r = json.loads(out)
    assert r["robot_from"] == [-0.1, 0.3]  # a point whose x is negative is a value
    assert set(r) >= {"goal", "action", "p_success", "ask_human", "reason"}
    assert abs(r["goal"]["mean"][0] - 0.15) < 0.02 and abs(r["goal"]["mean"][1] + 0.25) < 0.02
    assert r["action"]["name"] in ("place_at", "push_along") and r["reason"] == "confident"
    assert len(r["goal"]["cov"]) == 2 and r["goal"]["tolerance"] == 0.03
    code, out, _ = _run(capsys, "infer", str(model), "--kind", "pear", "--from", "0.1,0.2",
                        "--to", "0.15,-0.25", "--tau", "1")
    assert code == 0 and "decision: ask the human (uncertain)" in out


@pytest.mark.parametrize(("args", "says"), [
    (("--to", "0.1,x"), "--to '0.1,x': give a position X,Y"),
    (("--to", "0.1,0.1", "--tolerance", "-1"), "--tolerance '-1': give a radius"),
    (("--to", "0.1,0.1", "--kind", "apple"), "valid: chicken, lemon, pear"),
    (("--to", "5,-5"), "--to (5, -5) is off the table (x in [-0.6, 0.6], y in [-0.6, 0.6] m)"),
    (("--to", "0.1,0.1", "--robot-from", "-0.7,0"), "--robot-from (-0.7, 0) is off the table"),
])
def test_bad_positions_are_one_line(tmp_path, capsys, small_log, args, says) -> None:
    model = tmp_path / "m.json"
    _run(capsys, "learn", str(small_log), "-o", str(model))
    flags = dict(zip(args[::2], args[1::2], strict=True))
    kind = flags.pop("--kind", "pear")
    rest = [x for kv in flags.items() for x in kv]
    code, _, err = _run(capsys, "infer", str(model), "--kind", kind, "--from", "0.1,0.2",
                        *rest)
    assert code == 2 and says in err and err.count("\n") == 1


def test_a_discrete_log_gives_the_same_model_file_as_before(tmp_path, capsys) -> None:
    log = tmp_path / "d.jsonl"
    log.write_text(json.dumps({"kind": "pear", "state": "left", "action": "push_right",
                               "next_state": "right"}) + "\n")
    model = tmp_path / "m.json"
    assert _run(capsys, "learn", str(log), "-o", str(model))[0] == 0
    ref = tmp_path / "ref.json"
    learn(log).save(ref)
    assert model.read_bytes() == ref.read_bytes()
    assert "continuous" not in model.read_text()


def test_infer_with_positions_needs_a_continuous_model(tmp_path, capsys) -> None:
    model = tmp_path / "m.json"
    learn("gambit").save(model)
    code, _, err = _run(capsys, "infer", str(model), "--kind", "pear", "--from", "0.1,0.2",
                        "--to", "0.1,-0.2")
    assert code == 2 and "has no continuous model" in err


@pytest.mark.slow
def test_reproduce_continuous_writes_its_report(tmp_path: Path, capsys) -> None:
    out = tmp_path / "rep"
    code, text, _ = _run(capsys, "reproduce", "--continuous", "2", "--trials", "4", "--kinds",
                         "pear", "--out", str(out), "--quiet")
    assert code == 0 and "put it where I put it" in text
    s = json.loads((out / "continuous.json").read_text())
    assert {r["method"] for r in s["rows"]} == {"continuous", "region", "copy"}
    assert (out / "continuous_reliability.png").stat().st_size > 0
    assert "| pear | place | continuous |" in (out / "continuous.md").read_text()
    assert "<h2>Put it where I put it</h2>" in (out / "continuous.html").read_text()


@pytest.mark.slow
def test_reproduce_continuous_runs_on_a_named_robot_as_on_the_scripted_one(tmp_path: Path,
                                                                         capsys) -> None:
    rows = {}
    for name, extra in (("own", ()), ("named", ("--robot", "likeme.testing:ScriptedRobot"))):
        out = tmp_path / name
        code, _, err = _run(capsys, "reproduce", "--continuous", "2", "--trials", "4",
                            "--kinds", "pear", "--out", str(out), "--quiet", *extra)
        assert code == 0, err
        rows[name] = json.loads((out / "continuous.json").read_text())["rows"]
    assert rows["named"] == rows["own"] and rows["own"]
    assert "likeme.testing:ScriptedRobot" in (tmp_path / "named" / "continuous.md").read_text()


def test_reproduce_continuous_on_a_robot_without_positions_is_one_line(tmp_path: Path,
                                                                      capsys) -> None:
    code, _, err = _run(capsys, "reproduce", "--continuous", "2", "--out", str(tmp_path / "r"),
                        "--robot", "examples.lab_robot:make")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "has no act_with(), demonstrate_at(), position()" in err and "Traceback" not in err
