"""What an exploration tries: frozen, checked settings for :func:`likeme.loops.explore.explore`
(uniform: the same number of trials for every row) and
:func:`likeme.loops.explore.directed.explore_directed` (a budget spent where it changes the
robot's decisions most).

    from likeme.loops.explore import ExecutorSettings, ExploreSettings, explore
    what = ExploreSettings(log="explore.jsonl", kinds=("pear",), trials=10, seed=0)
    result = explore(settings=what, executor=ExecutorSettings(workers=2))

    from likeme.loops.explore.directed import DirectedSettings, explore_directed
    result = explore_directed(settings=what, directed=DirectedSettings(budget=180))

Names (kinds, states, actions, the focus) are checked against the robot's domain when the
exploration starts; everything else is checked here, on construction (DataError, one line).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from likeme.base.errors import DataError
from likeme.base.limits import MAX_TRIALS, check_count_flag
from likeme.core.decisions.inference import check_tau
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.uncertainty.objectives import DEFAULT_OBJECTIVE, check_objective
from likeme.spec.similarity import SHARED_ALIKE, check_alike_prior

__all__ = ["ExploreSettings", "DirectedSettings", "DEFAULT_TRIALS", "DEFAULT_BATCH",
           "DEFAULT_PRIOR", "DEFAULT_BELIEF", "check_belief", "check_seed", "name_tuple"]

#: Trials per (kind, state, action) of a uniform exploration: the paper's.
DEFAULT_TRIALS = 10
#: Trials chosen per round: small, so each choice sees nearly all the evidence; enough to
#: keep two workers busy (rounds are fixed by this, never by the number of workers).
DEFAULT_BATCH = 4
#: Pseudo-count of the exploration's own belief where the aimed prior gives none, and the
#: usual numeric ``--belief`` (Jeffreys: 1/2 per next state): with 0, one success would make
#: a row certain and it would never be tried again.
DEFAULT_PRIOR = 0.5
#: The belief a directed exploration chooses with unless told: the aimed prior with its stay
#: pool (likeme.core.learning.aimed_prior, ``stay=True``), DEFAULT_PRIOR where an action
#: aims nowhere.
#: On the study's bank it decides right more often at 180 trials than DEFAULT_PRIOR alone,
#: and than without the stay pool, on seeds neither was developed on (docs/results.md,
#: "Exploration").
DEFAULT_BELIEF = AIMED


def name_tuple(value: Sequence[str] | None) -> tuple[str, ...] | None:
    """Names kept as a tuple (one string is one name, not its letters; None stays None)."""
    if value is None:
        return None
    if isinstance(value, str):
        return (value,)
    return tuple(value)


def check_seed(seed: object) -> None:
    """DataError unless ``seed`` is a whole number (a bool is not)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise DataError(f"seed must be a whole number, got {seed!r}")


@dataclass(frozen=True)
class ExploreSettings:
    """What to explore and where to log it.

    log: the JSON Lines log appended to and resumed from. kinds / states / actions: the rows
    tried (None: every kind, the start states, every action). trials: per row, for a
    uniform exploration (a directed one spends ``DirectedSettings.budget`` instead). seed:
    the base of every trial's seed. distractors / appearance: other objects on the table in
    every trial and appearance samples recorded (uniform only; see
    ``likeme.loops.explore.crowded``). progress: show a progress bar.
    """

    log: Path
    kinds: Sequence[str] | None = None   # kept as a tuple
    states: Sequence[str] | None = None
    actions: Sequence[str] | None = None
    trials: int = DEFAULT_TRIALS
    seed: int = 0
    distractors: int = 0
    appearance: bool = False
    progress: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "log", Path(self.log))
        for name in ("kinds", "states", "actions"):
            object.__setattr__(self, name, name_tuple(getattr(self, name)))
        check_count_flag(self.trials, flag="trials", limit=MAX_TRIALS)
        check_seed(self.seed)


def check_belief(prior: object) -> float | str:
    """A directed exploration's ``--belief``: AIMED, SHARED, SHARED_TILT, or a pseudo-count >= 0
    (DataError listing them, and SHARED_ALIKE, which explore_directed resolves first with
    the robot's domain): the values a model's prior takes (check_model_prior)."""
    checked = check_alike_prior(prior, flag="--belief")
    if checked == SHARED_ALIKE:
        raise DataError(f"--belief {SHARED_ALIKE} needs the domain; explore_directed "
                        "resolves it")
    return checked


def _positive(flag: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise DataError(f"{flag} must be a positive integer, got {value!r}")
    return value


@dataclass(frozen=True, eq=False)
class DirectedSettings:
    """How a directed exploration spends its trials.

    budget: trials of this plan in all. focus: ``(kind, current, goal)``, the one decision a
    watched demonstration asks for (None: self-discovery, every decision). batch: trials
    chosen per round. belief: the pseudo-count, AIMED, SHARED or SHARED_ALIKE (the shared
    prior leaning on the kinds most alike, likeme.spec.similarity) the choices are made with;
    tau: the act-or-ask threshold of the decisions they serve; objective: what they serve
    (likeme.core.uncertainty.objectives.OBJECTIVES); teacher: ``(K, S, G)`` weight of each
    decision (likeme.core.uncertainty.teacher), None: all alike. plan: the plan's tag in the
    log (None: plan_name's; likeme.loops.teacher_loop gives each demonstration's trials
    their own).
    """

    budget: int
    focus: tuple[str, str, str] | None = None
    batch: int = DEFAULT_BATCH
    belief: float | str = DEFAULT_BELIEF
    tau: float = 0.5
    objective: str = DEFAULT_OBJECTIVE
    teacher: np.ndarray | None = None
    plan: str | None = None

    def __post_init__(self) -> None:
        _positive("--budget", self.budget)
        _positive("--batch", self.batch)
        object.__setattr__(self, "belief", check_alike_prior(self.belief, flag="--belief"))
        object.__setattr__(self, "tau", check_tau(self.tau))
        object.__setattr__(self, "objective", check_objective(self.objective))
        if self.focus is not None:
            if len(self.focus) != 3:
                raise DataError(f"focus must be (kind, state, goal), got {self.focus!r}")
            object.__setattr__(self, "focus", tuple(map(str, self.focus)))
