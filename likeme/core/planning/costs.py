"""Costs: what reaching a goal is worth, what acting, asking and failing cost, and how many
steps the robot may plan ahead (the paper's footnote 2: tau from rewards and costs).

Units are arbitrary but shared (e.g. seconds of a person's time). The planner
(:mod:`likeme.core.planning.plan`) maximises expected utility:

- reaching the goal's target state is worth ``reward`` (R);
- every action the robot takes costs ``act`` (one number, or per action name; unlisted
  actions cost ``act_default``);
- asking the human costs ``ask`` and reaches the goal for sure;
- a failed task (the object where none of the robot's actions can bring it to the target,
  or not at the target when the ``horizon`` H is used up) costs ``fail``.

With H = 1 and no action cost, the robot acts exactly when
``P(success) >= tau = 1 - ask / (reward + fail)``: the paper's threshold.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from likeme.base.errors import DataError, UnknownNameError
from likeme.core.learning.transitions import check_nonnegative

__all__ = ["Costs", "CostTerm", "COST_TERMS", "COST_KEYS", "MAX_HORIZON"]

MAX_HORIZON = 1000  # steps; the policy table is (H, kinds, states, goals): bounds its memory


@dataclass(frozen=True)
class CostTerm:
    """One term of the planner's costs: its ``[costs]`` key (and Costs field), its
    command-line flag (``likeme.commands.costflags`` adds one per term), the flag's
    metavar and help; ``per_action``: a number or ``ACTION=C`` per action (the flag
    repeats); ``steps``: a whole number of steps (not a cost: ``--tau`` may go with it)."""

    key: str
    flag: str
    metavar: str
    help: str
    per_action: bool = False
    steps: bool = False


#: The terms, in the order the flags are listed. A new term: one entry here, its field on
#: Costs and how it enters the planner's numbers (``kappa``, ``tau``, ``scale``) below.
COST_TERMS = (
    CostTerm("reward", "--reward", "R", "worth of reaching the goal"),
    CostTerm("act", "--cost-act", "C|ACTION=C",
             "cost of each action the robot takes (repeat ACTION=C per action)",
             per_action=True),
    CostTerm("ask", "--cost-ask", "C",
             "cost of asking the human (who then reaches the goal for sure)"),
    CostTerm("fail", "--cost-fail", "C", "cost of a failed task (e.g. the object off the table)"),
    CostTerm("horizon", "--horizon", "H",
             "steps the robot plans ahead (default: the domain file's, else 1)", steps=True),
)
COST_KEYS = tuple(t.key for t in COST_TERMS)
_FLAGS = {t.key: t.flag for t in COST_TERMS}


def _horizon(value: Any, name: str) -> int:
    try:
        ok = not isinstance(value, bool) and float(value) == int(value)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or not 1 <= int(value) <= MAX_HORIZON:
        raise DataError(f"{name} must be a whole number of steps in 1..{MAX_HORIZON}, "
                        f"got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Costs:
    """Reward, costs and horizon of the act-or-ask planner (see the module docstring).

    ``tau`` is derived: ``1 - ask / (reward + fail)``, the ask option's utility on the
    scale where failure is 0 and the goal 1 (:meth:`from_tau` keeps a given tau exactly).
    Build from a file's ``[costs]`` table or flags with :meth:`from_mapping`.
    """

    reward: float = 1.0
    ask: float = 0.5
    fail: float = 0.0
    act_default: float = 0.0
    act: Mapping[str, float] = field(default_factory=dict)
    horizon: int = 1
    tau: float = math.nan

    def __post_init__(self) -> None:
        for key in ("reward", "ask", "fail", "act_default"):
            object.__setattr__(self, key, check_nonnegative(getattr(self, key),
                                                            name=_label(key, "costs")))
        acts = {str(a): check_nonnegative(c, name=f"costs.act.{a}")
                for a, c in dict(self.act).items()}
        object.__setattr__(self, "act", MappingProxyType(acts))
        object.__setattr__(self, "horizon", _horizon(self.horizon, "costs.horizon"))
        _check_scale(self.reward, self.ask, self.fail, lambda k: f"costs.{k}")
        if math.isnan(self.tau):
            object.__setattr__(self, "tau", 1.0 - self.ask / (self.reward + self.fail))

    def __hash__(self) -> int:
        return hash((self.reward, self.ask, self.fail, self.act_default,
                     tuple(sorted(self.act.items())), self.horizon, self.tau))

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_tau(cls, tau: float, *, horizon: int = 1) -> Costs:
        """The paper's threshold as costs: reward 1, fail 0, ask 1 - tau, free actions;
        ``tau`` is kept bit for bit (``1 - (1 - tau)`` may round)."""
        from likeme.core.decisions.inference import check_tau  # noqa: PLC0415 (keeps costs import-light)

        t = check_tau(tau)
        return cls(reward=1.0, ask=1.0 - t, fail=0.0, horizon=horizon, tau=t)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], *, actions: Sequence[str] | None = None,
                     where: str = "costs", flags: bool = False) -> Costs:
        """Costs from a mapping with keys ``reward``, ``act``, ``ask``, ``fail``, ``horizon``
        (all optional; defaults: the paper's tau = 0.5, H = 1). ``act`` is a number or a
        mapping action -> number; ``actions`` (the domain's) validates its names. Errors name
        the key as ``where.key``, or the command-line flag when ``flags``."""
        if not isinstance(values, Mapping):
            raise DataError(f"{where} must be a table of {', '.join(COST_KEYS)}")
        unknown = sorted(set(values) - set(COST_KEYS))
        if unknown:
            raise DataError(f"{where}: unknown key {unknown[0]!r}; valid: {', '.join(COST_KEYS)}")
        name: Callable[[str], str] = (lambda k: _FLAGS[k]) if flags else (lambda k: f"{where}.{k}")
        kw: dict[str, Any] = {}
        # plain costs first, then the steps, then the per-action terms (the first bad one
        # is the one named)
        for t in sorted(COST_TERMS, key=lambda t: (t.per_action, t.steps)):
            if t.key not in values:
                continue
            if t.per_action:
                kw[f"{t.key}_default"], kw[t.key] = _act(values[t.key], name(t.key), actions)
            elif t.steps:
                kw[t.key] = _horizon(values[t.key], name(t.key))
            else:
                kw[t.key] = check_nonnegative(values[t.key], name=name(t.key))
        d = cls()
        _check_scale(kw.get("reward", d.reward), kw.get("ask", d.ask), kw.get("fail", d.fail),
                     name)
        return cls(**kw)

    # ------------------------------------------------------------------ the planner's numbers
    @property
    def scale(self) -> float:
        """What is at stake: the utility between a failed task and the goal."""
        return self.reward + self.fail

    def kappa(self, actions: Sequence[str]) -> np.ndarray:
        """``(A,)`` each action's cost on the normalised scale (failure 0, the goal 1)."""
        return np.asarray(self.action_costs(actions)) / self.scale

    def utility(self, u: float) -> float:
        """A normalised utility ``u`` back in the costs' units."""
        return u * self.scale - self.fail

    # ------------------------------------------------------------------ queries
    def action_costs(self, actions: Sequence[str]) -> list[float]:
        """The cost of each action in ``actions`` (domain order); an action named in
        ``act`` that the domain does not have is an UnknownNameError."""
        if not self.act:
            return [self.act_default] * len(actions)
        for a in self.act:
            if a not in actions:
                raise UnknownNameError("action", a, actions, where="costs.act")
        return [self.act.get(a, self.act_default) for a in actions]

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (``act`` as the default and the per-action overrides)."""
        return {"reward": self.reward, "ask": self.ask, "fail": self.fail,
                "act": {"default": self.act_default, **self.act}, "horizon": self.horizon,
                "tau": self.tau}


def _check_scale(reward: float, ask: float, fail: float, name: Callable[[str], str]) -> None:
    """reward + fail > 0 (something is at stake) and ask <= reward + fail (tau >= 0)."""
    scale = reward + fail
    if scale <= 0:
        raise DataError(f"{name('reward')} + {name('fail')} must be > 0 (otherwise nothing "
                        "is at stake)")
    if ask > scale:
        raise DataError(f"{name('ask')} = {ask:g} exceeds {name('reward')} + {name('fail')} = "
                        f"{scale:g}: asking would be worse than failing (ask = reward + fail is "
                        "tau = 0: the robot always tries)")


def _label(key: str, where: str) -> str:
    return f"{where}.{'act' if key == 'act_default' else key}"


def _act(value: object, name: str,
         actions: Sequence[str] | None) -> tuple[float, dict[str, float]]:
    """``act`` as (default, per-action overrides)."""
    if not isinstance(value, Mapping):
        return check_nonnegative(value, name=name), {}
    default = 0.0
    per: dict[str, float] = {}
    for a, c in value.items():
        if a == "default" and (actions is None or a not in actions):
            default = check_nonnegative(c, name=f"{name}.default")
            continue
        if actions is not None and a not in actions:
            raise UnknownNameError("action", a, actions, where=name)
        per[str(a)] = check_nonnegative(c, name=f"{name}.{a}")
    return default, per
