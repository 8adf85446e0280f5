"""The OS error family, hostile numbers and bad arguments at the command line: one line
naming the path (or line) and the cause, exit status 2, no traceback, nothing
half-written. Run through a real subprocess; permission cases run as an unprivileged user
(root reads everything)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from likeme.core import learn

NOBODY = 65534
HEADER = "kind,state,action,next_state,count\n"


# Runs several command lines in one real process (the interpreter starts once): each
# through likeme.cli.main with its own stderr, as `likeme ...` would. With a user id, the
# process first imports every command, then drops root for that user.
_DRIVER = """
import contextlib, io, json, os, sys
import likeme.cli as cli
runs, user = json.loads(sys.stdin.read())
if user is not None:
    for name in cli.COMMANDS:
        cli.build_parser(name)
    import likeme.loops.explore, likeme.perception.recording  # noqa: F401
    import likeme.world, importlib.readers  # noqa: F401
    os.setgroups([]); os.setgid(user); os.setuid(user)
out = []
for argv in runs:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = cli.main(argv)
        except SystemExit as exc:
            rc = exc.code
    out.append([rc, err.getvalue()])
print(json.dumps(out))
"""


class Done:
    def __init__(self, returncode: int, stderr: str) -> None:
        self.returncode, self.stderr = returncode, stderr


def _cli_many(runs: list[list[str]], user: int | None = None,
              cwd: Path | None = None) -> list[Done]:
    done = subprocess.run([sys.executable, "-c", _DRIVER], input=json.dumps([runs, user]),
                          capture_output=True, text=True, timeout=300, cwd=cwd)
    assert done.returncode == 0, done.stderr
    return [Done(rc, err) for rc, err in json.loads(done.stdout)]


def _cli(*args: str, user: int | None = None, cwd: Path | None = None) -> Done:
    return _cli_many([list(args)], user=user, cwd=cwd)[0]


def _one_line_error(done, *words: str) -> str:
    assert done.returncode == 2, (done.returncode, done.stderr)
    assert "Traceback" not in done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def model(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("m") / "gambit.json"
    learn("gambit").save(path)
    return path


def _model_with(model: Path, tmp_path: Path, cell: object) -> Path:
    data = json.loads(model.read_text())
    data["counts"][0][0][0][0] = cell
    out = tmp_path / "bad.json"
    out.write_text(json.dumps(data))
    return out


def test_a_huge_count_in_a_model_is_one_line_in_every_command(model, tmp_path):
    bad = str(_model_with(model, tmp_path, 10**30))
    runs = [["infer", bad, "--kind", "pear", "--from", "left", "--to", "right"],
            ["evaluate", bad], ["show", bad], ["imitate", bad, "--kind", "pear"],
            ["reproduce", "--model", bad, "--executions", "0", "--quiet", "--out",
             str(tmp_path / "out")]]
    for done in _cli_many(runs):
        _one_line_error(done, bad, "1000000000000000000000000000000", "2**53")


def test_counts_that_would_overflow_when_summed_are_refused(tmp_path):
    table = tmp_path / "c.csv"
    big = 2**53
    table.write_text(HEADER + f"pear,left,push_left,left,{big}\n"
                     f"pear,left,push_left,right,{big}\n")
    huge = tmp_path / "h.csv"
    huge.write_text(HEADER + "pear,left,push_left,left,3\n"
                    f"pear,left,push_left,left,{10**30}\n")
    out = tmp_path / "m.json"
    summed, single = _cli_many([["learn", str(table), "-o", str(out)],
                                ["learn", str(huge), "-o", str(out)]])
    _one_line_error(summed, "c.csv:3", "add up", "2**53")
    _one_line_error(single, "h.csv:3", str(10**30))
    assert not out.exists()


def test_deeply_nested_json_is_one_line(model, tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    log = tmp_path / "deep.jsonl"
    log.write_text('{"kind": ' + deep + "}\n")
    bad = _model_with(model, tmp_path, json.loads("[" * 50 + "]" * 50))
    bad.write_text(bad.read_text().replace("[" * 50 + "]" * 50, deep))
    learned, shown = _cli_many([["learn", str(log), "-o", str(tmp_path / "m.json")],
                                ["show", str(bad)]])
    _one_line_error(learned, "deep.jsonl:1", "nested")
    _one_line_error(shown, str(bad), "nested")


def test_symlink_loop_and_folders_name_the_path(tmp_path):
    loop = tmp_path / "loop.jsonl"
    loop.symlink_to(loop)
    folder = tmp_path / "d.jsonl"
    folder.mkdir()
    model = str(tmp_path / "m.json")
    looped, learned, shown, explored = _cli_many([
        ["learn", str(loop), "-o", model], ["learn", str(folder), "-o", model],
        ["show", str(folder)], ["explore", "--log", str(folder), "--quiet"]])
    _one_line_error(looped, str(loop), "symbolic links")
    _one_line_error(learned, str(folder), "folder")
    _one_line_error(shown, str(folder), "folder")
    _one_line_error(explored, str(folder), "directory")


def test_outputs_that_cannot_be_made_leave_nothing(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("keep\n")
    below, onto, *outs = _cli_many(
        [["learn", "gambit", "-o", str(afile / "m.json")], ["learn", "gambit", "-o", str(tmp_path)]]
        + [["reproduce", "--model", "gambit", "--executions", "0", "--quiet", "--out", str(out)]
           for out in (afile, afile / "sub")])
    _one_line_error(below, str(afile), "Not a directory")
    _one_line_error(onto, str(tmp_path), "directory")
    for done, out in zip(outs, (afile, afile / "sub"), strict=True):
        _one_line_error(done, str(out))
    assert afile.read_text() == "keep\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]  # no temporary left


def test_a_special_file_is_never_replaced(tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    _one_line_error(_cli("learn", "gambit", "-o", str(fifo)), str(fifo), "regular file")
    assert fifo.is_fifo()


@pytest.fixture()
def shared_dir():
    """A folder an unprivileged user can enter (pytest's tmp_path is private to root)."""
    with tempfile.TemporaryDirectory(prefix="likeme-perm-") as name:
        os.chmod(name, 0o777)
        yield Path(name)


def _as_user() -> int | None:
    return NOBODY if os.geteuid() == 0 else None


def test_unreadable_file_and_folder_name_the_path(shared_dir):
    secret = shared_dir / "secret.csv"
    secret.write_text(HEADER)
    secret.chmod(0o000)
    locked = shared_dir / "locked"
    locked.mkdir(mode=0o000)
    learned, watched = _cli_many([["learn", str(secret), "-o", str(shared_dir / "m.json")],
                                  ["watch", str(locked)]], user=_as_user())
    _one_line_error(learned, str(secret), "Permission denied")
    _one_line_error(watched, str(locked))


def test_read_only_folder_is_one_line_and_the_old_file_stays(shared_dir):
    ro = shared_dir / "ro"
    ro.mkdir()
    (ro / "m.json").write_text("old\n")
    ro.chmod(0o555)
    table = shared_dir / "c.csv"
    table.write_text(HEADER + "pear,left,push_left,left,3\n")
    log = ro / "explore.jsonl"
    learned, explored = _cli_many([["learn", str(table), "-o", str(ro / "m.json")],
                                   ["explore", "--log", str(log), "--trials", "1", "--quiet"]],
                                  user=_as_user())
    _one_line_error(learned, str(ro / "m.json"), "Permission denied")
    assert (ro / "m.json").read_text() == "old\n"
    _one_line_error(explored, str(log), "Permission denied")


ARGUMENT_ERRORS = [
    (["explore", "--log", "x.jsonl", "--trials", "abc"], ["--trials", "'abc'", "--help"]),
    (["learn"], ["required", "--help"]),
    (["nosuch"], ["invalid choice", "learn"]),
    (["learn", "gambit", "-o", "m.json", "--pri", "1"], ["unrecognized", "--pri"]),
]


def test_argument_errors_are_one_line(tmp_path):
    results = _cli_many([args for args, _ in ARGUMENT_ERRORS], cwd=tmp_path)
    for done, (_, words) in zip(results, ARGUMENT_ERRORS, strict=True):
        _one_line_error(done, *words)
    assert not (tmp_path / "m.json").exists()
