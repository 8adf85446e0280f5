"""Values MuJoCo would choke on are refused before MuJoCo sees them, one line naming the
key: a geom size of 1e-300, a mass of 1e-300, condim = true; a description that is not a
string; and on the command line an empty --address or a robot module that exits."""

from __future__ import annotations

import pytest

from likeme.base.errors import DataError, DomainError
from likeme.cli import main
from likeme.loops.explore.factory import load_factory
from likeme.spec import load_domain

_HEAD = ('states = ["a", "b", "out"]\nactions = ["push_a", "push_b", "push_out"]\n'
         '[regions.a]\nshape = "half_plane"\nnormal = [0, 1]\n'
         '[regions.b]\nshape = "half_plane"\nnormal = [0, -1]\n'
         '[regions.out]\nshape = "outside"\ncentre = [0, 0.9]\n')
_CUBE = '[kinds.cube]\nmass = 0.1\ngeoms = [{type = "box", size = [0.02, 0.02, 0.02]}]\n'


@pytest.mark.parametrize("text, match", [
    (_HEAD + _CUBE.replace("[0.02, 0.02, 0.02]", "[1e-300, 0.02, 0.02]"),
     r"kinds\.cube\.geoms\[0\]\.size: every size must be in 0\.0001\.\.2 m"),
    (_HEAD + _CUBE.replace("[0.02, 0.02, 0.02]", "[0.02, 50, 0.02]"),
     r"kinds\.cube\.geoms\[0\]\.size: every size must be in"),
    (_HEAD + _CUBE.replace("mass = 0.1", "mass = 1e-300"),
     r"kinds\.cube\.mass: must be in 0\.001\.\.100 kg"),
    (_HEAD + _CUBE + "condim = true\n", r"kinds\.cube\.condim: unknown condim True"),
    (_HEAD + _CUBE + "condim = 5\n", r"kinds\.cube\.condim: unknown condim 5"),
    ("description = { a = 1 }\n" + _HEAD + _CUBE, r"description: must be a string"),
    ("description = 3\n" + _HEAD + _CUBE, r"description: must be a string"),
])
def test_a_value_mujoco_would_choke_on_is_one_line(tmp_path, text, match):
    path = tmp_path / "d.toml"
    path.write_text(text)
    with pytest.raises(DomainError, match=match) as info:
        load_domain(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_a_valid_cube_loads(tmp_path):
    path = tmp_path / "d.toml"
    path.write_text('description = "a cube"\n' + _HEAD + _CUBE + "condim = 4\n")
    spec = load_domain(path)
    assert spec.kinds["cube"].condim == 4 and spec.description == "a cube"


@pytest.mark.parametrize("address", ["", "  "])
def test_an_empty_address_is_refused(tmp_path, capsys, address):
    code = main(["explore", "--executor", "ray", "--address", address, "--workers", "1",
                 "--log", str(tmp_path / "l.jsonl")])
    err = capsys.readouterr().err
    assert code == 2 and "--address must be HOST:PORT" in err and err.count("\n") == 1
    assert not (tmp_path / "l.jsonl").exists()


def test_a_robot_module_that_exits_is_an_error_not_exit_0(tmp_path, monkeypatch):
    (tmp_path / "exits_robot.py").write_text("import sys\nsys.exit(0)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(DataError, match=r"importing 'exits_robot' called sys\.exit\(0\)"):
        load_factory("exits_robot:make")
