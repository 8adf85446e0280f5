"""The one act-or-ask rule: scalars and arrays, and every caller agrees with it."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from likeme.core import REASONS, act_or_ask, asks, decide, demonstrations, learn
from likeme.core.decisions.act_or_ask import CONFIDENT, confident


def _by_hand(p: float, tau: float, reachable: bool, explored: bool) -> str:
    if not reachable:
        return "impossible"
    if not explored:
        return "unexplored"
    return "confident" if p >= tau else "uncertain"


@given(st.floats(0, 1), st.floats(0, 1), st.booleans(), st.booleans())
def test_scalar_rule_is_the_papers(p, tau, reachable, explored):
    code = act_or_ask(p, tau=tau, reachable=reachable, explored=explored)
    assert isinstance(code, int)
    assert REASONS[code] == _by_hand(p, tau, reachable, explored)
    assert asks(code) == (REASONS[code] != "confident")


@given(st.lists(st.tuples(st.floats(0, 1), st.booleans(), st.booleans()), min_size=1,
                max_size=20), st.floats(0, 1))
def test_arrays_agree_with_scalars_elementwise(rows, tau):
    p, r, e = (np.array(col) for col in zip(*rows, strict=True))
    codes = act_or_ask(p, tau=tau, reachable=r, explored=e)
    assert codes.shape == p.shape
    assert [REASONS[c] for c in codes] == [_by_hand(*row[:1], tau, *row[1:]) for row in rows]


@given(st.lists(st.tuples(st.one_of(st.floats(0, 1), st.just(float("nan"))), st.booleans()),
                min_size=1, max_size=20), st.floats(0, 1))
def test_confident_mask_is_the_rules_confident_case(rows, tau):
    p, r = (np.array(col) for col in zip(*rows, strict=True))
    want = act_or_ask(p, tau=tau, reachable=r) == CONFIDENT
    np.testing.assert_array_equal(confident(p, tau=tau, reachable=r), want)


def test_single_and_batched_decisions_use_the_same_rule():
    model = learn("gambit")
    d = model.domain
    for tau in (0.0, 0.4, 0.5, 1.0):
        batch = model.goals.decide_all(tau=tau)
        for kind in d.kinds:
            for initial, final in demonstrations(d):
                one = decide(model, kind=kind, initial=initial, final=final, tau=tau)
                k, i, f = (d.index(a, n) for a, n in
                           (("kind", kind), ("state", initial), ("state", final)))
                assert REASONS[int(batch.at_initial("reason")[k, i, f])] == one.reason
                assert one.reason == _by_hand(one.p_success, tau, one.action is not None,
                                              one.reason != "unexplored")


@given(st.floats(0, 1), st.floats(0, 1), st.booleans(), st.booleans(), st.booleans(),
       st.one_of(st.none(), st.floats(0, 1)))
def test_an_uncertain_reading_asks_before_every_other_reason(p, tau, reachable, explored,
                                                             sure, lower):
    code = act_or_ask(p, tau=tau, reachable=reachable, explored=explored, lower=lower,
                      seen_sure=sure)
    trusted = act_or_ask(p, tau=tau, reachable=reachable, explored=explored, lower=lower)
    assert isinstance(code, int)
    assert REASONS[code] == (REASONS[trusted] if sure else "perception-uncertain")
    arr = act_or_ask(np.array([p, p]), tau=tau, reachable=reachable, explored=explored,
                     lower=lower, seen_sure=np.array([sure, True]))
    assert arr.tolist() == [code, trusted] and asks(arr[0]) == (not sure or asks(trusted))


def test_decide_asks_when_the_demonstration_was_not_seen_surely():
    model = learn("gambit")
    for initial, final in demonstrations(model.domain):
        for kind in model.domain.kinds:
            sure = decide(model, kind=kind, initial=initial, final=final)
            doubt = decide(model, kind=kind, initial=initial, final=final, seen_sure=False)
            assert doubt.ask_human and doubt.reason == "perception-uncertain"
            assert (doubt.goal, doubt.action, doubt.p_success) == \
                (sure.goal, sure.action, sure.p_success)
