"""The shared prior with kind similarity weights through the model: a kind given weight 0
learns nothing from, the weights saved with the model and read back, the default
unchanged, and a bad table refused in one line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from likeme.base.errors import DataError, ModelFileError
from likeme.core import Domain, Model, load_model
from likeme.core.learning.shared_prior import MEAN_PSEUDO, fit_shared

D = Domain.default()


def _counts(seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 6, D.shape)


def test_a_kind_of_weight_zero_teaches_nothing():
    c = _counts()
    w = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]])
    prior = fit_shared(c, similarity=w)
    n_states = c.shape[-1]
    expected = (c[1] + MEAN_PSEUDO) / (c[1].sum(axis=-1, keepdims=True) + n_states * MEAN_PSEUDO)
    assert np.allclose(prior.mean_[0], expected) and np.allclose(prior.mean_[2], expected)
    c2 = c.copy()
    c2[2] = _counts(1)[2]  # what kind 2 did changes kind 0's mean not at all
    assert np.array_equal(fit_shared(c2, similarity=w).mean_[0], prior.mean_[0])


def test_the_model_records_the_weights_and_decides_with_them(tmp_path):
    c = _counts()
    w = np.array([[1.0, 0.2, 0.7], [0.2, 1.0, 0.4], [0.7, 0.4, 1.0]])
    weighted = Model.from_counts(c, D, "shared", similarity=w)
    alike = Model.from_counts(c, D, "shared")
    assert not np.array_equal(weighted.transitions.probs_, alike.transitions.probs_)
    expected = fit_shared(c, similarity=w).pseudocounts(base=0.0)
    assert np.array_equal(weighted.transitions.pseudo_counts_, expected)
    weighted.save(tmp_path / "m.json")
    back = load_model(tmp_path / "m.json")
    assert np.array_equal(back.similarity, w)
    assert np.array_equal(back.transitions.probs_, weighted.transitions.probs_)
    alike.save(tmp_path / "a.json")
    assert "similarity" not in json.loads((tmp_path / "a.json").read_text())
    assert load_model(tmp_path / "a.json").similarity is None


def test_without_weights_the_shared_prior_is_unchanged():
    c = _counts(3)
    ones = Model.from_counts(c, D, "shared", similarity=np.ones((3, 3)))
    assert np.array_equal(ones.transitions.probs_,
                          Model.from_counts(c, D, "shared").transitions.probs_)


def test_weights_need_the_shared_prior_and_a_valid_table():
    c = _counts()
    with pytest.raises(DataError, match="need prior 'shared'"):
        Model.from_counts(c, D, 1.0, similarity=np.ones((3, 3)))
    with pytest.raises(DataError, match=r"similarity must be a \(3, 3\) table"):
        Model.from_counts(c, D, "shared", similarity=np.ones((2, 2)))
    with pytest.raises(DataError, match="weights >= 0"):
        Model.from_counts(c, D, "shared", similarity=-np.ones((3, 3)))


@pytest.mark.parametrize("prior, table, match", [
    ("shared", [[1, 0], [0, 1]], r"similarity must be a \(3, 3\) table"),
    ("shared", [[1, 0, 0], [0, 1], [0, 0, 1]], "rows of different lengths"),
    ("shared", [[1, 0, "x"], [0, 1, 0], [0, 0, 1]], "a list of lists\\) of numbers"),
    ("shared", [[1, 0, True], [0, 1, 0], [0, 0, 1]], "a list of lists\\) of numbers"),
    ("shared", 3, "a list of lists\\) of numbers"),
    (0.0, [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
     "only a model with prior 'shared' or 'shared-tilt' has one"),
])
def test_a_bad_similarity_in_the_file_is_one_line(tmp_path, prior, table, match):
    m = Model.from_counts(_counts(), D, "shared").to_dict()
    m["prior"], m["similarity"] = prior, table
    path = tmp_path / "m.json"
    path.write_text(json.dumps(m))
    with pytest.raises(ModelFileError, match=match) as info:
        load_model(path)
    assert str(info.value).startswith(str(path)) and "\n" not in str(info.value)
