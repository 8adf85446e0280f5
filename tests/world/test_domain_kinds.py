"""Kinds from a domain file: primitives, an MJCF fragment, a mesh; broken files refused
with one line naming the file and the key; other tables than the paper's disc."""
# ruff: noqa: E402  (MUJOCO_GL must be chosen before mujoco is imported)

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import struct
from pathlib import Path

import numpy as np
import pytest

from likeme.base.errors import DomainError
from likeme.spec import load_domain
from likeme.world import Tabletop
from likeme.world.tabletop import check_domain

PAPER = Path(__file__).resolve().parents[2] / "likeme" / "data" / "domains" / "paper.toml"
HALF = 0.03  # [m] half size of the test cube


def _cube_stl(path: Path) -> None:
    """A binary STL cube of half size HALF centred at the origin."""
    v = np.array([[x, y, z] for x in (-HALF, HALF) for y in (-HALF, HALF) for z in (-HALF, HALF)])
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    out = bytearray(b"\0" * 80) + struct.pack("<I", len(faces))
    for f in faces:
        out += struct.pack("<12fH", 0, 0, 0, *v[f[0]], *v[f[1]], *v[f[2]], 0)
    path.write_bytes(bytes(out))


def _domain(tmp_path: Path, kind: str, table: str = "") -> Path:
    text = PAPER.read_text()
    text = text.replace('[kinds.chicken]\nbuiltin = "chicken"', kind)
    if table:
        start = text.index("[table]")
        text = text[:start] + table + text[text.index("[regions.left]"):]
    path = tmp_path / "domain.toml"
    path.write_text(text)
    return path


def test_an_mjcf_fragment_kind_rests_on_the_table(tmp_path):
    (tmp_path / "cube.xml").write_text(f'<geom type="box" size="{HALF} {HALF} {HALF}" '
                                       'mass="0.1"/>')
    spec = load_domain(_domain(tmp_path, '[kinds.chicken]\nmjcf = "cube.xml"\nmass = 0.1'))
    assert check_domain(spec)["chicken"] == pytest.approx(HALF)
    table = Tabletop(domain=spec, width=160, height=120)
    table.reset({"c": ("chicken", "left")}, seed=3)
    assert table.state("c") == "left"
    assert abs(table.data.xpos[table.model.body("c").id][2] - HALF) < 0.003  # settled, upright


def test_a_mesh_kind_compiles_and_rests_on_the_table(tmp_path):
    _cube_stl(tmp_path / "cube.stl")
    spec = load_domain(_domain(tmp_path, '[kinds.chicken]\nmesh = "cube.stl"\nmass = 0.1'))
    assert check_domain(spec)["chicken"] == pytest.approx(HALF, abs=1e-6)
    table = Tabletop(domain=spec, width=160, height=120)
    table.reset({"c": ("chicken", "right")}, seed=4)
    assert table.state("c") == "right"


@pytest.mark.parametrize("kind, key", [
    ('[kinds.chicken]\nmjcf = "bad.xml"\nmass = 0.1', "kinds.chicken.mjcf"),
    ('[kinds.chicken]\nmesh = "bad.stl"\nmass = 0.1', "kinds.chicken.mesh"),
])
def test_a_kind_that_does_not_compile_is_one_line(tmp_path, kind, key):
    (tmp_path / "bad.xml").write_text('<geom type="box" size="oops"/>')
    (tmp_path / "bad.stl").write_bytes(b"not a mesh at all")
    path = _domain(tmp_path, kind)
    with pytest.raises(DomainError, match="MuJoCo cannot build the kind") as info:
        Tabletop(domain=load_domain(path))
    assert str(path) in str(info.value) and key in str(info.value)
    assert "\n" not in str(info.value)


def test_a_rectangular_table_is_built_and_its_corner_is_on_it(tmp_path):
    rect = '[table]\nshape = "rectangle"\nx = [-0.6, 0.6]\ny = [-0.55, 0.55]\n\n'
    spec = load_domain(_domain(tmp_path, '[kinds.chicken]\nbuiltin = "chicken"', rect))
    table = Tabletop(domain=spec, width=160, height=120)
    assert table.camera.table_radius == pytest.approx(np.hypot(0.6, 0.55))
    table.reset({"c": ("chicken", "left")}, seed=5)
    geom = table.model.geom("table_top")
    np.testing.assert_allclose(geom.size[:2], (0.6, 0.55))
    assert spec.state_of((0.55, 0.5)) == "left"        # a corner beyond the paper's disc


def test_a_domain_without_regions_or_with_an_unknown_skill_is_refused(tmp_path):
    path = tmp_path / "names.toml"
    path.write_text('states = ["a", "b"]\nactions = ["x"]\nkinds = ["pear"]\n')
    with pytest.raises(DomainError, match="the simulator needs"):
        Tabletop(domain=load_domain(path))
    text = PAPER.read_text().replace('skill = "push"\ntarget = "left"',
                                     'skill = "throw"\ntarget = "left"')
    path.write_text(text)
    with pytest.raises(DomainError, match=r"actions.push_left.skill: the simulator has no "
                                          r"skill 'throw'; valid: place, push"):
        Tabletop(domain=load_domain(path))
