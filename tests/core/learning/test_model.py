"""Model files: atomic save, validated load, learn from every input type."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from likeme.core import (
    DataError,
    Domain,
    ModelFileError,
    UnknownNameError,
    decide,
    learn,
    load_model,
)

LINE = '{"kind": "pear", "state": "left", "action": "push_right", "next_state": "right"}\n'


def test_round_trip(tmp_path):
    model = learn("gambit", prior=0.5)
    path = tmp_path / "model.json"
    model.save(path)
    data = json.loads(path.read_text())
    assert data["format"] == "likeme-model" and data["version"] == 1
    back = load_model(path)
    np.testing.assert_array_equal(back.counts, model.counts)
    assert back.domain == model.domain and back.prior == 0.5
    kw = dict(kind="lemon", initial="left", final="right")
    assert decide(back, **kw) == decide(model, **kw)
    assert [p.name for p in tmp_path.iterdir()] == ["model.json"]  # no temp file left


def test_failed_save_leaves_the_old_file_intact(tmp_path):
    path = tmp_path / "model.json"
    learn("gambit").save(path)
    before = path.read_bytes()
    # A real write failure: the file-size limit stops the new file half-way (EFBIG).
    script = textwrap.dedent(f"""
        import resource, signal, sys
        from likeme.core import ModelFileError, learn
        model = learn("gambit", prior=1.0)
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (200, 200))
        try:
            model.save({str(path)!r})
        except ModelFileError as exc:
            print(exc)
            sys.exit(3)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 3, proc.stderr
    assert "cannot write model" in proc.stdout
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["model.json"]


def _write(tmp_path, obj_or_text):
    path = tmp_path / "m.json"
    path.write_text(obj_or_text if isinstance(obj_or_text, str) else json.dumps(obj_or_text))
    return path


def _good():
    return learn("gambit").to_dict()


@pytest.mark.parametrize("mutate, match", [
    (lambda d: json.dumps(d)[: len(json.dumps(d)) // 2], "not valid JSON"),
    (lambda d: {"hello": "world"}, "not a likeme model file"),
    (lambda d: [1, 2], "not a likeme model file"),
    (lambda d: {**d, "version": 3},
     "unsupported model version 3; this likeme reads versions 1 and 2"),
    (lambda d: {k: v for k, v in d.items() if k != "counts"}, "model file has no 'counts'"),
    (lambda d: {**d, "counts": d["counts"][:2]}, r"counts have shape \(2, 3, 6, 3\)"),
    (lambda d: {**d, "counts": [[[[-1] * 3] * 6] * 3] * 3}, "non-negative integer, got -1"),
    (lambda d: {**d, "counts": [[[[1.5] * 3] * 6] * 3] * 3}, "non-negative integer, got 1.5"),
    (lambda d: {**d, "counts": [[[[True] * 3] * 6] * 3] * 3}, "non-negative integer, got True"),
    (lambda d: {**d, "prior": -2}, "prior must be a number in 0..1000000"),
    (lambda d: {**d, "domain": {**d["domain"], "goals": {"left": "up"}}}, "unknown state 'up'"),
])
def test_bad_model_files(tmp_path, mutate, match):
    path = _write(tmp_path, mutate(_good()))
    with pytest.raises(ModelFileError, match=match) as info:
        load_model(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_missing_model_file(tmp_path):
    with pytest.raises(ModelFileError, match="no such model file"):
        load_model(tmp_path / "none.json")


def test_learn_from_log_csv_and_dataset(tmp_path):
    log = tmp_path / "log.jsonl"
    log.write_text(LINE * 3)
    m = learn(log)
    assert m.counts.sum() == 3 and m.transitions.proba("pear", "left", "push_right")["right"] == 1
    csv = tmp_path / "c.csv"
    csv.write_text("kind,state,action,next_state,count\npear,left,push_right,right,3\n")
    np.testing.assert_array_equal(learn(csv).counts, m.counts)
    g = learn("gambit")
    assert g.counts.sum() == 540 and np.all(g.counts.sum(-1) == 10)


def test_a_dataset_name_is_the_dataset_and_a_path_is_explicit(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "gambit").mkdir()
    assert learn("gambit").counts.sum() == 540
    with pytest.raises(DataError, match="gambit: unknown input type"):
        learn(tmp_path / "gambit")
    (tmp_path / "gambit.csv").write_text(
        "kind,state,action,next_state,count\npear,left,push_right,right,3\n")
    assert learn("gambit.csv").counts.sum() == 3


def test_learn_with_a_custom_domain_file(tmp_path):
    dom = tmp_path / "d.toml"
    dom.write_text('states = ["in", "out"]\nactions = ["toss_out"]\nkinds = ["ball"]\n')
    log = tmp_path / "log.jsonl"
    log.write_text('{"kind": "ball", "state": "in", "action": "toss_out", "next_state": "out"}\n')
    m = learn(log, domain=dom)
    assert m.domain == Domain.from_toml(dom)
    with pytest.raises(UnknownNameError, match="paper.jsonl:1: kind: unknown kind 'pear'"):
        learn(_log(tmp_path), domain=dom)


def _log(tmp_path):
    p = tmp_path / "paper.jsonl"
    p.write_text(LINE)
    return p


def test_learn_bad_inputs(tmp_path):
    with pytest.raises(DataError, match="unknown input type '.txt'"):
        learn(tmp_path / "x.txt")
    with pytest.raises(DataError, match="no such file"):
        learn(tmp_path / "x.jsonl")
    with pytest.raises(DataError, match="prior must be"):
        learn("gambit", prior="lots")
