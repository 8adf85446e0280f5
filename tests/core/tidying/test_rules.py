"""Rules, scenes and the rule posterior: parsing, exactness against the paper's goal
inference and against pgmpy on random domains."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, DomainError, LikemeError, Model
from likeme.core.learning.model import learn
from likeme.core.tidying.rule_inference import outcome_given_target, rule_posterior, satisfied
from likeme.core.tidying.rules import UNCOVERED, RuleSet
from likeme.core.tidying.scene import Scene
from tests.core.core_pgmpy import rule_posterior_pgmpy
from tests.core.core_strategies import models


def _paper() -> Model:
    return learn("gambit")


def _rules(domain: Domain, raw: dict) -> RuleSet:
    return RuleSet.from_dict(domain, raw, where="test.toml")


# ---------------------------------------------------------------- parsing
def test_target_kinds_and_map_rules() -> None:
    d = _paper().domain
    s0, s1 = d.states[0], d.states[1]
    k0, k1, k2 = d.kinds
    rs = _rules(d, {"a": {"target": s0, "kinds": [k0, k1]}, "b": {"map": {k2: s1}},
                    "c": {"target": s1, "prior": 2}, "threshold": 0.7})
    assert rs.names == ("a", "b", "c")
    assert rs.target_of("a", k0) == s0 and rs.target_of("a", k2) is None
    assert rs.targets[1].tolist() == [UNCOVERED, UNCOVERED, 1]
    assert rs.prior.tolist() == pytest.approx([0.25, 0.25, 0.5])
    assert rs.threshold == 0.7


def test_no_rules_is_one_rule_per_goal() -> None:
    d = _paper().domain
    rs = RuleSet.from_dict(d, None)
    assert rs.names == d.goal_names
    assert (rs.targets == np.asarray(d.targets())[:, None]).all()


@pytest.mark.parametrize(("raw", "needle"), [
    ({"r": {"target": "nowhere"}}, "unknown state 'nowhere'"),
    ({"r": {"target": "S0", "kinds": ["ghost"]}}, "unknown kind 'ghost'"),
    ({"r": {"map": {"ghost": "S0"}}}, "unknown kind 'ghost'"),
    ({"r": {"target": "S0", "kinds": []}}, "covers nothing"),
    ({"r": {"map": {}}}, "at least one kind"),
    ({"r": {"target": "S0", "map": {"K0": "S0"}}}, "exactly one of"),
    ({"r": {}}, "exactly one of"),
    ({"r": {"target": "S0", "colour": 1}}, "unknown key 'colour'"),
    ({"r": {"target": "S0", "prior": -1}}, "rules.r.prior"),
    ({"threshold": 2.0}, "rules.threshold"),
    ({"p_act": 0}, "rules.p_act"),
    ({"r": 3}, "neither a rule table"),
])
def test_bad_rules_are_one_line_errors(raw: dict, needle: str) -> None:
    d = Domain(states=["S0", "S1"], actions=["A0"], kinds=["K0"])
    with pytest.raises(DomainError) as err:
        RuleSet.from_dict(d, raw, where="tidy.toml")
    msg = str(err.value)
    assert needle in msg and "tidy.toml" in msg and "\n" not in msg


def test_scene_file(tmp_path) -> None:
    d = _paper().domain
    path = tmp_path / "scene.json"
    objs = [{"name": "a", "kind": d.kinds[0], "initial": d.states[0], "final": d.states[1]},
            {"name": "b", "kind": d.kinds[1], "initial": d.states[1]}]
    path.write_text(json.dumps({"objects": objs}))
    scene = Scene.read(path, d)
    assert scene.names == ("a", "b")
    assert [o.moved for o in scene.objects] == [True, False]
    assert Scene.from_dict(d, scene.to_dict()) == scene


@pytest.mark.parametrize(("objects", "needle"), [
    ([{"name": "a", "kind": "ghost", "initial": "S0"}], "unknown kind 'ghost'"),
    ([{"name": "a", "kind": "K0", "initial": "S9"}], "unknown state 'S9'"),
    ([{"name": "a", "kind": "K0", "initial": "S0"}] * 2, "two objects are named 'a'"),
    ([], "at least one object"),
    ([{"name": "a", "kind": "K0"}], "'initial'"),
])
def test_bad_scene_is_one_line_error(tmp_path, objects: list, needle: str) -> None:
    d = Domain(states=["S0", "S1"], actions=["A0"], kinds=["K0"])
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"objects": objects}))
    with pytest.raises(LikemeError) as err:
        Scene.read(path, d)
    assert needle in str(err.value) and str(path) in str(err.value)



# ---------------------------------------------------------------- exactness
def _one_object_scene(d: Domain, k: int, i: int, f: int) -> Scene:
    return Scene.from_objects(d, [{"name": "o", "kind": d.kinds[k], "initial": d.states[i],
                                   "final": d.states[f]}])


def test_one_moved_object_is_the_papers_goal_inference() -> None:
    model = _paper()
    d = model.domain
    rules = RuleSet.from_goals(d)
    outcome = outcome_given_target(model.transitions)
    for k in range(len(d.kinds)):
        for i in range(len(d.states)):
            for f in range(len(d.states)):
                if f == i:
                    continue
                post = rule_posterior(rules, _one_object_scene(d, k, i, f), outcome=outcome)
                ref = model.goals.goal_posterior(d.kinds[k], d.states[i], d.states[f])
                assert post.as_dict() == pytest.approx(ref, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(models(), st.data())
def test_one_moved_object_random_domains(model: Model, data: st.DataObject) -> None:
    d = model.domain
    k = data.draw(st.integers(0, len(d.kinds) - 1))
    i = data.draw(st.integers(0, len(d.states) - 1))
    f = data.draw(st.integers(0, len(d.states) - 1).filter(lambda x: x != i))
    post = rule_posterior(RuleSet.from_goals(d), _one_object_scene(d, k, i, f),
                          outcome=outcome_given_target(model.transitions))
    ref = model.goals.goal_posterior(d.kinds[k], d.states[i], d.states[f])
    assert post.as_dict() == pytest.approx(ref, abs=1e-12)


@st.composite
def tidy_cases(draw):
    model = draw(models(positive=True, max_states=3, max_actions=3))
    d = model.domain
    n_k, n_s = len(d.kinds), len(d.states)
    n_r = draw(st.integers(1, 4))
    raw = {}
    for r in range(n_r):
        if draw(st.booleans()):
            kinds = draw(st.lists(st.sampled_from(d.kinds), min_size=1, max_size=n_k,
                                  unique=True))
            raw[f"r{r}"] = {"target": draw(st.sampled_from(d.states)), "kinds": kinds,
                            "prior": draw(st.sampled_from([1, 2, 0.5]))}
        else:
            kinds = draw(st.lists(st.sampled_from(d.kinds), min_size=1, max_size=n_k,
                                  unique=True))
            raw[f"r{r}"] = {"map": {k: draw(st.sampled_from(d.states)) for k in kinds}}
    raw["p_act"] = draw(st.sampled_from([0.3, 0.5, 1.0]))
    rules = RuleSet.from_dict(d, raw)
    n_o = draw(st.integers(1, 3))
    objs = [{"name": f"o{j}", "kind": d.kinds[draw(st.integers(0, n_k - 1))],
             "initial": d.states[draw(st.integers(0, n_s - 1))],
             "final": d.states[draw(st.integers(0, n_s - 1))]} for j in range(n_o)]
    return model, rules, Scene.from_objects(d, objs)


@settings(max_examples=30, deadline=None)
@given(tidy_cases())
def test_rule_posterior_equals_pgmpy(case) -> None:
    model, rules, scene = case
    post = rule_posterior(rules, scene, outcome=outcome_given_target(model.transitions))
    assert post.explained
    assert post.probs == pytest.approx(rule_posterior_pgmpy(model, rules, scene), abs=1e-9)


# ---------------------------------------------------------------- behaviour
def test_untouched_objects_are_evidence() -> None:
    """A moved pear says "to s_a" (by either rule about s_a); an untouched lemon that
    already lies in s_a is evidence for "everything to s_a" against "everything to s_b",
    one left in s_b weak evidence against it (the person may not have finished)."""
    model = _paper()
    d = model.domain
    pear, lemon, _ = d.kinds
    s_a, s_b = d.states[0], d.states[1]
    rules = _rules(d, {"all_a": {"target": s_a}, "all_b": {"target": s_b}})
    outcome = outcome_given_target(model.transitions)

    def p_all_a(lemon_state: str) -> float:
        scene = Scene.from_objects(d, [{"name": "l", "kind": lemon, "initial": lemon_state}])
        return rule_posterior(rules, scene, outcome=outcome).as_dict()["all_a"]

    assert p_all_a(s_a) > 0.55
    assert p_all_a(s_b) < 0.45
    weakest = (1 - rules.p_act) / (2 - rules.p_act)  # the lemon would surely stay under all_b
    assert p_all_a(s_b) >= weakest - 1e-12


def test_unexplained_scene_takes_the_most_satisfied_rule() -> None:
    d = Domain(states=["S0", "S1"], actions=["A0"], kinds=["K0"])
    model = Model.from_counts(np.array([[[[5, 0]], [[0, 5]]]]), d)  # A0 never moves anything
    rules = RuleSet.from_goals(d)
    scene = Scene.from_objects(d, [{"name": "o", "kind": "K0", "initial": "S0",
                                    "final": "S1"}])
    post = rule_posterior(rules, scene, outcome=outcome_given_target(model.transitions))
    assert not post.explained and post.rule == "S1" and post.p == 1.0
    assert satisfied(rules, scene.kinds, scene.final).tolist() == [[False], [True]]


def test_two_moves_one_rule_explains_give_that_rule() -> None:
    """Every scene of two demonstrated moves (and 0-2 untouched objects) that exactly one
    rule explains -- both moved objects covered and put where it wants them, the untouched
    ones not against it -- gets that rule as the MAP rule in at least 90 % of them."""
    import itertools

    model = _paper()
    d = model.domain
    a, b, _ = d.states
    pear, lemon, chicken = d.kinds
    rules = _rules(d, {"all_a": {"target": a}, "all_b": {"target": b},
                       "fruit_a": {"target": a, "kinds": [pear, lemon]},
                       "fruit_b": {"target": b, "kinds": [pear, lemon]},
                       "sort": {"map": {pear: a, lemon: b, chicken: a}}})
    outcome = outcome_given_target(model.transitions)
    hits = total = 0
    starts = d.start_states
    for r, name in enumerate(rules.names):
        covered = [k for k in d.kinds if rules.target_of(name, k) is not None]
        for k1, k2 in itertools.combinations_with_replacement(covered, 2):
            moved = []
            for j, k in enumerate((k1, k2)):
                t = rules.target_of(name, k)
                moved.append({"name": f"m{j}", "kind": k, "initial": next(
                    s for s in starts if s != t), "final": t})
            for extra in itertools.product(d.kinds, starts, repeat=1):
                scene = Scene.from_objects(d, [*moved, {"name": "u", "kind": extra[0],
                                                        "initial": extra[1]}])
                sat = satisfied(rules, scene.kinds, scene.final)
                moved_ok = [all(rules.targets[q, scene.kinds[j]] == scene.final[j]
                                for j in (0, 1)) and sat[q, 2] for q in range(len(rules))]
                if sum(moved_ok) != 1 or not moved_ok[r]:
                    continue
                total += 1
                hits += rule_posterior(rules, scene, outcome=outcome).rule == name
    assert total >= 10, total
    assert hits / total >= 0.9, (hits, total)
    print(f"two-move scenes one rule explains: {hits}/{total} MAP correct")
