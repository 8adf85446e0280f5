"""Action elimination in the planner's backward induction: backing up only the rows that may
be best gives the very bits of backing up every row, on random domains, and the shortcut is
really taken on a problem of the benchmark's shape."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.core import Domain, Model
from likeme.core.planning.bounds import FULL_SHARE, Pruned
from likeme.core.planning.costs import Costs
from likeme.core.planning.dp import solve
from likeme.core.planning.kernel import Kernel
from likeme.core.planning.plan import Planner


def _problem(seed: int, n_states: int, n_actions: int, n_kinds: int = 1):
    rng = np.random.default_rng(seed)
    dom = Domain(states=[f"s{i}" for i in range(n_states)],
                 actions=[f"a{i}" for i in range(n_actions)],
                 kinds=[f"k{i}" for i in range(n_kinds)])
    conc = rng.choice([0.05, 0.3, 1.0])
    counts = rng.multinomial(int(rng.integers(1, 12)), rng.dirichlet(np.full(n_states, conc)),
                             size=(n_kinds, n_states, n_actions))
    counts[rng.random(counts.shape[:3]) < 0.1] = 0  # some rows never tried
    return Planner(Model.from_counts(counts, dom, float(rng.choice([0.0, 0.5]))))


def _solve(planner: Planner, costs: Costs, kind: int, goals: np.ndarray, prune: bool):
    kappa = np.asarray(costs.action_costs(planner.domain.actions)) / (costs.reward + costs.fail)
    targets = planner.targets_[goals]
    return solve(planner.kernels_[kind], planner._now(kind, targets),
                 planner.step_[kind:kind + 1], targets,
                 np.moveaxis(planner.alive_[kind:kind + 1, :, goals], -1, 0), kappa,
                 costs.tau, costs.horizon, prune=prune)


def _same(a, b) -> None:
    for field in a.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=field)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(0, 2**32 - 1), st.integers(2, 30), st.integers(1, 12), st.integers(1, 12),
       st.sampled_from([0.0, 0.01, 0.1]), st.floats(0.05, 0.95), st.sampled_from([0.0, 1.0]),
       st.booleans())
def test_pruned_backups_give_the_same_bits(seed, n_states, n_actions, horizon, act, ask, fail,
                                           every_goal):
    planner = _problem(seed, n_states, n_actions)
    costs = Costs(reward=1.0, ask=ask * (1.0 + fail), fail=fail, act_default=act,
                  horizon=horizon)
    goals = np.arange(n_states) if every_goal else np.array([seed % n_states])
    _same(_solve(planner, costs, 0, goals, True), _solve(planner, costs, 0, goals, False))


def test_the_benchmark_shape_prunes_most_rows(monkeypatch):
    rng = np.random.default_rng(0)  # as benchmarks/planning.py, at 60 states x 30 actions
    dom = Domain(states=[f"s{i}" for i in range(60)], actions=[f"a{i}" for i in range(30)],
                 kinds=["k0"])
    counts = rng.multinomial(10, rng.dirichlet(np.full(60, 0.05)), size=(1, 60, 30))
    planner = Planner(Model.from_counts(counts, dom))
    costs = Costs(reward=1.0, ask=0.4, fail=1.0, act_default=0.02, horizon=10)
    chosen = []
    real = Kernel.backup_rows

    def counting(self, w, index):
        chosen.append(len(index))
        return real(self, w, index)

    monkeypatch.setattr(Kernel, "backup_rows", counting)
    for goals in (np.array([7]), np.arange(60)):
        chosen.clear()
        pruned = _solve(planner, costs, 0, goals, True)
        assert len(chosen) >= 3  # most late steps take the shortcut
        assert max(chosen) <= FULL_SHARE * 60 * 30 * len(goals)
        _same(pruned, _solve(planner, costs, 0, goals, False))


def test_values_that_decrease_back_up_every_row():
    rng = np.random.default_rng(3)
    probs = rng.dirichlet(np.full(8, 0.3), size=(1, 8, 4))
    kernel = Kernel.from_probs(probs)
    kappa = np.zeros(4)
    pruned = Pruned(kernel, kappa, 1, np.ones(8, dtype=bool))
    qv = np.empty((8, 4))
    w0 = rng.random(8)
    pruned.backup(w0, None, qv, np.full(8, np.inf))
    w1 = w0 - 0.1  # W fell: no bound holds, so every row is backed up again
    pruned.backup(w1, w0, qv, np.full(8, np.inf))
    want = np.einsum("sat,t->sa", probs[0], w1)
    np.testing.assert_allclose(qv, want, rtol=1e-13)


@pytest.mark.parametrize("n_kinds", [1, 2])
def test_some_rows_backed_up_alone_are_the_full_backups_bits(n_kinds):
    rng = np.random.default_rng(n_kinds)
    probs = np.zeros((n_kinds, 9, 5, 9))
    for idx in np.ndindex(n_kinds, 9, 5):
        succ = rng.choice(9, size=9 if rng.random() < 0.15 else 2, replace=False)
        probs[idx][succ] = rng.dirichlet(np.ones(len(succ)))
    kernel = Kernel.from_probs(probs)
    w = rng.random((3, n_kinds * 9))
    full = kernel.backup(w, out=np.empty((3, probs[..., 0].size))).reshape(-1)
    for m in (1, 2, 5, full.size):
        index = np.sort(rng.choice(full.size, size=m, replace=False))
        np.testing.assert_array_equal(kernel.backup_rows(w.reshape(-1), index), full[index])
