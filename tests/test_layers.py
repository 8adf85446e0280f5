"""The layer rule: a lower layer never imports a higher one, and likeme.core imports
nothing but numpy, scipy.special (the Beta quantiles of the uncertainty module) and the
standard library (likeme.spec, the domain file, adds only likeme.core)."""

from __future__ import annotations

import ast
import os
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "likeme"

# Layer of each part of the package, lowest first. A module may import likeme
# modules of its own layer or lower only.
LAYERS = {
    "likeme.core": 0,
    "likeme.spec": 1,
    "likeme.perception": 2,
    "likeme.robot": 3,
    "likeme.world": 4,
    "likeme.table_view": 4,  # re-perceiving named objects through the robot's camera
    "likeme.explore": 5,
    "likeme.imitate": 5,
    "likeme.pursue": 5,
    "likeme.tidy_loop": 5,
    "likeme.seen": 5,
    "likeme.testing": 5,  # conformance checker and scripted robot: run the loops' parts
    "likeme.continuous": 5,  # positions, parameterised actions, the GP self-model
    "likeme.experiments": 6,
    "likeme.io": 6,  # other tools' formats: BIF out, ROS 2 bags in, LeRobot out
    "likeme.envs": 6,  # Gymnasium environments over a Robot
    "likeme.commands": 7,
    "likeme.cli": 7,
    "likeme": 8,  # the package __init__
}
# What each low layer may import besides the standard library: a top-level package, or
# one dotted submodule (and its children) only, e.g. scipy.special but not scipy.stats.
THIRD_PARTY = {
    "likeme.core": {"numpy", "scipy.special"},
    "likeme.spec": {"numpy"},
    "likeme.perception": {"numpy", "cv2"},
    # the GP self-model: scikit-learn fits it (imported only inside the fit)
    "likeme.continuous": {"numpy", "scipy", "sklearn", "threadpoolctl"},
}
# The one module that may import Ray (an extra): the ray executor.
RAY_MODULES = {"likeme.explore.ray_pool"}


def _allowed(name: str, allowed: set[str]) -> bool:
    return any(name == a or name.startswith(a + ".") for a in allowed)


def _layer(module: str) -> int:
    best = max((k for k in LAYERS if module == k or module.startswith(k + ".")), key=len)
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


@pytest.mark.parametrize("part", sorted(THIRD_PARTY))
def test_low_layers_import_only_what_they_may(part: str) -> None:
    allowed = THIRD_PARTY[part] | set(sys.stdlib_module_names) | {"likeme"}
    folder = PACKAGE / part.split(".", 1)[1]
    for path in sorted(folder.rglob("*.py")):
        for lineno, name in _imports(path):
            assert _allowed(name, allowed), f"{path}:{lineno}: {part} may not import {name}"


def test_the_allowance_is_one_submodule() -> None:
    allowed = THIRD_PARTY["likeme.core"]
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
            "'av', 'gymnasium', 'pgmpy', 'sklearn') if m in sys.modules); print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


@pytest.mark.parametrize("part", ["likeme.core", "likeme.spec"])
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

    code = ("import sys; import likeme, likeme.explore, likeme.experiments, likeme.cli; "
            "print('ray' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "MUJOCO_GL": "egl"})
    assert out.stdout.strip() == "False"


def test_core_has_no_import_cycle() -> None:
    """Every import counts, TYPE_CHECKING ones included: core's modules form a DAG."""
    folder = PACKAGE / "core"
    graph = {_module_name(p): {n for _, n in _imports(p) if n.startswith("likeme.core.")}
             for p in sorted(folder.glob("*.py")) if p.name != "__init__.py"}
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
