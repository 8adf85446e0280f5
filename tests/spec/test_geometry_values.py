"""Degenerate geometry is one line naming the key, before any numpy warning: a repeated
polygon vertex, a (near-)zero normal, a centre outside its region, a polygon over the
limit of points; a valid file is unchanged."""

from __future__ import annotations

import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.base.errors import DomainError
from likeme.base.limits import MAX_POLYGON_POINTS
from likeme.spec import load_domain

_HEAD = ('states = ["a", "b", "out"]\nactions = ["push_a", "push_b", "push_out"]\n'
         'kinds = ["pear"]\n')
_A = '[regions.a]\nshape = "half_plane"\nnormal = [0, 1]\n'
_B = '[regions.b]\nshape = "half_plane"\nnormal = [0, -1]\n'
_OUT = '[regions.out]\nshape = "outside"\ncentre = [0, 0.9]\n'
_SQUARE = '[table]\nshape = "polygon"\npoints = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], ' \
          '[-0.5, 0.5]]\n'


def _load(tmp_path, text):
    path = tmp_path / "d.toml"
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy warning on the way
        return load_domain(path)


@pytest.mark.parametrize("text, match", [
    (_HEAD + _SQUARE.replace("[0.5, 0.5]", "[0.5, -0.5]") + _A + _B + _OUT,
     r"table\.points\[2\]: repeats point 1 \[0\.5, -0\.5\]"),
    (_HEAD + _A.replace("[0, 1]", "[0, 1e-320]") + _B + _OUT,
     r"regions\.a\.normal: must not be the zero vector"),
    (_HEAD + _A.replace("[0, 1]", "[0.0, 0.0]") + _B + _OUT,
     r"regions\.a\.normal: must not be the zero vector"),
    (_HEAD + _A + "centre = [0.05, -0.3]\n" + _B + _OUT,
     r"regions\.a\.centre: \[0\.05, -0\.3\] is not in the region: .*on the table"),
    (_HEAD + _A + "centre = [0.0, 3.0]\n" + _B + _OUT,
     r"regions\.a\.centre: \[0\.0, 3\.0\] is not in the region"),
    (_HEAD + _A + _B + _OUT.replace("[0, 0.9]", "[0, 0.1]\nspawn = { x = [0, 0.1], "
                                                "y = [0.8, 0.9] }"),
     r"regions\.out\.centre: \[0\.0, 0\.1\] is not in the region: .*off the table"),
    (_HEAD + "[table]\nshape = \"polygon\"\npoints = ["
     + ", ".join(f"[{i}, {i * i}]" for i in range(MAX_POLYGON_POINTS + 1)) + "]\n"
     + _A + _B + _OUT, rf"table\.points: {MAX_POLYGON_POINTS + 1} points, more than the limit"),
])
def test_degenerate_geometry_is_one_line_naming_the_key(tmp_path, text, match):
    with pytest.raises(DomainError, match=match) as info:
        _load(tmp_path, text)
    assert "\n" not in str(info.value)


def test_a_square_table_with_centres_in_their_regions_loads(tmp_path):
    spec = _load(tmp_path, _HEAD + _SQUARE + _A + "centre = [0.0, 0.2]\n" + _B + _OUT)
    assert spec.regions["a"].centre == (0.0, 0.2)


@settings(max_examples=25, deadline=None)
@given(st.floats(min_value=1e-6, max_value=1e6))
def test_every_normal_with_a_direction_is_accepted(tmp_path_factory, y):
    tmp = tmp_path_factory.mktemp("n")
    text = _HEAD + _A.replace("[0, 1]", f"[0.0, {y!r}]") + _B + _OUT
    assert _load(tmp, text).regions["a"].shape is not None
