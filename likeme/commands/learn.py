"""``likeme learn INPUT -o MODEL``: learn the transition model from the robot's trials."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from likeme.core import DATASETS, learn

__all__ = ["HELP", "add_arguments", "run"]

HELP = "learn a model from an experience log (.jsonl), a counts table (.csv) or a dataset"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", metavar="INPUT",
                        help="a .jsonl experience log, a .csv counts table, or a built-in "
                             f"dataset ({', '.join(DATASETS)})")
    parser.add_argument("--domain", metavar="FILE", default=None,
                        help="domain file, any (a names-only one or the one the robot was "
                             "explored with); with a log, its kinds, states and actions must "
                             "be the log's (default: the log's own domain, else the paper's)")
    parser.add_argument("--prior", metavar="P", default="0",
                        help="Dirichlet pseudo-count per next state (default 0 = maximum "
                             "likelihood, as in the paper), 'aimed', or 'shared': each kind's "
                             "rows drawn from a Dirichlet fitted to the other kinds' counts, "
                             "or 'shared-alike': the same, the kinds most alike in mass, size, "
                             "shape and colour (the domain file's) weighing most, or "
                             "'shared-tilt': the shared prior with each kind's tilt per motion "
                             "(how much more often its actions reach their aim) (recorded in "
                             "the model file)")
    parser.add_argument("-o", "--output", metavar="MODEL", required=True,
                        help="model file to write (atomically)")


def _continuous(args: argparse.Namespace):
    """The continuous model of a .jsonl log with positions and parameters (None without),
    in --domain's file or the one its header records."""
    from pathlib import Path  # noqa: PLC0415

    if Path(args.input).suffix.lower() != ".jsonl" or not Path(args.input).is_file():
        return None
    from likeme.core.learning.experience import read_log_header  # noqa: PLC0415
    from likeme.spec import DomainSpec, load_domain  # noqa: PLC0415

    if args.domain:
        spec = load_domain(args.domain)
    else:
        header = read_log_header(args.input)
        if header is None or not isinstance(header.get("spec"), dict):
            return None
        spec = DomainSpec.from_dict(header["spec"], where=f"{args.input}:1: spec")
    if not any(a.ranges for a in spec.actions.values()):
        return None
    from likeme.continuous import learn_continuous  # noqa: PLC0415

    return learn_continuous(args.input, spec)


def _spec(args: argparse.Namespace):
    """The DomainSpec of --domain, else the one a .jsonl log's header records, else the
    paper's (the kinds' mass, size, shape and colour for --prior shared-alike)."""
    from pathlib import Path  # noqa: PLC0415

    from likeme.core.learning.experience import read_log_header  # noqa: PLC0415
    from likeme.spec import DomainSpec, load_domain  # noqa: PLC0415

    if args.domain:
        return load_domain(args.domain)
    if Path(args.input).suffix.lower() == ".jsonl" and Path(args.input).is_file():
        header = read_log_header(args.input)
        if header is not None and isinstance(header.get("spec"), dict):
            return DomainSpec.from_dict(header["spec"], where=f"{args.input}:1: spec")
    return load_domain(None)


def run(args: argparse.Namespace) -> int:
    from likeme.spec import load_domain
    from likeme.spec.similarity import SHARED_ALIKE, check_alike_prior, resolve_alike

    prior = check_alike_prior(args.prior, flag="--prior")
    similarity = None
    if prior == SHARED_ALIKE:
        prior, similarity = resolve_alike(prior, _spec(args))

    domain = load_domain(args.domain).domain if args.domain else None
    model = learn(args.input, domain=domain, prior=prior, similarity=similarity)
    continuous = _continuous(args)
    if continuous is None:
        model.save(args.output)
    else:
        from likeme.continuous.store import save_model  # noqa: PLC0415
        save_model(args.output, counts=model, continuous=continuous)
    d = model.domain
    explored = model.transitions.explored_
    n_unexplored = int((~explored).sum())
    n = int(model.counts.sum())
    print(f"learned from {args.input}: {n} trial{'s' if n != 1 else ''}, {len(d.kinds)} kinds, "
          f"{len(d.states)} states, {len(d.actions)} actions, prior {_prior_text(model)}")
    if n_unexplored:
        print(f"unexplored (kind, state, action): {n_unexplored} of {explored.size}")
    if continuous is not None:
        n_c = sum(len(m.trials_.modes) for m in continuous.actions_.values())
        print(f"continuous model: {n_c} trials with positions, {len(continuous.actions_)} "
              "(kind, parameterised action) Gaussian-process self-models")
    print(f"wrote {args.output}")
    return 0


def _prior_text(model: Any) -> str:
    """The prior as the summary line prints it (the shared prior with its strengths, the
    tilted one also with each kind's tilt per motion)."""
    tm = model.transitions
    if tm.shared_ is None or np.isnan(tm.shared_.strength_).all():
        return str(tm.prior) if isinstance(tm.prior, str) else f"{tm.prior:g}"
    pairs = zip(model.domain.actions, tm.shared_.strength_, strict=True)
    lam = ", ".join(f"{a} {v:.3g}" for a, v in pairs if not np.isnan(v))
    alike = ", the kinds weighted by how alike they are" if model.similarity is not None else ""
    tilt = ""
    if tm.tilt_ is not None and tm.tilt_.delta_.size:
        d = model.domain
        tilt = "; tilt in logits: " + ", ".join(
            f"{k} {u} {tm.tilt_.delta_[i, j]:+.2f}" for i, k in enumerate(d.kinds)
            for j, u in enumerate(d.motions[:tm.tilt_.delta_.shape[1]]))
    return f"{tm.prior} (strength in pseudo-trials: {lam}{alike}{tilt})"
