"""Inference timings: likeme's exact numpy enumeration vs pgmpy and pyAgrum, same model,
same process.

One decision (Algorithm 2) needs three queries of the goal-based network (Fig. 2c):
``P(G | x_i, x_f)``, ``P(A | x_i, g_MAP)`` and ``P(X_f | x_i, a_MAP)``. We time
``likeme.decide`` against those three queries with pgmpy's VariableElimination and
BeliefPropagation (junction tree) and pyAgrum's LazyPropagation, then the batched form
(``GoalModel.decide_all``: every (kind, initial, final) demonstration at once) at the
paper's size and at 100 states x 60 actions.

    .venv/bin/python benchmarks/inference.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import pyagrum as gum
    from pgmpy.factors.discrete import TabularCPD
    from pgmpy.inference import BeliefPropagation, VariableElimination
    from pgmpy.models import DiscreteBayesianNetwork

import likeme
from likeme.core import Domain, Model, demonstrations


def _tables(model: Model, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Proper CPD tables P(A | Xi, G) (S, G, A) and P(Xf | Xi, A) (S, A, S); all-zero rows
    (never queried with the evidence we use) are filled uniform."""
    agg = np.array(model.goals.action_given_goal_[k])
    agg[agg.sum(-1) == 0] = 1.0 / agg.shape[-1]
    probs = np.array(model.transitions.probs_[k])
    probs[probs.sum(-1) == 0] = 1.0 / probs.shape[-1]
    return agg, probs


def pgmpy_network(model: Model, k: int) -> DiscreteBayesianNetwork:
    agg, probs = _tables(model, k)
    n_s, n_g, n_a = agg.shape
    bn = DiscreteBayesianNetwork([("G", "A"), ("Xi", "A"), ("Xi", "Xf"), ("A", "Xf")])
    bn.add_cpds(TabularCPD("G", n_g, np.full((n_g, 1), 1 / n_g)),
                TabularCPD("Xi", n_s, np.full((n_s, 1), 1 / n_s)),
                TabularCPD("A", n_a, agg.reshape(-1, n_a).T, ["Xi", "G"], [n_s, n_g]),
                TabularCPD("Xf", n_s, probs.reshape(-1, n_s).T, ["Xi", "A"], [n_s, n_a]))
    return bn


def pyagrum_network(model: Model, k: int) -> gum.BayesNet:
    agg, probs = _tables(model, k)
    n_s, n_g, n_a = agg.shape
    bn = gum.BayesNet()
    for name, card in (("G", n_g), ("Xi", n_s), ("A", n_a), ("Xf", n_s)):
        bn.add(gum.RangeVariable(name, name, 0, card - 1))
    for a, b in (("G", "A"), ("Xi", "A"), ("Xi", "Xf"), ("A", "Xf")):
        bn.addArc(a, b)
    bn.cpt("G").fillWith([1 / n_g] * n_g)
    bn.cpt("Xi").fillWith([1 / n_s] * n_s)
    for var, table, axes in (("A", agg, ("Xi", "G", "A")), ("Xf", probs, ("Xi", "A", "Xf"))):
        cpt = bn.cpt(var)
        order = tuple(reversed(cpt.names))  # toarray()/fillWith layout
        cpt.fillWith(np.transpose(table, [axes.index(n) for n in order]).ravel().tolist())
    return bn


class PgmpyDecider:
    def __init__(self, engine) -> None:
        self.e = engine

    def _q(self, var, ev):
        return self.e.query([var], evidence=ev, show_progress=False).values

    def decide(self, i, f, targets):
        g = int(np.argmax(self._q("G", {"Xi": i, "Xf": f})))
        a = int(np.argmax(self._q("A", {"Xi": i, "G": g})))
        return g, a, float(self._q("Xf", {"Xi": i, "A": a})[targets[g]])


class AgrumDecider:
    def __init__(self, bn) -> None:
        self.ie = gum.LazyPropagation(bn)

    def _q(self, var, ev):
        self.ie.setEvidence(ev)  # replaces the previous evidence
        self.ie.makeInference()
        return self.ie.posterior(var).toarray()

    def decide(self, i, f, targets):
        g = int(np.argmax(self._q("G", {"Xi": i, "Xf": f})))
        a = int(np.argmax(self._q("A", {"Xi": i, "G": g})))
        return g, a, float(self._q("Xf", {"Xi": i, "A": a})[targets[g]])


def per_call(fn, *, repeat: int, min_time: float = 0.05) -> float:
    """Best-of-``repeat`` mean time of one call [s], each repeat a window of at least
    ``min_time / 5`` (short windows: the best one dodges other processes on a shared machine)."""
    n = 1
    while True:
        t = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t
        if dt >= min_time / 5 or n >= 1 << 20:
            break
        n *= 2
    best = dt / n
    for _ in range(repeat - 1):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t) / n)
    return best


def fmt(seconds: float) -> str:
    for unit, scale in (("s", 1), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:8.2f} {unit}"
    return f"{seconds / 1e-9:8.1f} ns"


def paper_size(repeat: int) -> None:
    model = likeme.learn("gambit")
    d, k = model.domain, 0  # pear
    targets = model.goals.targets_
    demos = [(d.states.index(i), d.states.index(f)) for i, f in demonstrations(d)]
    bn = pgmpy_network(model, k)
    deciders = {"pgmpy VariableElimination": PgmpyDecider(VariableElimination(bn)),
                "pgmpy BeliefPropagation": PgmpyDecider(BeliefPropagation(bn)),
                "pyAgrum LazyPropagation": AgrumDecider(pyagrum_network(model, k))}
    # Same answers first: the timings compare equal work.
    for name, dec in deciders.items():
        for i, f in demos:
            mine = likeme.decide(model, kind=d.kinds[k], initial=d.states[i], final=d.states[f])
            g, a, p = dec.decide(i, f, targets)
            assert (d.goal_names[g], d.actions[a]) == (mine.goal, mine.action), name
            assert abs(p - mine.p_success) < 1e-9, name

    def one_ours():
        for i, f in demos:
            likeme.decide(model, kind="pear", initial=d.states[i], final=d.states[f])

    t_ours = per_call(one_ours, repeat=repeat) / len(demos)
    print(f"Paper's network (3 states, 6 actions, 3 goals), kind pear, {len(demos)} "
          "interesting demonstrations\n")
    print(f"{'one decision (3 queries)':28s} {'time':>11s} {'likeme is':>14s} "
          f"{'one goal query':>15s}")
    print(f"{'likeme.decide':28s} {fmt(t_ours):>11s}")
    for name, dec in deciders.items():
        t = per_call(lambda dec=dec: [dec.decide(i, f, targets) for i, f in demos],
                     repeat=max(2, repeat // 2), min_time=0.05) / len(demos)
        t_q = per_call(lambda dec=dec: dec._q("G", {"Xi": 1, "Xf": 0}),
                       repeat=max(2, repeat // 2))
        print(f"{name:28s} {fmt(t):>11s} {t / t_ours:12.0f}x {fmt(t_q):>15s}")
    n_demos = len(d.kinds) * len(d.states) ** 2

    def batch():
        b = model.goals.decide_all(tau=0.5)
        return b.at_initial("action"), b.at_initial("p_success"), b.at_initial("reason")

    t_batch = per_call(batch, repeat=repeat)
    t_full = per_call(lambda: model.goals.decide_all(tau=0.5).action, repeat=repeat)
    print(f"\nbatched decide_all: every (kind, initial, final) = {n_demos} demonstrations")
    print(f"  {fmt(t_batch)} per call = {fmt(t_batch / n_demos)} per demonstration "
          f"({t_ours / (t_batch / n_demos):.0f}x faster than likeme.decide per demonstration)")
    print(f"  with every current state too (K*S^3 = {n_demos * len(d.states)} decisions): "
          f"{fmt(t_full / (n_demos * len(d.states)))} per decision")


def large(repeat: int, *, n_states: int = 100, n_actions: int = 60, n_kinds: int = 3) -> None:
    rng = np.random.default_rng(0)
    dom = Domain(states=[f"s{i}" for i in range(n_states)],
                 actions=[f"a{i}" for i in range(n_actions)],
                 kinds=[f"k{i}" for i in range(n_kinds)])
    counts = rng.multinomial(10, rng.dirichlet(np.full(n_states, 0.1)),
                             size=(n_kinds, n_states, n_actions))
    model = Model.from_counts(counts, dom, prior=0.1)
    n_demos = n_kinds * n_states ** 2

    def batch():
        b = model.goals.decide_all(tau=0.5)
        return b.at_initial("action"), b.at_initial("p_success"), b.at_initial("reason")

    t_batch = per_call(batch, repeat=repeat)
    t_one = per_call(lambda: likeme.decide(model, kind="k0", initial="s3", final="s7"),
                     repeat=repeat)
    print(f"\n{n_states} states x {n_actions} actions x {n_kinds} kinds ({n_states} goals)")
    print(f"  batched decide_all, {n_demos} demonstrations: {fmt(t_batch)} per call = "
          f"{fmt(t_batch / n_demos)} per demonstration")
    print(f"  likeme.decide (one):  {fmt(t_one)}")
    ie = AgrumDecider(pyagrum_network(model, 0))
    targets = model.goals.targets_
    t_agrum = per_call(lambda: ie.decide(3, 7, targets), repeat=max(2, repeat // 3))
    print(f"  pyAgrum LazyPropagation, 3 queries: {fmt(t_agrum)}  "
          f"(likeme.decide {t_agrum / t_one:.0f}x faster; batched "
          f"{t_agrum / (t_batch / n_demos):.0f}x per demonstration)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    repeat = 3 if args.quick else 15
    load = os.getloadavg()[0]
    print(f"(load average {load:.1f} on {os.cpu_count()} cores; times are best of {repeat})\n")
    paper_size(repeat)
    large(repeat)


if __name__ == "__main__":
    main()
