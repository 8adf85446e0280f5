"""Domain: the default, TOML files, names and their errors."""

from __future__ import annotations

import pytest

from likeme.core import Domain, DomainError, UnknownNameError


def test_default_is_the_papers():
    d = Domain.default()
    assert d.states == ("left", "right", "off_table")
    assert d.actions == ("place_left", "place_right", "place_off_table",
                         "push_left", "push_right", "push_off_table")
    assert d.kinds == ("pear", "lemon", "chicken")
    assert d.goals == {"left": "left", "right": "right", "off_table": "off_table"}
    assert d.start_states == ("left", "right")
    assert d.motions == ("place", "push")
    assert d.mimic(motion="place", final="right") == "place_right"
    assert d.shape == (3, 3, 6, 3)


def test_index_and_unknown_names_list_the_valid_ones():
    d = Domain.default()
    assert d.index("state", "off_table") == 2
    assert d.index("action", "push_left") == 3
    assert d.index("goal", "right") == 1
    with pytest.raises(UnknownNameError, match="unknown kind 'apple'; valid: pear, lemon, chicken"):
        d.index("kind", "apple")
    with pytest.raises(UnknownNameError, match="valid: left, right, off_table"):
        d.index("state", None)


def test_toml_round_trip(tmp_path):
    path = tmp_path / "shelf.toml"
    path.write_text('''
states = ["floor", "shelf", "bin"]
actions = ["lift_shelf", "lift_bin", "kick_bin"]
kinds = ["box"]
start_states = ["floor"]
[goals]
tidy = "shelf"
gone = "bin"
[mimic]
carry = { shelf = "lift_shelf", bin = "lift_bin" }
''')
    d = Domain.from_toml(path)
    assert d.goals == {"tidy": "shelf", "gone": "bin"}
    assert d.start_states == ("floor",)
    assert d.motions == ("carry",)
    assert d.mimic(motion="carry", final="bin") == "lift_bin"
    assert d.targets() == (1, 2)
    assert Domain.from_dict(d.to_dict()) == d
    assert hash(Domain.from_dict(d.to_dict())) == hash(d)


def test_defaults_for_a_minimal_domain():
    d = Domain(states=["a", "b"], actions=["go_a", "go_b", "wait"], kinds=["x"])
    assert d.goals == {"a": "a", "b": "b"}
    assert d.start_states == ("a", "b")
    assert d.motions == ("go",)
    with pytest.raises(DomainError, match="no action mimics"):
        Domain(states=["a", "b"], actions=["go_a"], kinds=["x"]).mimic(motion="go", final="b")


@pytest.mark.parametrize("text, match", [
    ('states = ["a", "a"]\nactions = ["x"]\nkinds = ["k"]', "duplicate name in states: a"),
    ('states = ["a"]\nkinds = ["k"]', "missing key 'actions'"),
    ('states = ["a"]\nactions = ["x"]\nkinds = ["k"]\n[goals]\ng = "nowhere"',
     "unknown state 'nowhere'; valid: a"),
    ('states = ["a"]\nactions = ["x"]\nkinds = []', "kinds must not be empty"),
    ('states = ["a"]\nactions = ["x"]\nkinds = ["k"]\ncolour = 3', "unknown domain key 'colour'"),
    ('states = ["a"\n', "not valid TOML"),
    ('states = "a"\nactions = ["x"]\nkinds = ["k"]', "states must be a list of names"),
    ('states = ["a\\u0001"]\nactions = ["x"]\nkinds = ["k"]', "control character U\\+0001"),
])
def test_bad_toml_is_one_line_naming_the_file(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises((DomainError, UnknownNameError), match=match) as info:
        Domain.from_toml(path)
    assert str(info.value).count(str(path)) == 1 and "\n" not in str(info.value)


def test_missing_toml_file(tmp_path):
    with pytest.raises(DomainError, match="nope.toml: no such domain file"):
        Domain.from_toml(tmp_path / "nope.toml")
