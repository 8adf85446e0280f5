"""How alike kinds are, from the domain file: the kernel of the scaled features written out
by hand, no kind name special, file kinds and names-only domains."""

from __future__ import annotations

import math

import numpy as np
import pytest

from likeme.base.errors import DataError
from likeme.spec import KindSpec, Primitive, load_domain, parse_domain
from likeme.spec.similarity import (
    COLOUR_SCALE,
    MASS_LOG_SCALE,
    SHARED_ALIKE,
    SIZE_LOG_SCALE,
    check_alike_prior,
    kind_similarity,
    resolve_alike,
    similarity_of,
)

_HEAD = {"states": ["a", "b", "out"], "actions": ["push_a", "push_b", "push_out"]}


def _box(mass: float, half: tuple[float, float, float], rgba=(0.5, 0.5, 0.5, 1.0)) -> KindSpec:
    return KindSpec(geoms=(Primitive("box", half),), mass=mass, rgba=rgba)


def test_one_difference_is_the_kernel_of_its_scaled_distance():
    base = _box(0.1, (0.02, 0.03, 0.04))
    heavier = _box(0.4, (0.02, 0.03, 0.04))  # a factor 4: two mass units
    bigger = _box(0.1, (0.04, 0.06, 0.08))  # a factor 2 in each half-extent: sqrt(3) units
    redder = _box(0.1, (0.02, 0.03, 0.04), rgba=(1.0, 0.5, 0.5, 1.0))
    w = similarity_of([base, heavier, bigger, redder])
    assert w[0, 1] == pytest.approx(math.exp(-(math.log(4) / MASS_LOG_SCALE) ** 2 / 2))
    assert w[0, 2] == pytest.approx(math.exp(-3 * (math.log(2) / SIZE_LOG_SCALE) ** 2 / 2))
    assert w[0, 3] == pytest.approx(math.exp(-(0.5 / COLOUR_SCALE) ** 2 / 2))
    assert np.array_equal(w, w.T) and np.all(np.diag(w) == 1) and np.all(w > 0)
    narrow = similarity_of([base, heavier], width=0.5)
    assert narrow[0, 1] == pytest.approx(w[0, 1] ** 4)


def test_a_kind_turned_on_its_side_is_as_alike_and_a_sphere_is_another_shape():
    upright = _box(0.1, (0.02, 0.03, 0.04))
    lying = _box(0.1, (0.04, 0.02, 0.03))
    ball = KindSpec(geoms=(Primitive("sphere", (0.03,)),), mass=0.1, rgba=(0.5, 0.5, 0.5, 1))
    w = similarity_of([upright, lying, ball])
    assert w[0, 1] == 1.0 and w[0, 2] < w[0, 1]


def test_no_kind_name_is_special():
    kinds = {"cup": {"mass": 0.2, "geoms": [{"type": "box", "size": [0.02, 0.02, 0.05]}]},
             "ball": {"mass": 0.05, "geoms": [{"type": "sphere", "size": [0.03]}]},
             "mug": {"mass": 0.3, "geoms": [{"type": "cylinder", "size": [0.04, 0.05]}]}}
    renamed = {f"k{i}": v for i, v in enumerate(kinds.values())}
    a = kind_similarity(parse_domain({**_HEAD, "kinds": kinds}, where="a"))
    b = kind_similarity(parse_domain({**_HEAD, "kinds": renamed}, where="b"))
    assert a is not None and np.array_equal(a, b)
    order = [2, 0, 1]  # the same kinds listed in another order: the same weights, permuted
    again = kind_similarity(parse_domain(
        {**_HEAD, "kinds": {list(kinds)[i]: list(kinds.values())[i] for i in order}}, where="c"))
    assert np.array_equal(again, a[np.ix_(order, order)])


def test_the_paper_kinds_and_a_names_only_domain():
    spec = load_domain(None)
    w = kind_similarity(spec)
    raw = similarity_of([spec.kinds[k] for k in spec.domain.kinds])
    off = ~np.eye(3, dtype=bool)
    assert w is not None and np.all(np.diag(w) == 1) and np.all((w > 0) & (w <= 1))
    assert np.allclose(np.where(off, w, 0).max(axis=1), 1.0)  # the most alike other weighs 1
    for k in range(3):  # the same order of likeness as the kernel's
        assert np.array_equal(np.argsort(w[k][off[k]]), np.argsort(raw[k][off[k]]))
    assert np.allclose(w[0, 1] / w[0, 2], raw[0, 1] / raw[0, 2])
    names_only = parse_domain({**_HEAD, "kinds": ["cup", "box"]}, where="n")
    assert kind_similarity(names_only) is None
    assert resolve_alike(SHARED_ALIKE, names_only) == ("shared", None)
    assert resolve_alike(2.0, names_only) == (2.0, None)


def test_a_kind_from_a_file_is_compared_by_mass_and_colour_only():
    file_kind = KindSpec(geoms=(), mass=0.2, rgba=(0.5, 0.5, 0.5, 1.0), mesh="x.stl")
    w = similarity_of([_box(0.1, (0.02, 0.03, 0.04)), file_kind])
    assert w[0, 1] == pytest.approx(math.exp(-(math.log(2) / MASS_LOG_SCALE) ** 2 / 2))


@pytest.mark.parametrize("width", [0, -1.0, float("nan"), float("inf"), "1"])
def test_a_bad_width_is_refused(width):
    with pytest.raises(DataError, match="width must be a finite number > 0"):
        similarity_of([_box(0.1, (0.02, 0.02, 0.02))], width=width)


def test_the_prior_choices_name_shared_alike():
    assert check_alike_prior(SHARED_ALIKE, flag="--prior") == SHARED_ALIKE
    assert check_alike_prior("3", flag="--prior") == 3.0
    with pytest.raises(DataError, match="--prior must be .*aimed, shared, shared-tilt or "
                                        "shared-alike, "
                                        "got 'alike'"):
        check_alike_prior("alike", flag="--prior")
