"""An appearance model read from a file is checked value by value: min_p a probability,
kinds distinct and the domain's, deviations no smaller than MIN_STD, counts >= 1."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from likeme.base.errors import DataError
from likeme.perception.appearance import FEATURES, MIN_STD, AppearanceModel

KINDS = ["pear", "lemon"]


def _model(**changes) -> dict:
    rng = np.random.default_rng(0)
    feats = np.abs(rng.normal(50, 10, size=(20, len(FEATURES))))
    labels = [KINDS[i % 2] for i in range(20)]
    return {**AppearanceModel(kinds=KINDS).fit(feats, labels).to_dict(), **changes}


@pytest.mark.parametrize("changes, match", [
    ({"min_p": 2}, r"min_p must be a probability in 0\.\.1, got 2"),
    ({"min_p": -0.1}, r"min_p must be a probability"),
    ({"min_p": float("nan")}, r"min_p must be a probability"),
    ({"min_p": True}, r"min_p must be a probability"),
    ({"kinds": ["pear", "pear"]}, r"kinds must be distinct names"),
    ({"kinds": ["pear", ""]}, r"kinds must be distinct names"),
    ({"counts": [10, 0]}, r"counts must be >= 1"),
])
def test_a_bad_value_is_one_line_naming_the_key(changes, match):
    with pytest.raises(DataError, match=match):
        AppearanceModel.from_dict(_model(**changes), where="looks.json")


@pytest.mark.parametrize("tiny", [1e-320, 1e-12])
def test_a_deviation_below_min_std_is_refused(tiny):
    d = _model()
    d["stds"][1][3] = tiny
    with pytest.raises(DataError, match=r"stds of kind 'lemon', feature .* is .*; at least"):
        AppearanceModel.from_dict(d, where="looks.json")


def test_kinds_the_domain_does_not_have_are_refused():
    model = AppearanceModel.from_dict(_model())
    model.check_kinds(["pear", "lemon", "chicken"], where="looks.json")
    with pytest.raises(DataError, match=r"looks\.json: appearance of kind 'lemon', which the "
                                        r"domain does not have"):
        model.check_kinds(["pear", "chicken"], where="looks.json")


@given(st.floats(min_value=0, max_value=1), st.floats(min_value=1.0, max_value=1e6))
def test_every_valid_model_round_trips(min_p, scale):
    d = _model(min_p=min_p)
    d["stds"] = (np.asarray(d["stds"]) * scale).tolist()
    model = AppearanceModel.from_dict(d)
    assert model.min_p == min_p and (model.stds_ >= MIN_STD).all()
