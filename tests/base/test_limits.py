"""Every size is bounded and refused before work starts; every name is safe to write; name
checks are linear; priors and costs cannot overflow."""

from __future__ import annotations

import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from likeme.base.errors import DataError, DomainError
from likeme.base.limits import (
    MAX_NAME_CHARS,
    MAX_PRIOR,
    MAX_STATES,
    MAX_TABLE_CELLS,
    check_count_flag,
    check_name,
    check_workers,
    duplicates,
)
from likeme.core import Domain
from likeme.core.learning.transitions import check_prior
from likeme.core.planning.costs import Costs
from likeme.loops.explore import plan_trials


def test_too_many_states_is_one_line_before_any_table():
    names = [f"s{i}" for i in range(MAX_STATES + 1)]
    with pytest.raises(DomainError, match=rf"{MAX_STATES + 1} states, more than the limit of "
                                          rf"{MAX_STATES}"):
        Domain(states=names, actions=["a"], kinds=["k"])


def test_a_table_too_big_to_hold_is_refused():
    states = [f"s{i}" for i in range(200)]
    actions = [f"a{i}" for i in range(200)]
    assert 200 ** 3 * 3 > MAX_TABLE_CELLS
    with pytest.raises(DomainError, match="transition-table cells"):
        Domain(states=states, actions=actions, kinds=["k1", "k2", "k3"])


def test_name_checks_are_linear():
    names = [f"n{i}" for i in range(100_000)]
    start = time.process_time()
    assert duplicates(names) == [] and duplicates([*names, "n7", "n7"]) == ["n7"]
    assert time.process_time() - start < 5.0  # quadratic would be ~10**10 steps


@given(st.lists(st.sampled_from("abcd"), max_size=12))
def test_duplicates_are_exactly_the_repeated_names(names):
    assert duplicates(names) == sorted({n for n in names if names.count(n) > 1})


@pytest.mark.parametrize("bad", ["a\x00b", "tab\there", "line\nbreak", "\x7f", "c1\x85",
                                 "\ud800", "\uffff"])
def test_a_control_character_in_a_name_is_refused(bad):
    with pytest.raises(DomainError, match=r"states holds the control character U\+"):
        Domain(states=[bad, "b"], actions=["a"], kinds=["k"])


@given(st.text(st.characters(blacklist_categories=("Cc", "Cs")), min_size=1,
               max_size=MAX_NAME_CHARS))
def test_printable_names_pass_and_are_well_formed_xml(name):
    from xml.dom.minidom import parseString
    from xml.sax.saxutils import quoteattr

    if "\ufffe" in name or "\uffff" in name:
        return
    assert check_name(name, what="states", where="d") == name
    parseString(f"<x n={quoteattr(name)}/>".encode())  # no XML error


def test_a_name_too_long_is_refused():
    with pytest.raises(DataError, match=rf"more than the limit of {MAX_NAME_CHARS}"):
        check_name("x" * (MAX_NAME_CHARS + 1), what="states", where="d")


@pytest.mark.parametrize("value", [0, -1, 10**12, True, "3", 2.0])
def test_count_flags_are_whole_numbers_in_range(value):
    with pytest.raises(DataError, match=r"--trials must be a whole number in 1\.\.1000"):
        check_count_flag(value, flag="--trials", limit=1000)


def test_trials_of_ten_to_the_twelve_are_refused_before_planning():
    domain = Domain(states=["a", "b"], actions=["x"], kinds=["k"])
    with pytest.raises(DataError, match="trials must be a whole number in 1..1000000"):
        plan_trials(domain, trials=10**12)
    with pytest.raises(DataError, match="trials planned"):
        plan_trials(Domain(states=["a", "b"], actions=["x", "y"], kinds=["k"]),
                    trials=400_000)


def test_workers_beyond_the_cpus_need_oversubscribe():
    with pytest.raises(DataError, match=r"--workers 100000 is more than the 2 CPUs of this "
                                        r"machine; .*--oversubscribe"):
        check_workers(100_000, cpus=2)
    assert check_workers(3, cpus=2, oversubscribe=True) == 3
    assert check_workers(2, cpus=2) == 2


@pytest.mark.parametrize("prior", [1e308, MAX_PRIOR * 2, float("inf"), float("nan"), -1])
def test_a_prior_that_could_overflow_is_refused(prior):
    with pytest.raises(DataError, match="--prior must be a"):
        check_prior(prior, flag="--prior")


@given(st.floats(min_value=0, max_value=MAX_PRIOR))
def test_every_prior_in_range_is_accepted(prior):
    assert check_prior(prior) == prior


@pytest.mark.parametrize("key", ["reward", "fail", "ask"])
def test_costs_that_could_overflow_are_refused(key):
    with pytest.raises(DataError, match=rf"costs\.{key} must be a number in 0\.\."):
        Costs.from_mapping({key: 1e308})


def test_rule_sets_are_bounded_in_size_and_weight():
    from likeme.core.tidying.rules import RuleSet

    domain = Domain.default()
    with pytest.raises(DomainError, match=r"rules\.r\.prior must be a positive number up to"):
        RuleSet.from_dict(domain, {"r": {"target": "left", "prior": 1e308}})
    with pytest.raises(DomainError, match=r"10001 rules, more than the limit of 10000"):
        RuleSet.from_dict(domain, {f"r{i}": {} for i in range(10_001)})
