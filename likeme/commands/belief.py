"""The flags of the model's own uncertainty, shared by infer, evaluate, imitate and
reproduce: ``--confidence C`` (act only if the lower credible bound of the success clears
tau) and ``--prior P`` (the Dirichlet pseudo-count, default: the model's own). Not a
command itself."""

from __future__ import annotations

import argparse

from likeme.base.errors import DataError
from likeme.core import Model, check_prior
from likeme.core.learning.aimed_prior import AIMED
from likeme.core.learning.empirical_bayes import EB, resolve_prior
from likeme.core.learning.shared_prior import SHARED
from likeme.core.learning.tilted_prior import SHARED_TILT
from likeme.core.uncertainty.posterior import check_confidence

__all__ = ["add_arguments", "check", "with_prior"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--confidence", default=None, metavar="C",
                        help="act only if the lower credible bound of P(success) at level C "
                             "in (0, 1) also clears tau, else ask (reason 'unsure'); "
                             "default: the paper's rule on the mean")
    parser.add_argument("--prior", default=None, metavar="P",
                        help="Dirichlet pseudo-count per next state (>= 0, or 'eb': the one "
                             "of highest marginal likelihood of the model's own counts; "
                             "'aimed': each row whose action aims at another state shrunk "
                             "toward the pooled rate of reaching the aim, strength by "
                             "empirical Bayes; 'shared': each kind's rows drawn from a "
                             "Dirichlet fitted to the other kinds' counts of the same state "
                             "and action; 'shared-tilt': the same with each kind's "
                             "tilt per motion (how much more often its actions reach "
                             "their aim than the other kinds say); "
                             "default: the model's own, 0 for logs and counts); use e.g. "
                             "eb or 1 with --confidence, since prior 0 makes 10/10 a "
                             "certainty")


def check(args: argparse.Namespace) -> tuple[float | str | None, float | None]:
    """``(prior: a number, 'eb', 'aimed', 'shared', 'shared-tilt' or None; confidence or
    None)`` from the
    flags, or a DataError naming one."""
    prior = args.prior
    if prior not in (None, EB, AIMED, SHARED, SHARED_TILT):
        try:
            prior = check_prior(prior, flag="--prior")
        except DataError:
            raise DataError(f"--prior must be a finite number >= 0, {EB}, {AIMED}, {SHARED} "
                            f"or {SHARED_TILT}, got {args.prior!r}") from None
    return prior, check_confidence(args.confidence, flag="--confidence")


def with_prior(model: Model, prior: float | str | None) -> Model:
    """``model`` re-fitted with pseudo-count ``prior`` (``'eb'``: fitted to its counts;
    itself for None or the same prior)."""
    prior = resolve_prior(prior, model.counts)
    if prior is None or prior == model.prior:
        return model
    return Model.from_counts(model.counts, model.domain, prior)
