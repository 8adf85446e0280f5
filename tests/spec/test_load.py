"""Domain files: the shipped ones, today's minimal format, and every bad-file case."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from likeme.core import Domain, DomainError, UnknownNameError
from likeme.spec import DomainSpec, load_domain

ROOT = Path(__file__).resolve().parents[2]
FOUR = ROOT / "examples" / "domains" / "four-regions.toml"


def test_the_default_is_the_papers_domain():
    spec = load_domain(None)
    assert spec.source == "paper"
    assert spec.domain == Domain.default()
    assert spec.outside_state == "off_table"
    assert [r.reachable for r in spec.regions.values()] == [True, True, False]
    assert spec.actions["push_right"].skill == "push"
    assert spec.actions["push_right"].target == "right"
    assert spec.kinds["pear"].builtin == "pear"
    assert spec.motion(lifted=True) == "place" and spec.motion(lifted=False) == "push"
    assert spec.table.radius == pytest.approx(0.6)


def test_four_regions_has_a_centre_band_and_a_mug():
    spec = load_domain(FOUR)
    assert spec.domain.states == ("left", "centre", "right", "off_table")
    assert spec.state_of([0.2, 0.05]) == "centre"
    assert spec.state_of([0.2, 0.15]) == "left"
    assert spec.state_of([0.2, -0.15]) == "right"
    assert spec.state_of([0.0, 0.65]) == "off_table"
    mug = spec.kinds["mug"]
    assert mug.builtin is None and len(mug.geoms) == 2 and mug.mass == 0.12
    assert spec.domain.mimic(motion="push", final="centre") == "push_centre"


@pytest.mark.parametrize("path", [None, FOUR])
def test_round_trip_through_json(path):
    spec = load_domain(path)
    again = DomainSpec.from_dict(json.loads(json.dumps(spec.to_dict())), where="log")
    assert again == spec and again.digest == spec.digest
    assert again.domain == spec.domain and again.source == "log"


def test_digest_changes_with_the_geometry(tmp_path):
    text = FOUR.read_text().replace("range = [-0.1, 0.1]", "range = [-0.1, 0.12]")
    text = text.replace("offset = 0.1\ncentre = [0.05, 0.32]",
                        "offset = 0.12\ncentre = [0.05, 0.32]")
    path = tmp_path / "wider.toml"
    path.write_text(text)
    assert load_domain(path).digest != load_domain(FOUR).digest


def test_todays_minimal_files_keep_working(tmp_path):
    paper_like = tmp_path / "three.toml"
    paper_like.write_text('states = ["a", "b", "gone"]\nkinds = ["pear"]\n'
                          'actions = ["lift_a", "lift_b", "lift_gone", "shove_gone"]\n')
    spec = load_domain(paper_like)
    assert spec.state_of([0.1, 0.3]) == "a" and spec.state_of([0.1, -0.3]) == "b"
    assert spec.state_of([0.0, 0.9]) == "gone"                 # the paper's regions by position
    assert spec.actions["shove_gone"].skill == "shove"
    assert spec.actions["shove_gone"].target == "gone"
    two = tmp_path / "two.toml"
    two.write_text('states = ["a", "b"]\nactions = ["x"]\nkinds = ["cube"]\n')
    spec = load_domain(two)
    assert spec.domain == Domain.from_toml(two) and not spec.has_geometry
    assert "cube" not in spec.kinds
    with pytest.raises(DomainError, match=r"two\.toml: the domain declares no \[regions\]"):
        spec.state_of([0.0, 0.0])


_TOP = 'states = ["a", "b", "out"]\nactions = ["push_a", "push_b", "push_out"]\n'
_HEAD = _TOP + 'kinds = ["pear"]\n'
_A = '[regions.a]\nshape = "half_plane"\nnormal = [0, 1]\n'
_B = '[regions.b]\nshape = "half_plane"\nnormal = [0, -1]\n'
_OUT = '[regions.out]\nshape = "outside"\ncentre = [0, 0.9]\n'


@pytest.mark.parametrize("text, key, match", [
    (_HEAD + "colour = 3\n", "colour", "unknown key; valid: description, states"),
    (_HEAD + _A + "wobble = 1\n" + _B + _OUT, "regions.a.wobble", "unknown key"),
    (_HEAD + _A + _B, "regions", r"missing \[regions.out\]"),
    (_HEAD + _A + _B.replace("[regions.b]", "[regions.c]") + _OUT, "regions.c",
     "is not a state"),
    (_HEAD + _A + _B + _OUT.replace('"outside"', '"band"\nnormal = [0, 1]\nrange = [0, 1]'),
     "regions", r"no region holds the point"),
    (_HEAD + _A + _B.replace("[0, -1]\n", "[0, -1]\noffset = -0.1\n") + _OUT, "regions.b",
     "overlaps regions.a"),
    (_HEAD + _A + _B + _OUT + '[regions.c]\nshape = "disc"\ncentre = [0, 0.3]\nradius = 0.1\n',
     "regions.c", "is not a state"),
    (_HEAD.replace('"out"]', '"out", "lost"]') + _A + _B + _OUT
     + '[regions.lost]\nshape = "disc"\ncentre = [0.2, 0.3]\nradius = 0.05\n',
     "regions.lost", "overlaps regions.a"),
    (_HEAD.replace('"out"]', '"out", "far"]') + _A + _B + _OUT
     + '[regions.far]\nshape = "disc"\ncentre = [3, 3]\nradius = 0.05\n',
     "regions.far", "is empty"),
    (_HEAD + _A + 'spawn = { x = [0, 0.1], y = [-0.3, -0.2] }\n' + _B + _OUT,
     "regions.a.spawn", "holds no point of the region"),
    (_HEAD + _A + 'shape = "hexagon"\n', "regions.a", "duplicate|Cannot overwrite|TOML"),
    (_TOP + 'shapes = ["pear"]\n' + _A + _B + _OUT, "shapes", "unknown key"),
    ('states = ["a", "b", "out"]\nkinds = ["pear"]\n'
     '[actions.go]\nskill = "push"\ntarget = "nowhere"\n' + _A + _B + _OUT,
     "actions.go.target", "unknown state 'nowhere'; valid: a, b, out"),
    ('states = ["a", "b", "out"]\nkinds = ["pear"]\n'
     '[actions.go]\nskill = "push"\ntarget = "a"\n'
     '[actions.away]\nskill = "push"\ntarget = "out"\n' + _A + _B + _OUT,
     "regions.b", "is unreachable: no action targets it"),
    (_TOP + _A + _B + _OUT + '[kinds.cube]\nmass = 0.1\nmesh = "cube.stl"\n',
     "kinds.cube.mesh", "cannot read"),
    (_TOP + _A + _B + _OUT + '[kinds.cube]\nmass = 0.1\nbuiltin = "pear"\n'
     'geoms = [{type = "box", size = [0.1, 0.1, 0.1]}]\n',
     "kinds.cube", "exactly one of builtin, geoms"),
    (_TOP + _A + _B + _OUT + '[kinds.cube]\nmass = 0.1\n'
     'geoms = [{type = "cone", size = [0.1]}]\n',
     "kinds.cube.geoms[0].type", "unknown primitive 'cone'; valid: box"),
    (_TOP + _A + _B + _OUT + '[kinds.cube]\nmass = 0.1\n'
     'geoms = [{type = "box", size = [0.1, 0.1]}]\n',
     "kinds.cube.geoms[0].size", "must be a list of 3 numbers"),
    ("horizon = 0\n" + _HEAD + _A + _B + _OUT, "horizon", "must be a whole number >= 1"),
    (_HEAD + _A + 'reachable = "yes"\n' + _B + _OUT, "regions.a.reachable",
     "must be true or false"),
    (_HEAD + "[table]\nshape = \"disc\"\nradius = -1\n" + _A + _B + _OUT, "table.radius",
     "must be > 0"),
    (_HEAD + _A + _B + _OUT.replace('centre = [0, 0.9]\n', ''), "regions.out",
     "an outside region needs centre"),
    (_HEAD + _A + _B + _OUT + '[scene]\nlay_with = ["pull_a"]\n', "scene.lay_with",
     "unknown action with a skill 'pull_a'; valid: push_a, push_b, push_out"),
    (_HEAD + _A + _B + _OUT + '[scene]\nlay_with = "push_a"\n', "scene.lay_with",
     "must be a list of action names"),
    (_HEAD + _A + _B + _OUT + '[scene]\nlay = ["push_a"]\n', "scene.lay",
     "unknown key; valid: lay_with"),
])
def test_a_bad_file_is_one_line_naming_file_and_key(tmp_path, text, key, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises((DomainError, UnknownNameError), match=match) as info:
        load_domain(path)
    message = str(info.value)
    assert str(path) in message and "\n" not in message
    if "TOML" not in message:
        assert key in message


def test_unreadable_and_oversized_files(tmp_path):
    with pytest.raises(DomainError, match="nope.toml: no such domain file"):
        load_domain(tmp_path / "nope.toml")
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (1024 * 1024 + 10))
    with pytest.raises(DomainError, match="more than the limit of"):
        load_domain(big)


def test_a_mesh_kind_names_the_file_relative_to_the_domain(tmp_path):
    (tmp_path / "cube.stl").write_bytes(b"solid cube\nendsolid cube\n")
    path = tmp_path / "mesh.toml"
    path.write_text(_TOP + _A + _B + _OUT + '[kinds.cube]\nmass = 0.1\nmesh = "cube.stl"\n')
    assert load_domain(path).kinds["cube"].mesh == str(tmp_path / "cube.stl")


def test_costs_rules_and_horizon_are_kept_raw(tmp_path):
    path = tmp_path / "extra.toml"
    path.write_text("horizon = 3\n" + _HEAD + _A + _B + _OUT + "[costs]\nask = 2.5\n"
                    "[rules.fragile]\nkinds = [\"pear\"]\ntarget = \"a\"\n")
    spec = load_domain(path)
    assert spec.horizon == 3 and spec.costs == {"ask": 2.5}
    assert spec.rules == {"fragile": {"kinds": ["pear"], "target": "a"}}
    assert DomainSpec.from_dict(spec.to_dict()) == spec


def test_a_bad_rule_names_file_and_key(tmp_path):
    path = tmp_path / "rules.toml"
    path.write_text(_HEAD + _A + _B + _OUT + "[rules.fragile]\ntarget = \"nowhere\"\n")
    with pytest.raises(DomainError, match=r"rules\.toml: rules\.fragile\.target: unknown state"):
        load_domain(path)
