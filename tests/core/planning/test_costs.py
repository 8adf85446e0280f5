"""Costs: validated from a file's [costs] table or from flags; one line naming the key or flag."""

from __future__ import annotations

import argparse
import math

import pytest

from likeme.commands.costflags import add_cost_arguments, costs_from_args
from likeme.core import Costs, DataError, LikemeError
from likeme.core.planning.costs import COST_KEYS, COST_TERMS

ACTIONS = ("push_left", "place_right")


@pytest.mark.parametrize(("values", "named"), [
    ({"reward": -1}, "costs.reward"),
    ({"ask": math.nan}, "costs.ask"),
    ({"fail": math.inf}, "costs.fail"),
    ({"horizon": 0}, "costs.horizon"),
    ({"horizon": 2.5}, "costs.horizon"),
    ({"horizon": True}, "costs.horizon"),
    ({"act": {"fly": 1.0}}, "costs.act"),
    ({"act": {"push_left": -0.1}}, "costs.act.push_left"),
    ({"act": "cheap"}, "costs.act"),
    ({"bogus": 1}, "bogus"),
    ({"reward": 0, "fail": 0}, "costs.reward"),
    ({"ask": 3}, "costs.ask"),
])
def test_nonsense_is_one_line_naming_the_key(values, named):
    with pytest.raises(LikemeError) as exc:
        Costs.from_mapping(values, actions=ACTIONS)
    msg = str(exc.value)
    assert named in msg and "\n" not in msg


def test_flags_are_named_as_flags():
    for key, flag in (("reward", "--reward"), ("act", "--cost-act"), ("ask", "--cost-ask"),
                      ("fail", "--cost-fail")):
        with pytest.raises(LikemeError, match=flag):
            Costs.from_mapping({key: -1}, actions=ACTIONS, flags=True)
    with pytest.raises(LikemeError, match="--horizon"):
        Costs.from_mapping({"horizon": 0}, flags=True)


def test_tau_from_costs_and_back():
    c = Costs.from_mapping({"reward": 3, "fail": 1, "ask": 1, "horizon": 4,
                            "act": {"default": 0.1, "place_right": 0.5}}, actions=ACTIONS)
    assert c.tau == 1 - 1 / 4 and c.horizon == 4
    assert c.action_costs(ACTIONS) == [0.1, 0.5]
    assert Costs().tau == 0.5 and Costs().horizon == 1  # the paper's default
    assert Costs.from_tau(0.1).tau == 0.1  # exactly, though 1 - (1 - 0.1) != 0.1
    assert Costs.from_mapping({}) == Costs()
    with pytest.raises(LikemeError, match="valid: push_left, place_right"):
        Costs(act={"fly": 1}).action_costs(ACTIONS)


@pytest.mark.parametrize("term", COST_TERMS, ids=lambda t: t.key)
def test_every_cost_term_is_a_file_key_and_a_flag_and_its_errors_name_them(term):
    """COST_TERMS is the one list: each term is a [costs] key, a flag of the deciding
    commands (likeme.commands.costflags), and a bad value names the key or the flag."""
    assert term.key in COST_KEYS
    with pytest.raises(DataError, match=f"costs.{term.key}"):
        Costs.from_mapping({term.key: -1})
    with pytest.raises(DataError, match=term.flag):
        Costs.from_mapping({term.key: -1}, flags=True)
    parser = argparse.ArgumentParser()
    add_cost_arguments(parser)
    args = parser.parse_args([term.flag, "1"])
    assert costs_from_args(args, actions=ACTIONS).to_dict()[term.key] == \
        ({"default": 1.0} if term.per_action else 1)
