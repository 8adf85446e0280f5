"""Skill parameters are checked by type and range before the simulator runs a trial: a
string "false" is no boolean, an overshoot is a finite distance >= 0."""

from __future__ import annotations

from importlib.resources import files

import pytest
from hypothesis import given
from hypothesis import strategies as st

from likeme.base.errors import DomainError
from likeme.spec import load_domain
from likeme.world.skills import MAX_OVERSHOOT, param_problem
from likeme.world.tabletop import check_domain


def _with(tmp_path, params: str):
    text = files("likeme.data.domains").joinpath("paper.toml").read_text()
    text = text.replace("params = { stop_on_change = true }   # pushes stop once the state "
                        "changed (paper III-D)", f"params = {{ {params} }}")
    path = tmp_path / "d.toml"
    path.write_text(text)
    return load_domain(path)


@pytest.mark.parametrize(("params", "message"), [
    ('stop_on_change = "false"', r"stop_on_change: must be true or false, got 'false'"),
    ("stop_on_change = 0", r"stop_on_change: must be true or false, got 0"),
    ("overshoot = nan", r"overshoot: must be a number of metres in 0\.\.1, got nan"),
    ("overshoot = -0.01", r"overshoot: must be a number of metres"),
    ("overshoot = 1e300", r"overshoot: must be a number of metres"),
    ("overshoot = true", r"overshoot: must be a number of metres"),
])
def test_a_bad_push_parameter_is_one_line_naming_the_key(tmp_path, params, message):
    with pytest.raises(DomainError, match=r"d\.toml: actions\.push_left\.params\." + message):
        check_domain(_with(tmp_path, params))


@given(st.one_of(st.booleans(), st.floats(min_value=0, max_value=MAX_OVERSHOOT)))
def test_every_valid_value_passes(value):
    key = "stop_on_change" if isinstance(value, bool) else "overshoot"
    assert param_problem(key, value) is None
    other = "overshoot" if key == "stop_on_change" else "stop_on_change"
    assert param_problem(other, value) is not None  # a boolean is no distance, and back
