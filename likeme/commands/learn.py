"""``likeme learn INPUT -o MODEL``: learn the transition model from the robot's trials."""

from __future__ import annotations

import argparse

from likeme.core import DATASETS, check_prior, learn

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
                             "likelihood, as in the paper)")
    parser.add_argument("-o", "--output", metavar="MODEL", required=True,
                        help="model file to write (atomically)")


def run(args: argparse.Namespace) -> int:
    prior = check_prior(args.prior, flag="--prior")
    from likeme.spec import load_domain

    domain = load_domain(args.domain).domain if args.domain else None
    model = learn(args.input, domain=domain, prior=prior)
    model.save(args.output)
    d = model.domain
    explored = model.transitions.explored_
    n_unexplored = int((~explored).sum())
    n = int(model.counts.sum())
    print(f"learned from {args.input}: {n} trial{'s' if n != 1 else ''}, {len(d.kinds)} kinds, "
          f"{len(d.states)} states, {len(d.actions)} actions, prior {prior:g}")
    if n_unexplored:
        print(f"unexplored (kind, state, action): {n_unexplored} of {explored.size}")
    print(f"wrote {args.output}")
    return 0
