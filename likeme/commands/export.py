"""``likeme export MODEL --format FORMAT -o FILE``: the learned goal network (transition
CPTs per kind and the goal model) for pgmpy, pyAgrum and other Bayesian-network tools, in
any of ``likeme.io.formats.NETWORK_FORMATS``."""

from __future__ import annotations

import argparse

from likeme.core import load_model
from likeme.io.formats import BIF_FORMATS, NETWORK_FORMATS, export_network, format_for

__all__ = ["HELP", "add_arguments", "run"]

HELP = (f"write a model's Bayesian network as {' or '.join(f.upper() for f in BIF_FORMATS)} "
        "(for pgmpy, pyAgrum, GeNIe)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="model file written by `likeme learn`")
    parser.add_argument("--format", choices=BIF_FORMATS, default=None,
                        help="output format (default: from the suffix: " + "; ".join(
                            f"{'/'.join(f.suffixes)} for {name.upper()}"
                            for name, f in NETWORK_FORMATS.items()) + ")")
    parser.add_argument("-o", "--output", metavar="FILE", required=True,
                        help="network file to write (atomically)")


def run(args: argparse.Namespace) -> int:
    fmt = args.format or format_for(args.output)
    model = load_model(args.model)
    export_network(model, args.output, fmt=fmt)
    d = model.domain
    print(f"wrote {args.output} ({fmt}): nodes kind, initial, goal, action, final; "
          f"{len(d.kinds)} kinds, {len(d.states)} states, {len(d.actions)} actions, "
          f"{len(d.goals)} goals")
    return 0
