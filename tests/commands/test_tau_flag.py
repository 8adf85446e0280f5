"""A bad ``--tau`` is one line naming the flag and its range, on every command that decides
(in process: the message is the behaviour, a subprocess proves nothing more)."""

from __future__ import annotations

import pytest

from likeme.cli import main

COMMANDS = [
    ["infer", "{model}", "--kind", "pear", "--from", "left", "--to", "right"],
    ["evaluate", "{model}"],
    ["explore", "--budget", "4", "--log", "{tmp}/new.jsonl"],
    ["reproduce", "--out", "{tmp}/out"],
    ["demo", "--out", "{tmp}/out"],
]


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "gambit.json"
    assert main(["learn", "gambit", "-o", str(path)]) == 0
    return path


@pytest.mark.parametrize("argv", COMMANDS, ids=lambda a: a[0])
@pytest.mark.parametrize("bad", ["2", "-0.1", "nan"])
def test_bad_tau_names_the_flag(argv, bad, model, tmp_path, capsys):
    args = [a.format(model=model, tmp=tmp_path) for a in argv] + ["--tau", bad]
    code = main(args)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith(f"likeme {argv[0]}: error: --tau must be") and "[0, 1]" in err[0]
    assert not (tmp_path / "new.jsonl").exists() and not (tmp_path / "out").exists()
