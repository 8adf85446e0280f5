"""A base install (no extras): the core, perception, the CLI and the real-robot path work;
what needs the simulator or the report's figures says in one line which extra to install,
exit 2. The extras are hidden from a fresh interpreter by an import hook."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

HIDE = ("mujoco", "mink", "daqp", "matplotlib")
PRELUDE = f"""
import sys
class _Hide:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {HIDE!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, _Hide())
from likeme.cli import main
"""


def _run(code: str, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", PRELUDE + code], capture_output=True,
                          text=True, cwd=tmp_path, env={**os.environ, "MUJOCO_GL": "egl"},
                          timeout=600)


def test_the_base_install_loads_everything_but_the_simulator(tmp_path):
    code = ("import likeme, likeme.core, likeme.perception, likeme.robot, likeme.testing, "
            "likeme.loops.explore, likeme.loops.imitate, likeme.experiments, likeme.io\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in " + repr(HIDE) + "))")
    done = _run(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


@pytest.mark.parametrize("argv, extra", [
    (["explore", "--trials", "1", "--log", "x.jsonl", "--quiet"], "sim"),
    (["demo", "--out", "r"], "sim"),
    (["reproduce", "--robot", "likeme.testing:ScriptedRobot", "--out", "r"], "report"),
])
def test_a_missing_extra_is_one_line_naming_it(tmp_path, argv, extra):
    done = _run(f"sys.exit(main({argv!r}))", tmp_path)
    assert done.returncode == 2, done.stderr
    err = done.stderr.strip()
    assert "\n" not in err and f"pip install 'likeme[{extra}]'" in err, err
    assert not (tmp_path / "x.jsonl").exists() and not (tmp_path / "r").exists()


def test_a_real_robot_explores_and_learns_without_the_simulator(tmp_path):
    code = ("rc = main(['explore', '--robot', 'likeme.testing:ScriptedRobot', '--trials', '1', "
            "'--log', 'x.jsonl', '--quiet'])\n"
            "rc = rc or main(['learn', 'x.jsonl', '-o', 'm.json'])\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in " + repr(HIDE) + "))\n"
            "sys.exit(rc)")
    done = _run(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[]"
    assert json.loads((tmp_path / "m.json").read_text())["format"] == "likeme-model"
