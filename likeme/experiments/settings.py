"""What :func:`likeme.experiments.reproduce.reproduce` runs: frozen settings, checked on
construction (DataError, one line naming the value and the valid range).

    from likeme.experiments import reproduce
    from likeme.experiments.settings import ReproduceSettings, StudySettings
    run = ReproduceSettings(trials=2, executions=1, kinds=("chicken",), seed=4)
    result = reproduce(out="report", settings=run, studies=StudySettings(trials=100))

:class:`ReproduceSettings` is Table I's experiment: the exploration (when there is no
model), the model's prior, the executions and the decisions' threshold;
:func:`likeme.experiments.executed.executed_table` takes the same object and reads its
execution part. :class:`StudySettings`: the experiments beside Table I, all off unless told.
Kind names are checked against the model's domain when the run starts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from likeme.base.errors import DataError
from likeme.base.limits import MAX_EXECUTIONS, MAX_TIDY_CASES, MAX_TRIALS, check_count_flag
from likeme.core import check_tau
from likeme.core.learning.empirical_bayes import EB
from likeme.core.learning.transitions import check_model_prior
from likeme.core.uncertainty.posterior import check_confidence
from likeme.loops.explore.settings import DEFAULT_TRIALS, check_seed, name_tuple
from likeme.loops.settings import DEFAULT_TAU

__all__ = ["ReproduceSettings", "StudySettings", "DEFAULT_REPRODUCE", "NO_STUDIES",
           "DEFAULT_EXECUTIONS", "DEFAULT_STUDY_SEEDS"]

#: Runs of each demonstration by each approach [runs]: the paper's.
DEFAULT_EXECUTIONS = 10
#: Seeds the exploration and fewer-trials studies average over [seeds].
DEFAULT_STUDY_SEEDS = 10


@dataclass(frozen=True)
class ReproduceSettings:
    """Table I's experiment.

    trials: exploration trials per (kind, state, action) when there is no model to
    reproduce from. executions: runs per demonstration and approach [runs] (0: the
    predicted table only; ``executed_table`` needs >= 1). tau: the act-or-ask threshold in
    [0, 1]. seed: the base of every trial's, scene's and study's seed. kinds: the object
    kinds (None: all the domain's; kept as a tuple). prior: the Dirichlet pseudo-count
    (>= 0), ``"eb"``, ``"aimed"`` or ``"shared"`` (None: the model's own, 0 when exploring;
    likeme.core.learning.empirical_bayes). confidence: in (0, 1), decisions also need the
    success's lower credible bound at this level to clear tau (None: the paper's rule on
    the mean). progress: show progress bars.
    """

    trials: int = DEFAULT_TRIALS
    executions: int = DEFAULT_EXECUTIONS
    tau: float = DEFAULT_TAU
    seed: int = 0
    kinds: Sequence[str] | None = None
    prior: float | str | None = None
    confidence: float | None = None
    progress: bool = False

    def __post_init__(self) -> None:
        check_count_flag(self.trials, flag="trials", limit=MAX_TRIALS)
        check_count_flag(self.executions, flag="executions", limit=MAX_EXECUTIONS, minimum=0)
        object.__setattr__(self, "tau", check_tau(self.tau))
        check_seed(self.seed)
        object.__setattr__(self, "kinds", name_tuple(self.kinds))
        if self.prior not in (None, EB):
            object.__setattr__(self, "prior", check_model_prior(self.prior))
        object.__setattr__(self, "confidence", check_confidence(self.confidence))


@dataclass(frozen=True)
class StudySettings:
    """The experiments beside Table I (all off by default).

    trials: with > 0, the exploration study (uniform vs directed) on a bank of this many
    simulator trials per row [trials], and with more than one kind the fewer-trials study
    on it (likeme.experiments.fewer_trials). seeds: the seeds both studies average over.
    tidy: seeded scenes of the tidy-up experiment [scenes] (0: none).
    """

    trials: int = 0
    seeds: int = DEFAULT_STUDY_SEEDS
    tidy: int = 0

    def __post_init__(self) -> None:
        check_count_flag(self.trials, flag="study trials", limit=MAX_TRIALS, minimum=0)
        if isinstance(self.seeds, bool) or not isinstance(self.seeds, int) or self.seeds < 1:
            raise DataError(f"study seeds must be a whole number >= 1, got {self.seeds!r}")
        check_count_flag(self.tidy, flag="tidy", limit=MAX_TIDY_CASES, minimum=0)


#: Table I's experiment at the paper's sizes, and no study beside it: the defaults.
DEFAULT_REPRODUCE = ReproduceSettings()
NO_STUDIES = StudySettings()
