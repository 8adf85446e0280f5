"""The ``likeme`` command: a thin dispatcher over ``likeme.commands.<name>``.

Each command module offers ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int``. Errors that likeme raises on purpose (LikemeError) become one
line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from likeme.core.errors import LikemeError

__all__ = ["main", "COMMANDS"]

COMMANDS: tuple[str, ...] = (
    "learn", "infer", "evaluate", "show",
    "watch", "look",
    "explore", "imitate", "reproduce", "demo",
    "export", "export-lerobot", "import-bag",
)


def _available(names: Sequence[str] = COMMANDS) -> dict[str, object]:
    mods = {}
    for name in names:
        module = f"likeme.commands.{name.replace('-', '_')}"
        try:
            mods[name] = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
    return mods


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with ``only``, just that command's (so that running one
    command does not import the others' dependencies)."""
    parser = argparse.ArgumentParser(
        prog="likeme", allow_abbrev=False,
        description="Goal-based imitation learning: explore, learn, watch, imitate or ask.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, mod in _available((only,) if only else COMMANDS).items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP,  # type: ignore[attr-defined]
                           allow_abbrev=False)
        mod.add_arguments(p)  # type: ignore[attr-defined]
        p.set_defaults(_run=mod.run)  # type: ignore[attr-defined]
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    only = argv[0] if argv and argv[0] in COMMANDS else None
    parser = build_parser(only)
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except LikemeError as exc:
        print(f"likeme {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"likeme {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
