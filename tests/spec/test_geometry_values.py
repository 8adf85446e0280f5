"""Degenerate geometry is one line naming the key, before any numpy warning: a repeated
polygon vertex, a (near-)zero normal, a centre outside its region, a polygon over the
limit of points or whose edges meet; a valid file is unchanged. Polygons at the limit
load; a polygon's depth, clipped to a reach or not, agrees with a plain reference."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.base.errors import DomainError
from likeme.base.limits import MAX_POLYGON_POINTS
from likeme.spec import load_domain
from likeme.spec.polygon import crossing_edges, polygon_depth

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


def _region_polygon(points) -> str:
    return ('[regions.a]\nshape = "polygon"\npoints = ' + str([list(p) for p in points])
            + '\ncentre = [0.0, 0.1]\n')


@pytest.mark.parametrize("points, match", [
    ([(-2, 0), (2, 0), (-1, 2), (2, 2)], r"edge points\[1\]-points\[2\] meets edge "
                                         r"points\[3\]-points\[0\]"),        # a bow tie
    ([(-2, 0), (2, 0), (1, 0), (0, 2)], r"edge points\[0\]-points\[1\] meets edge "
                                        r"points\[1\]-points\[2\]"),         # folds back
    ([(-2, 0), (2, 0), (2, 2), (0, 0), (-2, 2)], r"edge points\[0\]-points\[1\] meets "
                                                 r"edge points\[2\]-points\[3\]"),  # touches
])
def test_a_polygon_whose_edges_meet_is_one_line(tmp_path, points, match):
    with pytest.raises(DomainError, match=r"regions\.a\.points: " + match) as info:
        _load(tmp_path, _HEAD + _region_polygon(points) + _B + _OUT)
    assert "\n" not in str(info.value)


def test_polygons_at_the_limit_of_points_load(tmp_path):
    """A star table and a half-disc region of MAX_POLYGON_POINTS points each (the timing
    is benchmarks/polygons.py): their states are the regions' own."""
    n = MAX_POLYGON_POINTS
    star = [(round(float(r * np.cos(a)), 6), round(float(r * np.sin(a)), 6))
            for i in range(n) for a, r in [(2 * np.pi * i / n, 0.8 if i % 2 == 0 else 0.7)]]
    half = [(round(float(2 * np.cos(np.pi * i / (n - 3))), 6),
             round(float(2 * np.sin(np.pi * i / (n - 3))), 6)) for i in range(n - 2)]
    table = '[table]\nshape = "polygon"\npoints = ' + str([list(p) for p in star]) + "\n"
    spec = _load(tmp_path, _HEAD + table + _region_polygon(half) + _B + _OUT)
    assert len(spec.regions["a"].shape.points) == n - 2
    assert [spec.state_of(p) for p in ([0, 0.3], [0, -0.3], [0, 0.85], [0.0, 0.9])] == \
           ["a", "b", "out", "out"]


@st.composite
def _polygon_and_points(draw):
    n = draw(st.integers(3, 40))
    angles = np.sort(draw(st.lists(st.floats(0, 2 * np.pi, exclude_max=True), min_size=n,
                                   max_size=n, unique=True)))
    radii = np.array(draw(st.lists(st.floats(0.1, 1.0), min_size=n, max_size=n)))
    vertices = np.round(np.stack([radii * np.cos(angles), radii * np.sin(angles)], 1), 2)
    points = np.round(np.array(draw(st.lists(st.tuples(st.floats(-1.2, 1.2),
                                                       st.floats(-1.2, 1.2)),
                                             min_size=1, max_size=50))), 2)
    return vertices, points


def _reference_depth(vertices, p) -> float:
    """One point, edge by edge in plain Python: even-odd crossings and segment distance."""
    inside, dist = False, np.inf
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        ab = b - a
        t = min(1.0, max(0.0, float((p - a) @ ab) / float(ab @ ab)))
        dist = min(dist, float(np.hypot(*(p - (a + t * ab)))))
        if (a[1] > p[1]) != (b[1] > p[1]):
            inside ^= bool(p[0] < a[0] + (p[1] - a[1]) * ab[0] / ab[1])
    return dist if inside else -dist


@settings(max_examples=60, deadline=None)
@given(_polygon_and_points(), st.sampled_from([0.005, 0.05, 1.0]))
def test_polygon_depth_with_and_without_reach_agree_with_a_reference(case, reach):
    vertices, points = case
    if len(np.unique(vertices, axis=0)) < len(vertices):
        return  # a domain file refuses repeated vertices
    want = np.array([_reference_depth(vertices, p) for p in points])
    full = polygon_depth(vertices, points)
    near = polygon_depth(vertices, points, reach=reach)
    np.testing.assert_allclose(full, want, rtol=0, atol=1e-12)
    np.testing.assert_allclose(near, np.clip(want, -reach, reach), rtol=0, atol=1e-12)
    assert np.array_equal(near >= 0, want >= 0) and np.array_equal(full >= 0, want >= 0)


def test_crossing_edges_of_a_simple_polygon_is_none():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert crossing_edges(square) is None
    assert crossing_edges(square[[0, 2, 1, 3]]) == (0, 2)
