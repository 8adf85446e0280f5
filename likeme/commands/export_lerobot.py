"""``likeme export-lerobot LOG_OR_RECORDINGS... -o DIR``: exploration trials (JSON Lines
logs) or recorded demonstrations (frame folders) as a LeRobot v3.0 dataset."""

from __future__ import annotations

import argparse

from likeme.io.lerobot import export_lerobot
from likeme.spec import load_domain

__all__ = ["HELP", "add_arguments", "run"]

HELP = "write exploration logs or recorded demonstrations as a LeRobot v3.0 dataset"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("sources", metavar="LOG_OR_RECORDING", nargs="+",
                        help=".jsonl exploration logs, or recorded-frame folders (not both)")
    parser.add_argument("--domain", metavar="FILE", default=None,
                        help="domain TOML file (default: the paper's tabletop domain)")
    parser.add_argument("--images", action="store_true",
                        help="store colour frames as PNG images in the parquet data instead "
                             "of an H.264 video")
    parser.add_argument("-o", "--output", metavar="DIR", required=True,
                        help="new dataset folder (written under a temporary name, then renamed)")


def run(args: argparse.Namespace) -> int:
    domain = load_domain(args.domain).domain if args.domain else None
    res = export_lerobot(args.sources, args.output, domain=domain, video=not args.images)
    print(f"wrote {res.folder}: LeRobot v3.0, {res.episodes} episodes, {res.frames} frames, "
          f"{len(res.tasks)} tasks ({', '.join(res.tasks)})")
    return 0
