"""The report compares with the Gambit robot only a model of the Gambit's domain."""

import numpy as np

from likeme.core import learn
from likeme.core.learning.model import Model
from likeme.experiments.versus_paper import gambit_distance
from likeme.spec import load_domain


def test_gambit_distance_of_the_gambit_model_is_zero():
    assert gambit_distance(learn("gambit")) == {"pear": 0.0, "lemon": 0.0, "chicken": 0.0}


def test_a_model_of_another_domain_has_no_gambit_distance():
    dom = load_domain("examples/domains/four-regions.toml").domain
    n_k, n_s, n_a = len(dom.kinds), len(dom.states), len(dom.actions)
    counts = np.ones((n_k, n_s, n_a, n_s), dtype=np.int64)
    assert gambit_distance(Model.from_counts(counts, dom)) == {}


def test_the_comparison_reads_the_dataset_beside_a_folder_named_like_it(tmp_path, monkeypatch):
    (tmp_path / "gambit").mkdir()  # as `likeme reproduce --arms gambit --out .` leaves it
    monkeypatch.chdir(tmp_path)
    assert gambit_distance(learn("gambit")) == {"pear": 0.0, "lemon": 0.0, "chicken": 0.0}
