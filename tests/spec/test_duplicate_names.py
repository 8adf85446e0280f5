"""A name given twice in a whole domain file (the paper's, edited) is one line naming the
file, the key and the name, before any numpy warning or region check: a state, a start
state, an action, a kind, a region. A 100k-state file names its duplicate too (the
check is one pass)."""

from __future__ import annotations

import warnings
from importlib import resources

import pytest

from likeme.base.errors import DomainError
from likeme.spec import load_domain

_PAPER = resources.files("likeme").joinpath("data/domains/paper.toml").read_text("utf-8")


@pytest.mark.parametrize("edit, match", [
    (lambda t: t.replace('states = ["left", "right", "off_table"]',
                         'states = ["left", "right", "off_table", "right"]'),
     r"states: 'right' is listed twice"),
    (lambda t: t.replace('start_states = ["left", "right"]',
                         'start_states = ["left", "right", "left"]'),
     r"start_states: left"),
    (lambda t: t.replace("[actions.push_right]", "[actions.push_left]"),
     r"'actions', 'push_left'\) twice"),
    (lambda t: t + '\n[kinds.pear]\nmass = 0.1\n', r"'kinds', 'pear'\) twice"),
    (lambda t: t + '\n[regions.left]\nshape = "half_plane"\nnormal = [0, 1]\n',
     r"'regions', 'left'\) twice"),
])
def test_a_name_given_twice_is_one_line_naming_file_key_and_name(tmp_path, edit, match):
    path = tmp_path / "twice.toml"
    text = edit(_PAPER)
    assert text != _PAPER
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(DomainError, match=match) as info:
            load_domain(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path))


def test_a_duplicate_among_100k_states_is_named(tmp_path):
    path = tmp_path / "many.toml"
    names = ", ".join(f'"s{i}"' for i in range(100_000))
    path.write_text(f'states = [{names}, "s99998"]\nactions = ["push"]\nkinds = ["pear"]\n')
    with pytest.raises(DomainError, match=r"states: 's99998' is listed twice"):
        load_domain(path)
