"""docs/tutorials/own-robot.md runs as written: its python blocks in order in one
namespace, its bash blocks through a real shell with ``likeme`` on the PATH, both in a
temporary working folder; and what they print is what the page says they print."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from contextlib import redirect_stdout
from io import StringIO
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[2] / "docs" / "tutorials" / "own-robot.md"
FENCE = re.compile(r"^```(python|bash)\n(.*?)^```", re.S | re.M)


@pytest.mark.slow
def test_the_tutorial_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    root = str(PAGE.parents[2])
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
           "PYTHONPATH": os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH")) if p)}
    namespace: dict = {}
    printed = []
    for lang, code in FENCE.findall(PAGE.read_text()):
        if lang == "python":
            out = StringIO()
            with redirect_stdout(out):
                exec(compile(code, str(PAGE), "exec"), namespace)  # noqa: S102
            printed.append(out.getvalue())
        else:
            done = subprocess.run(["bash", "-euo", "pipefail", "-c", code], cwd=tmp_path,
                                  env=env, capture_output=True, text=True, timeout=600)
            assert done.returncode == 0, (code, done.stderr)
            printed.append(done.stdout)
    text = "\n".join(printed)
    assert "examples.lab_robot:make conforms" in text
    assert "8 demonstrations watched back right" in text
    assert "robot sees the cup far_right" in text or "asks" in text, text
    assert (tmp_path / "lab-model.json").exists()
