"""The layer rule, read from the folders: a lower layer never imports a higher one;
likeme.base imports nothing but numpy and the standard library, likeme.core adds only
scipy.special (the Beta quantiles of the uncertainty room), and every folder says in its
__init__ docstring what it is."""

from __future__ import annotations

import ast
import os
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "likeme"

# Every top-level folder and module of likeme, with its layer, lowest first. A module may
# import likeme modules of its own layer or lower only. A dotted key (``world.arms``) gives
# a subfolder its own row. A new top-level folder fails test_every_folder_has_a_layer
# until it has a row here (and, for the low layers, a row in THIRD_PARTY).
LAYERS = {
    "base": 0,  # files, locks, errors, extras, seeds: stdlib and numpy only
    "core": 1,  # the mind: learning, decisions, uncertainty, planning, tidying
    "spec": 2,  # the domain file
    "continuous": 2,  # continuous positions and the Gaussian-process self-model
    "perception": 3,  # frames -> object states
    "robot": 4,  # the Robot protocol, its conformance checker, the scripted robot
    "world": 5,  # the MuJoCo tabletop standing in for a robot
    "world.arms": 5,  # arm models for the simulated tabletop
    "loops": 6,  # explore, watch, imitate, pursue, tidy: everything that drives a robot
    "testing": 7,  # the public import path of check_robot and ScriptedRobot
    "experiments": 7,  # the paper's figures and tables, the studies
    "io": 7,  # other tools' formats: BIF out, ROS 2 bags in, LeRobot out
    "envs": 7,  # Gymnasium environments over a Robot
    "commands": 8,  # one module per CLI command
    "cli": 8,
    "__main__": 8,  # python -m likeme: the CLI
    "__init__": 9,  # the package __init__
}
# Entries of likeme/ that hold no code.
NOT_CODE = {"data", "py.typed", "__pycache__"}
# What each low layer may import besides the standard library: a top-level package, or
# one dotted submodule (and its children) only, e.g. scipy.special but not scipy.stats.
THIRD_PARTY = {
    "base": {"numpy"},
    "core": {"numpy", "scipy.special"},
    "spec": {"numpy"},
    "continuous": {"numpy", "scipy", "sklearn", "threadpoolctl"},  # sklearn: inside the fit
    "perception": {"numpy", "cv2"},
    "robot": {"numpy", "cv2"},
}
# The one module that may import Ray (an extra): the ray executor.
RAY_MODULES = {"likeme.loops.explore.ray_pool"}


def _allowed(name: str, allowed: set[str]) -> bool:
    return any(name == a or name.startswith(a + ".") for a in allowed)


def _layer(module: str) -> int:
    rel = module.removeprefix("likeme").removeprefix(".") or "__init__"
    best = max((k for k in LAYERS if rel == k or rel.startswith(k + ".")), key=len)
    return LAYERS[best]


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
    return found


MODULES = sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module_name(p))
def test_no_upward_imports(path: Path) -> None:
    me = _module_name(path)
    for lineno, name in _imports(path):
        if name == "likeme" or name.startswith("likeme."):
            assert _layer(name) <= _layer(me) or name == me, (
                f"{path.name}:{lineno}: {me} (layer {_layer(me)}) imports {name} "
                f"(layer {_layer(name)})")


def test_every_folder_has_a_layer() -> None:
    """ls likeme shows the layers: every folder and module there has a row in LAYERS (and
    every row names something that exists, apart from folders other work adds)."""
    entries = {p.stem if p.suffix == ".py" else p.name for p in PACKAGE.iterdir()} - NOT_CODE
    assert not entries - set(LAYERS), f"add to LAYERS: {sorted(entries - set(LAYERS))}"


@pytest.mark.parametrize("folder", sorted(p for p in PACKAGE.rglob("*") if p.is_dir()
                                          and p.name != "__pycache__" and any(p.glob("*.py"))),
                         ids=lambda p: _module_name(p / "__init__.py"))
def test_every_folder_says_what_it_is(folder: Path) -> None:
    init = folder / "__init__.py"
    assert init.exists(), f"{folder} has modules but no __init__.py"
    assert ast.get_docstring(ast.parse(init.read_text())), f"{init}: no docstring"


@pytest.mark.parametrize("part", sorted(THIRD_PARTY))
def test_low_layers_import_only_what_they_may(part: str) -> None:
    allowed = THIRD_PARTY[part] | set(sys.stdlib_module_names) | {"likeme"}
    folder = PACKAGE / part
    if not folder.exists():
        pytest.skip(f"likeme/{part} does not exist (yet)")
    for path in sorted(folder.rglob("*.py")):
        for lineno, name in _imports(path):
            assert _allowed(name, allowed), f"{path}:{lineno}: {part} may not import {name}"


def test_the_allowance_is_one_submodule() -> None:
    allowed = THIRD_PARTY["core"]
    assert _allowed("scipy.special", allowed)
    assert _allowed("scipy.special._ufuncs", allowed)
    assert not _allowed("scipy", allowed)
    assert not _allowed("scipy.stats", allowed)
    assert not _allowed("scipyx", allowed)


def test_optional_dependencies_load_only_when_used() -> None:
    """likeme.io and likeme.envs import their extras (rosbags, pyarrow, av, gymnasium) only
    inside the functions that need them, except envs, whose point is gymnasium."""
    import subprocess

    code = ("import sys, likeme.io, likeme.cli; bad = sorted(m for m in ('rosbags', 'pyarrow', "
            "'av', 'gymnasium', 'pgmpy') if m in sys.modules); print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


@pytest.mark.parametrize("part", ["likeme.base", "likeme.core", "likeme.spec"])
def test_low_layers_are_importable_without_heavy_dependencies(part: str) -> None:
    import subprocess

    code = (f"import sys, {part}; bad = sorted(m for m in ('mujoco', 'mink', 'cv2', "
            "'matplotlib', 'pgmpy', 'ray') if m in sys.modules); print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module_name(p))
def test_only_the_ray_executor_imports_ray(path: Path) -> None:
    if _module_name(path) in RAY_MODULES:
        return
    for lineno, name in _imports(path):
        assert name.split(".")[0] != "ray", f"{path.name}:{lineno}: imports {name}"


def test_the_whole_package_loads_without_ray() -> None:
    import subprocess

    code = ("import sys; import likeme, likeme.loops.explore, likeme.experiments, likeme.cli; "
            "print('ray' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "MUJOCO_GL": "egl"})
    assert out.stdout.strip() == "False"


def test_core_has_no_import_cycle() -> None:
    """Every import counts, TYPE_CHECKING ones included: core's modules form a DAG."""
    folder = PACKAGE / "core"
    graph = {_module_name(p): {n for _, n in _imports(p) if n.startswith("likeme.core.")}
             for p in sorted(folder.rglob("*.py")) if p.name != "__init__.py"}
    done: set[str] = set()

    def visit(node: str, path: tuple[str, ...]) -> None:
        assert node not in path, "import cycle: " + " -> ".join((*path, node))
        if node in done:
            return
        for nxt in sorted(graph.get(node, ())):
            visit(nxt, (*path, node))
        done.add(node)

    for module in graph:
        visit(module, ())
