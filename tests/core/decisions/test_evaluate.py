"""Table I of the paper from the Gambit robot's own counts, by the paper's method."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from likeme.core import Domain, DomainError, Model, demonstrations, evaluate, learn

# The paper's Table I: (trajectory, goal-based, interactive goal-based).
PAPER = {
    ("place", "pear"): (0.2250, 0.6750, 0.8250),
    ("place", "lemon"): (0.5250, 0.6750, 0.6750),
    ("place", "chicken"): (0.6500, 0.8000, 0.8000),
    ("push", "pear"): (0.6750, 0.6750, 0.7250),  # interactive: the method gives 0.825
    ("push", "lemon"): (0.5750, 0.6750, 0.6750),
    ("push", "chicken"): (0.7250, 0.8000, 0.8000),
}


def test_table_one_from_the_paper_data():
    rates = evaluate(learn("gambit"), tau=0.5)
    differ = []
    for (motion, kind), row in PAPER.items():
        got = rates[kind][motion]
        for name, want in zip(("trajectory", "goal_based", "interactive"), row, strict=True):
            if round(got[name], 4) != want:
                differ.append((kind, motion, name, round(got[name], 4), want))
    assert differ == [("pear", "push", "interactive", 0.825, 0.725)]


def test_the_differing_cell_is_documented():
    mod = sys.modules["likeme.core.decisions.evaluate"]  # the module, not the function it exports
    assert "0.725" in mod.__doc__ and "0.825" in mod.__doc__


def test_demonstrations_are_the_interesting_ones():
    assert demonstrations(Domain.default()) == [
        ("left", "right"), ("left", "off_table"), ("right", "left"), ("right", "off_table")]


def test_tau_moves_interactive_between_goal_based_and_one():
    model = learn("gambit")
    never_ask = evaluate(model, tau=0.0)
    always_ask = evaluate(model, tau=1.0)
    for kind, by_motion in never_ask.items():
        for motion, r in by_motion.items():
            assert r["interactive"] == r["goal_based"]
            assert always_ask[kind][motion]["interactive"] >= r["interactive"]
    # tau = 1 asks unless success is certain: pear left->right (push_right, p = 1) acts
    assert always_ask["pear"]["place"]["interactive"] == pytest.approx(1.0)


def test_a_motion_without_a_mimicking_action_is_refused_naming_the_entry_to_add():
    dom = Domain(states=["a", "b"], actions=["go_a", "go_b", "hop_b"], kinds=["k"])
    counts = np.full(dom.shape, 5, dtype=np.int64)
    with pytest.raises(DomainError, match=r"motion 'hop' toward 'a'.*\[mimic\.hop\] a = "):
        evaluate(Model.from_counts(counts, dom))
    fixed = Domain(states=["a", "b"], actions=["go_a", "go_b", "hop_b"], kinds=["k"],
                   mimic_table={"go": {"a": "go_a", "b": "go_b"},
                                "hop": {"a": "go_a", "b": "hop_b"}})
    rates = evaluate(Model.from_counts(counts, fixed))["k"]
    assert set(rates) == {"go", "hop"}
    assert rates["go"]["trajectory"] == pytest.approx(0.5)  # both demos mimicked, p = 0.5
    assert rates["hop"]["trajectory"] == pytest.approx(0.5)


