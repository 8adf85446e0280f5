"""The scripts in examples/ run, each at a small size through its own flags, in an empty
folder, as a user runs them."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.docs.conftest import ROOT

EXAMPLES = ROOT / "examples"
#: [s] an example that runs longer than this has hung
TIMEOUT = 900
#: script -> (arguments for a small run, needs the simulator or a long run)
SMALL = {
    "decide_from_gambit.py": ([], False),
    "explore_learn_imitate.py": (["--trials", "1", "--workers", "1"], True),
    "reproduce_paper.py": (["--robot", "scripted", "--trials", "1", "--executions", "1",
                            "--workers", "1"], True),
    "gym_baseline.py": (["--robot", "scripted", "--trials", "1", "--eval", "1"], False),
    "interop/lerobot_sources.py": (["out"], False),
}
#: scripts that run in another environment (``make interop``)
ELSEWHERE = {"interop/lerobot_load.py": "lerobot"}


def _scripts() -> list[str]:
    """Every runnable script under examples/ (files of a package folder are its modules)."""
    return sorted(str(p.relative_to(EXAMPLES)) for p in EXAMPLES.rglob("*.py")
                  if not (p.parent / "__init__.py").exists() and not p.name.startswith("_"))


def _param(name: str):  # noqa: ANN202
    slow = SMALL.get(name, ([], True))[1]
    return pytest.param(name, id=name, marks=[pytest.mark.slow] if slow else [])


@pytest.mark.parametrize("name", [_param(n) for n in _scripts()])
def test_example_runs(name: str, tmp_path: Path) -> None:
    if name in ELSEWHERE:
        if importlib.util.find_spec(ELSEWHERE[name]) is None:
            pytest.skip(f"needs {ELSEWHERE[name]} (make interop)")
    args = SMALL.get(name, ([], True))[0]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p))
    env.setdefault("MUJOCO_GL", "egl")
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 0, f"{name} {' '.join(args)}:\n{done.stdout[-2000:]}" \
                                 f"{done.stderr[-3000:]}"
    assert done.stdout.strip(), f"{name} printed nothing"


def test_every_example_with_flags_takes_them() -> None:
    for name in SMALL:
        assert (EXAMPLES / name).exists(), f"examples/{name} is gone: update SMALL"
