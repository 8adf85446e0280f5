"""The objectives are one registry (OBJECTIVE_SCORES): each scores the rows through its own
values module, an unknown name is refused naming every one, and ``likeme explore
--objective``'s help lists them all."""

from __future__ import annotations

import argparse

import numpy as np
import pytest

from likeme.core import DataError
from likeme.core.uncertainty.correct import correct_values
from likeme.core.uncertainty.objectives import (
    DEFAULT_OBJECTIVE,
    OBJECTIVE_SCORES,
    OBJECTIVES,
    check_objective,
    row_scores,
)
from likeme.core.uncertainty.thompson import thompson_values
from likeme.core.uncertainty.value import row_values
from tests.one_decision import one_decision


def test_each_objective_scores_through_its_values_module():
    _, counts, weights = one_decision([[1, 0], [4, 6], [40, 0]])
    kw = dict(prior=0.5, targets=np.array([1]), tau=0.5, weights=weights)
    direct = {"success": row_values(counts, **kw)[0],
              "correct": correct_values(counts, **kw)[0],
              "thompson": thompson_values(counts, **kw)}
    assert OBJECTIVES == tuple(OBJECTIVE_SCORES) and DEFAULT_OBJECTIVE == OBJECTIVES[0]
    assert set(direct) <= set(OBJECTIVES)
    for name, want in direct.items():
        np.testing.assert_array_equal(row_scores(counts, objective=name, **kw), want)


def test_an_unknown_objective_names_them_all_and_the_help_lists_them():
    with pytest.raises(DataError, match=f"--objective must be one of {', '.join(OBJECTIVES)}"):
        check_objective("curiosity")
    from likeme.commands import explore

    parser = argparse.ArgumentParser()
    explore.add_arguments(parser)
    text = next(a.help for a in parser._actions if a.dest == "objective")
    for name, objective in OBJECTIVE_SCORES.items():
        assert f"{name!r} (" in text and objective.help in text
