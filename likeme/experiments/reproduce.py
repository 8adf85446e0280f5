"""Reproduce the paper's results from any model, or explore first: Fig. 5, Fig. 6,
Table I (predicted and executed) and report.html in one folder."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.files import make_folder
from likeme.core import Costs, DataError, Domain, Model, check_mimic, learn, load_model
from likeme.core.learning.empirical_bayes import resolve_prior
from likeme.core.tidying.rules import RuleSet
from likeme.experiments.cache import RunCache
from likeme.experiments.calibration import (
    calibration_figure,
    reliability,
    reliability_groups,
    threshold_sweep,
)
from likeme.experiments.calibration_noise import noise_floor
from likeme.experiments.continuous_html import section_if_ran
from likeme.experiments.executed import ExecutedTable, executed_table
from likeme.experiments.exploration import exploration_study
from likeme.experiments.fewer_trials import fewer_trials_study
from likeme.experiments.figures import fig5, fig6
from likeme.experiments.provenance import ran_on
from likeme.experiments.report import ReportContents, write_report
from likeme.experiments.settings import (
    DEFAULT_REPRODUCE,
    NO_STUDIES,
    ReproduceSettings,
    StudySettings,
)
from likeme.experiments.table1 import exploration_trials, predicted_table, write_table1
from likeme.experiments.tidy_report import TidySummary, tidy_experiment, tidy_html, write_tidy
from likeme.loops.explore import (
    DEFAULT_EXECUTOR,
    Executor,
    ExecutorSettings,
    ExploreResult,
    ExploreSettings,
    domain_of,
    explore,
    make_executor,
    progress_bar,
    simulated_robot,
)
from likeme.loops.explore.appearance_trials import samples_from_log
from likeme.robot import Robot, check_model_domain

__all__ = ["ReproduceResult", "reproduce", "model_from"]


@dataclass(frozen=True)
class ReproduceResult:
    """The files written and the numbers behind them."""

    out: Path
    model: Model
    source: str
    explored: ExploreResult | None
    predicted: dict[str, Any]
    executed: ExecutedTable | None
    files: dict[str, Path]
    tidy: TidySummary | None = None


def model_from(source: Model | str | Path, domain: Domain | None = None) -> Model:
    """A Model, a model file (``.json``), or anything ``learn`` reads (a ``.jsonl`` log in
    the domain its header records, a counts ``.csv`` or the built-in ``gambit`` in
    ``domain``, default the paper's)."""
    if isinstance(source, Model):
        return source
    suffix = Path(source).suffix
    if suffix == ".json":
        return load_model(source)
    return learn(source) if suffix == ".jsonl" else learn(source, domain=domain)


#: The folder in ``out`` of each watched demonstration's strip (what the robot saw).
STRIPS = "strips"


def reproduce(*, out: str | Path, model: Model | str | Path | None = None,
              robot: Callable[[], Robot] = simulated_robot, domain: Any = None,
              settings: ReproduceSettings = DEFAULT_REPRODUCE,
              studies: StudySettings = NO_STUDIES,
              executor: ExecutorSettings = DEFAULT_EXECUTOR,
              pool: Executor | None = None) -> ReproduceResult:
    """Write ``fig5.png``, ``fig6.png``, ``table1.json``, ``table1.md``, ``report.html``
    (and, when exploring, ``explore.jsonl`` and ``model.json``; when executing,
    ``strips/demoNN.png``: what the robot saw of each demonstration) into ``out``.

    model: what to reproduce from; None explores first (``settings.trials`` per state and
    action, resumable: the log in ``out`` is reused). settings
    (likeme.experiments.settings.ReproduceSettings): the trials, the executions per
    demonstration and approach for the executed table (0: predicted only; finished runs
    are kept in ``out/runs.jsonl`` and reused on the next call), tau, seed, kinds, the
    prior (None: the model's own, 0 when exploring) and confidence. robot / domain: the
    robot factory and the DomainSpec (or file) it speaks (default: the simulator, the
    paper's domain). Robots: the workers of ``executor``
    (``likeme.loops.explore.ExecutorSettings``) or an open ``pool``, shared by both stages.
    studies (StudySettings): with ``trials`` > 0, the exploration study (uniform vs
    directed, ``seeds`` seeds) on a bank of that many trials per row, explored into
    ``out/study-bank.jsonl`` (seed + 1), and with more than one kind the fewer-trials study
    on it (likeme.experiments.fewer_trials). ``tidy``: seeded scenes of the tidy-up
    experiment (0: none; rules from the domain file's ``[rules]``, costs and horizon from
    its ``[costs]``), written as tidy.json, tidy.png and a section of the report; the
    appearance model it needs comes from the exploration's own frames (explored with
    appearance samples), else from a pass of its own.
    """
    trials, executions, tau, seed = (settings.trials, settings.executions, settings.tau,
                                     settings.seed)
    kinds, prior, confidence = settings.kinds, settings.prior, settings.confidence
    progress, tidy = settings.progress, studies.tidy
    spec = domain_of(robot, domain)
    if executions > 0 or model is None:
        check_mimic(spec.domain, where=spec.source)   # before any robot work
    ran = ran_on(robot=robot, domain=spec.domain, spec=spec)
    out = Path(out)
    make_folder(out)
    own_pool = pool is None
    pool = make_executor(robot, executor) if pool is None else pool
    explored = None
    try:
        if model is None:
            log = out / "explore.jsonl"
            explored = explore(robot, settings=ExploreSettings(
                log=log, kinds=kinds, trials=trials, seed=seed, progress=progress,
                appearance=tidy > 0), domain=spec, pool=pool)
            model = learn(log, prior=0.0)
            prior = resolve_prior(prior, model.counts)
            if prior is not None and prior != model.prior:
                model = Model.from_counts(model.counts, model.domain, prior)
            source = f"learned from {log.name} ({len(explored.records)} trials)"
            model.save(out / "model.json")
        else:
            source = str(model) if not isinstance(model, Model) else "the given model"
            model = model_from(model, spec.domain)
            prior = resolve_prior(prior, model.counts)
            if prior is not None and prior != model.prior:
                model = Model.from_counts(model.counts, model.domain, prior)
        check_model_domain(model.domain, spec)
        kinds = tuple(model.domain.kinds if kinds is None else kinds)
        for kind in kinds:
            model.domain.index("kind", kind)
        bank = None
        if studies.trials > 0:
            bank = explore(robot, settings=ExploreSettings(
                log=out / "study-bank.jsonl", kinds=kinds, trials=studies.trials,
                seed=seed + 1, progress=progress), pool=pool)
        executed = None
        if executions > 0:
            with RunCache(out / "runs.jsonl") as cache:
                executed = executed_table(model, robot, spec=spec,
                                          settings=replace(settings, kinds=kinds),
                                          cache=cache, pool=pool, strips=out / STRIPS)
    finally:
        if own_pool:
            pool.close()
    tidied = None
    if tidy > 0:
        rules = RuleSet.from_dict(model.domain, spec.rules, where=spec.source)
        costs = Costs.from_mapping({**spec.costs, "horizon": spec.horizon or 1},
                                   actions=model.domain.actions)
        looks = None  # the exploration's own appearance samples when it recorded them
        if explored is not None and kinds == tuple(model.domain.kinds):
            try:
                looks = samples_from_log(explored.log, kinds).fit(kinds)
            except DataError:  # a log explored without them: a pass of its own instead
                looks = None
        with progress_bar(tidy, desc="tidy-up", enabled=progress) as bar:
            tidied = tidy_experiment(model, robot, rules, cases=tidy, seed=seed, costs=costs,
                                     appearance=looks, progress=lambda done, _n: bar.update(1))
    predicted = predicted_table(model, tau=tau, kinds=kinds, confidence=confidence)
    files = {"fig5": fig5(model, out / "fig5.png", kinds=kinds),
             "fig6": fig6(model, out / "fig6.png", tau=tau, kinds=kinds)}
    calibration = None
    if executed is not None:
        rel = reliability(model, executed, executions=executions)
        pred, _ = reliability_groups(model, executed)
        calibration = (rel, threshold_sweep(executed, confidence_lower=confidence is not None),
                       noise_floor(pred, np.full(len(pred), executions), measured=rel.ece))
        files["calibration"] = calibration_figure(*calibration[:2], out / "calibration.png",
                                                  tau=tau)
    files["table1.json"], files["table1.md"] = write_table1(
        out, tau=tau, trials=exploration_trials(model), executions=executions,
        predicted=predicted, executed=None if executed is None else executed.rates, ran=ran)
    extra = []
    if bank is not None:
        files["exploration"], files["exploration.md"], section = exploration_study(
            out, bank.records, model.domain, seeds=studies.seeds, tau=tau,
            robot="simulator" if ran.simulated else ran.robot)
        extra.append(section)
        if len({r["kind"] for r in bank.records}) > 1:  # a kind learned next to others
            files["fewer-trials"], files["fewer-trials.md"], section = fewer_trials_study(
                out, bank.records, model.domain, seeds=studies.seeds, tau=tau)
            extra.append(section)
    if (placed := section_if_ran(out)) is not None:   # reproduce --continuous ran here
        extra.append(placed)
    notes: list[str] = []
    per_kind: dict[str, int] | None = None
    if explored is not None:
        per_kind = {}
        for record in explored.records:
            per_kind[record["kind"]] = per_kind.get(record["kind"], 0) + 1
        notes.append(f"Exploration: {len(explored.records)} trials ({explored.ran} run now, "
                     f"{explored.reused} reused from the log); perception disagreed with "
                     f"{ran.owner} ground truth on {explored.n_disagreements} final states.")
    files["report.html"] = write_report(out, model=model, ran=ran, contents=ReportContents(
        predicted=predicted, source=source, tau=tau, executed=executed, executions=executions,
        trials=exploration_trials(model), kinds=kinds, notes=notes,
        disagreements=None if explored is None else explored.disagreements,
        explored_trials=per_kind, calibration=calibration,
        sections=(*extra, *(() if tidied is None else (tidy_html(tidied),)))))
    if tidied is not None:
        files.update(write_tidy(out, tidied))
    return ReproduceResult(out=out, model=model, source=source, explored=explored,
                           predicted=predicted, executed=executed, files=files, tidy=tidied)
