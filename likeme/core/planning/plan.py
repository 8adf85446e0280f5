"""The act-or-ask planner: the expected-utility policy over several steps on the robot's own
learned model, with asking the human as one of its actions (see :mod:`likeme.core.planning.dp`).

An episode ends when the object reaches the goal's target (+reward), when the robot asks
(-ask; the human finishes), when a robot action leaves the object where none of its actions
can reach the target any more (-fail: e.g. off the table for this robot), or when the
horizon is used up elsewhere (-fail). Every action the robot takes costs its ``act``.
With H = 1 and free actions this is Algorithm 2's ``p >= tau`` exactly.

As in Algorithm 2, the robot never executes an action it has never tried from the state it
is in (possible only with a Dirichlet prior > 0): there it asks (reason ``unexplored``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from likeme.core.decisions.act_or_ask import (
    CONFIDENT,
    IMPOSSIBLE,
    REASONS,
    UNCERTAIN,
    UNEXPLORED,
    act_or_ask,
)
from likeme.core.planning.costs import Costs
from likeme.core.planning.dp import Tables, alive, solve
from likeme.core.planning.kernel import Kernel

if TYPE_CHECKING:
    from likeme.core.learning.model import Model

__all__ = ["Plan", "Planner", "Step", "plan", "PLAN_REASONS"]

PLAN_REASONS = (*REASONS, "done")  # "done": the object already is at the target
_DONE = len(REASONS)
_KEEP = 8  # solved costs a Planner keeps (each: (H, kinds, states, goals) tables)


@dataclass(frozen=True)
class Step:
    """What the policy does in one state with some steps left: ``do`` is ``act`` (then
    ``action`` names it), ``ask`` or ``done``; ``reason`` one of PLAN_REASONS."""

    do: str
    action: str | None
    reason: str


@dataclass(frozen=True)
class Plan:
    """The plan for an object of ``kind`` in ``current`` pursuing ``goal`` (target state
    ``target``) with ``costs`` (their ``horizon`` H).

    Now: ``action`` is the robot's best own action (None when none can reach the target),
    ``ask`` whether it asks the human instead, ``done`` whether the object already is at
    the target; ``reason`` as :class:`likeme.core.Decision`'s, or ``done``.
    Under the policy from here: ``p_self`` P(the robot reaches the target by itself within
    H), ``p_ask`` P(it ends by asking), ``p_fail`` the rest, ``expected_actions`` its own
    actions, ``expected_utility`` in the costs' units. ``p_act``: ``p_self`` had it acted
    now (at H = 1, the paper's ``P(X_f = target | current, a_MAP)``).
    ``policy[h - 1][j]``: the :class:`Step` in state ``states[j]`` with ``h`` steps left.
    ``line``: the likely course from ``current``, one dict per step (``state``, ``do``,
    ``action``, ``outcomes`` next state -> probability, ``then`` next state -> what the
    policy does there: ``{"do": "act"|"ask"|"done"|"fail", "action": name or None}``).
    """

    kind: str
    current: str
    goal: str
    target: str
    costs: Costs
    action: str | None
    ask: bool
    done: bool
    reason: str
    p_self: float
    p_ask: float
    p_fail: float
    p_act: float
    expected_actions: float
    expected_utility: float
    states: tuple[str, ...]
    policy: tuple[tuple[Step, ...], ...]
    line: tuple[dict[str, Any], ...]

    @property
    def now(self) -> str:
        """``"done"``, ``"ask"`` or the action to execute now."""
        return "done" if self.done else "ask" if self.ask else str(self.action)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dict of every field; the policy as one ``{state: step}`` per steps left,
        from H down to 1."""
        d = {f: getattr(self, f) for f in self.__dataclass_fields__}
        d["states"] = list(self.states)
        d["line"] = [dict(step) for step in self.line]
        d["costs"] = self.costs.to_dict()
        d["now"] = self.now
        d["policy"] = [{"steps_left": h, "steps": {s: asdict(st) for s, st in
                                                   zip(self.states, self.policy[h - 1],
                                                       strict=True)}}
                       for h in range(len(self.policy), 0, -1)]
        return d


class Planner:
    """Exact finite-horizon planning on a fitted model for every (kind, state, goal).

    Attributes: ``kernel`` (sparse transitions), ``alive_`` (n_kinds, n_states, n_goals)
    bool: some action sequence can bring the object from the state to the goal's target.
    """

    def __init__(self, model: Model) -> None:
        self.model = model
        self.domain = d = model.domain
        probs: np.ndarray = model.transitions.probs_
        self.targets_ = np.asarray(d.targets(), dtype=np.intp)
        self.kernels_ = [Kernel.from_probs(probs[k:k + 1]) for k in range(len(d.kinds))]
        self.alive_ = alive(probs, self.targets_)
        # (K, S, S) one-step reach
        self.step_ = np.asarray((probs > 0).any(axis=2), dtype=np.float64)
        self.explored_ = model.transitions.explored_
        self._probs_t = model.goals.probs_t_  # (K, S, S', A): P(s' | s, a) by successor
        self._solved: dict[Costs, tuple[Tables, np.ndarray]] = {}
        self._last: tuple[Costs, tuple[Tables, np.ndarray]] | None = None

    def solved(self, costs: Costs) -> tuple[Tables, np.ndarray]:
        """Every (kind, goal) solved at once and kept (the last few costs): the tables and
        their ``(H, K, S, G)`` reason codes (index into PLAN_REASONS)."""
        last = self._last
        if last is not None and last[0] is costs:  # the costs asked last (no hashing)
            return last[1]
        hit = self._solved.get(costs)
        if hit is None:
            if len(self._solved) >= _KEEP:
                self._solved.pop(next(iter(self._solved)))
            t = self.tables(costs)
            hit = self._solved[costs] = (t, _reasons(t, self.explored_, self.targets_))
        self._last = (costs, hit)
        return hit

    def choose(self, k: int, c: int, g: int, costs: Costs) -> tuple[int, bool, int, float]:
        """The act-or-ask choice now, by index: (best own action or -1, ask, reason code,
        ``p_act``); from :meth:`solved` (one lookup after the first call)."""
        t, codes = self.solved(costs)
        h = costs.horizon - 1
        code = int(codes[h, k, c, g])
        action = -1 if code in (IMPOSSIBLE, _DONE) else int(t.action[h, k, c, g])
        p_act = 1.0 if code == _DONE else float(t.p_act[h, k, c, g])
        return action, code not in (CONFIDENT, _DONE), code, p_act

    def tables(self, costs: Costs, *, kind: int | None = None,
               goal: int | None = None) -> Tables:
        """The solved policy for one kind (default: each kind, stacked) and one goal
        (default: every goal); arrays ``(H, n_kinds', n_states, n_goals')``."""
        kinds = range(len(self.domain.kinds)) if kind is None else [kind]
        goals = np.arange(len(self.targets_)) if goal is None else np.array([goal])
        kappa = costs.kappa(self.domain.actions)
        targets = self.targets_[goals]
        parts = [solve(self.kernels_[k], self._now(k, targets), self.step_[k:k + 1], targets,
                       np.moveaxis(self.alive_[k:k + 1, :, goals], -1, 0), kappa, costs.tau,
                       costs.horizon)
                 for k in kinds]
        if len(parts) == 1:
            return parts[0]
        return Tables(**{f: np.concatenate([getattr(p, f) for p in parts], axis=1)
                         for f in Tables.__dataclass_fields__})

    def _now(self, k: int, targets: np.ndarray) -> np.ndarray:
        """``P(target | s, a)`` of kind ``k`` for each of ``targets``: (G, 1, S, A)."""
        rows = self._probs_t[k]  # (S, S', A)
        if len(targets) == 1:
            return np.ascontiguousarray(rows[:, targets[0]])[None, None]
        return np.ascontiguousarray(rows[:, targets].transpose(1, 0, 2))[:, None]

    def plan(self, *, kind: str, current: str, goal: str, costs: Costs) -> Plan:
        """The plan for one object (names in domain order; unknown ones raise
        UnknownNameError listing the valid ones)."""
        d = self.domain
        k, c, g = d.index("kind", kind), d.index("state", current), d.index("goal", goal)
        if costs in self._solved:
            full, codes_full = self._solved[costs]
            t = Tables(**{f: getattr(full, f)[:, k:k + 1, :, g:g + 1]
                          for f in Tables.__dataclass_fields__})
            codes = codes_full[:, k, :, g]
        else:
            t = self.tables(costs, kind=k, goal=g)
            codes = _reasons(t, self.explored_[k:k + 1], self.targets_[g:g + 1])[:, 0, :, 0]
        h = costs.horizon - 1
        code = int(codes[h, c])
        acting = code == CONFIDENT
        value = float(t.value[h, 0, c, 0]) if acting or code == _DONE else costs.tau
        p_self = float(t.p_self[h, 0, c, 0]) if acting or code == _DONE else 0.0
        p_ask = float(t.p_ask[h, 0, c, 0]) if acting else float(code != _DONE)
        act = int(t.action[h, 0, c, 0])
        return Plan(
            kind=kind, current=current, goal=goal, target=d.states[self.targets_[g]],
            costs=costs, action=None if code in (IMPOSSIBLE, _DONE) else d.actions[act],
            ask=code not in (CONFIDENT, _DONE), done=code == _DONE, reason=PLAN_REASONS[code],
            p_self=p_self, p_ask=p_ask, p_fail=max(0.0, 1.0 - p_self - p_ask),
            p_act=float(t.p_act[h, 0, c, 0]) if code != _DONE else 1.0,
            expected_actions=float(t.n_actions[h, 0, c, 0]) if acting else 0.0,
            expected_utility=costs.utility(value), states=d.states,
            policy=self._steps(t, codes), line=self._line(k, g, c, t, codes))

    def _steps(self, t: Tables, codes: np.ndarray) -> tuple[tuple[Step, ...], ...]:
        acts = self.domain.actions
        return tuple(tuple(Step(_DO[int(cd)], acts[int(a)] if cd == CONFIDENT else None,
                                PLAN_REASONS[int(cd)])
                           for a, cd in zip(t.action[h, 0, :, 0], codes[h], strict=True))
                     for h in range(codes.shape[0]))

    def _line(self, k: int, g: int, c: int, t: Tables,
              codes: np.ndarray) -> tuple[dict[str, Any], ...]:
        """The likely course from ``c``: after each action, the outcome that contributes
        most to reaching the target by itself; ``then`` says what the policy does after
        each outcome (``done``, ``act``, ``ask``, ``fail``: a dead state or no steps left)."""
        d, probs = self.domain, self.model.transitions.probs_
        target, alive_ = int(self.targets_[g]), self.alive_[k, :, g]
        line: list[dict[str, Any]] = []
        for h in range(codes.shape[0] - 1, -1, -1):
            cd = int(codes[h, c])
            step: dict[str, Any] = {"steps_left": h + 1, "state": d.states[c], "do": _DO[cd],
                                    "action": None, "outcomes": {}, "then": {}}
            line.append(step)
            if cd != CONFIDENT:
                break
            a = int(t.action[h, 0, c, 0])
            row = probs[k, c, a]
            after = t.p_self[h - 1, 0, :, 0] if h else np.zeros(len(row))
            after = np.where(alive_, after, 0.0)
            after[target] = 1.0
            nz = np.flatnonzero(row)
            step["action"] = d.actions[a]
            step["outcomes"] = {d.states[j]: float(row[j]) for j in nz}
            step["then"] = {d.states[j]: self._then(j, h, target, alive_, t, codes) for j in nz}
            c = int(np.argmax(row * after)) if (row * after).any() else int(np.argmax(row))
            if step["then"][d.states[c]]["do"] != "act":
                line.append({"steps_left": h, "state": d.states[c],
                             "do": step["then"][d.states[c]]["do"],
                             "action": None, "outcomes": {}, "then": {}})
                break
        return tuple(line)

    def _then(self, j: int | np.integer, h: int, target: int, alive_: np.ndarray, t: Tables,
              codes: np.ndarray) -> dict[str, str | None]:
        """What the policy does after an action's outcome ``j`` with ``h`` steps left."""
        if j == target:
            return {"do": "done", "action": None}
        if not alive_[j] or not h:
            return {"do": "fail", "action": None}
        do = _DO[int(codes[h - 1, j])]
        return {"do": do, "action": self.domain.actions[int(t.action[h - 1, 0, j, 0])]
                if do == "act" else None}


_DO = {CONFIDENT: "act", UNCERTAIN: "ask", IMPOSSIBLE: "ask", UNEXPLORED: "ask", _DONE: "done"}


def _reasons(t: Tables, explored: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """(H, K', S, G') reason code of every step of a solution; ``explored`` (K', S, A),
    ``targets`` (G',) the solved goals' target states."""
    kk = np.arange(explored.shape[0])[None, :, None, None]
    ss = np.arange(explored.shape[1])[None, None, :, None]
    tried = explored[kk, ss, t.action]
    # The one act-or-ask rule, on the planner's terms: ``t.acts`` is "acting is worth at
    # least asking" (at H = 1 with free actions: P(success) >= tau).
    code = act_or_ask(t.acts.astype(np.float64), tau=1.0, reachable=t.reach,
                      explored=tried).astype(np.int8)
    code[:, :, targets, np.arange(len(targets))] = _DONE
    return code


def plan(model: Model, *, kind: str, current: str, goal: str, costs: Costs | None = None) -> Plan:
    """:meth:`Planner.plan` on ``model`` (default costs: the paper's tau = 0.5, H = 1)."""
    return Planner(model).plan(kind=kind, current=current, goal=goal, costs=costs or Costs())
