"""The action choice: the highest success, and the nearest expected miss where no action
can reach the goal's tolerance."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.continuous import choose
from likeme.continuous import decide as decide_module
from likeme.continuous.boxes import sobol_unit
from likeme.continuous.decide import HOPELESS, N_SEARCH, _nearest

START = np.array([-0.2, 0.3])
#: on the table, but beyond every place's range (x <= 0.35) and every push's reach
BEYOND = np.array([0.55, 0.0])


def _miss(model, kind: str, action: str, params: dict[str, float], far2: float) -> float:
    m = next(a for a in model.for_kind(kind) if a.action == action)
    theta = np.array([[params[n] for n in m.names_]])
    return -_nearest(m.predict(START, theta), BEYOND, far2)[1]


def _far2(model) -> float:
    lo_x, hi_x, lo_y, hi_y = model.spec.geometry.bounds()
    return (hi_x - lo_x) ** 2 + (hi_y - lo_y) ** 2


@pytest.mark.parametrize("kind", ["pear", "chicken"])
def test_where_nothing_reaches_the_goal_the_choice_is_the_nearest_miss(small_model, kind,
                                                                       monkeypatch) -> None:
    c = choose(small_model, kind=kind, start=START, goal=BEYOND)
    assert c.p_success < HOPELESS
    far2 = _far2(small_model)
    chosen = _miss(small_model, kind, c.action, c.params, far2)
    for m in small_model.for_kind(kind):   # no point of any action's first pass is nearer
        u = sobol_unit(N_SEARCH, len(m.names_), 0)
        pred = m.predict(START, m.low_ + u * (m.high_ - m.low_))
        assert chosen <= -_nearest(pred, BEYOND, far2)[1] + 1e-12
    monkeypatch.setattr(decide_module, "HOPELESS", 0.0)   # the success's own argmax
    plain = choose(small_model, kind=kind, start=START, goal=BEYOND)
    assert chosen <= _miss(small_model, kind, plain.action, plain.params, far2)


def test_where_an_action_reaches_the_goal_the_choice_is_the_highest_success(
        small_model, monkeypatch) -> None:
    goal = np.array([0.1, 0.1])
    c = choose(small_model, kind="chicken", start=START, goal=goal)
    assert c.p_success >= HOPELESS
    monkeypatch.setattr(decide_module, "HOPELESS", 0.0)
    assert choose(small_model, kind="chicken", start=START, goal=goal) == c
