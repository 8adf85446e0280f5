"""Ctrl-C in any command is exit status 130 and one line, with how to resume where a run
can be resumed (the interrupt is raised where the work is, in process: a subprocess
would prove nothing more about the message)."""

from __future__ import annotations

import pytest

import likeme.experiments
from likeme.cli import main


def _interrupt(*_args, **_kwargs):
    raise KeyboardInterrupt


def test_reproduce_interrupted_says_how_to_resume(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(likeme.experiments, "reproduce", _interrupt)
    out = tmp_path / "out"
    assert main(["reproduce", "--model", "gambit", "--out", str(out), "--workers", "1"]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(out) in err[0] and "run the same command again to resume" \
        in err[0]


@pytest.mark.parametrize("argv", [["learn", "gambit", "-o", "{tmp}/m.json"]])
def test_any_command_interrupted_is_130_and_one_line(tmp_path, monkeypatch, capsys, argv):
    import likeme.commands.learn as command

    monkeypatch.setattr(command, "run", _interrupt, raising=False)
    code = main([a.replace("{tmp}", str(tmp_path)) for a in argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 130 and len(err) == 1 and "interrupted" in err[0]


@pytest.mark.parametrize("command", ["explore", "demo"])
def test_every_resuming_command_says_what_it_kept(tmp_path, monkeypatch, capsys, command):
    """One Ctrl-C line per resuming command, from one place (``resume_hint``): the file or
    folder the run keeps and how to resume."""
    import likeme.loops.explore

    monkeypatch.setattr(likeme.loops.explore, "explore", _interrupt)
    keep = tmp_path / "kept"
    argv = (["explore", "--log", str(keep), "--trials", "1", "--quiet"] if command == "explore"
            else ["demo", "--out", str(keep), "--workers", "1"])
    assert main(argv) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"likeme {command}: interrupted; {keep} keeps")
    assert err[0].endswith("run the same command again to resume")
