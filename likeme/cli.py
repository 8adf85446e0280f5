"""The ``likeme`` command: a thin dispatcher over ``likeme.commands.<name>``.

Each command module offers ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int``. Errors that likeme raises on purpose (LikemeError), bad arguments
and every OS error (permission denied, a folder where a file should be, a symlink loop,
a full disk, a read-only folder, ...) become one line on stderr naming the path and the
cause, and exit status 2, never a traceback; Ctrl-C is exit status 130. A command that resumes
also offers ``resume_hint(args) -> str`` (what the interrupted run kept), printed with the
same "run the same command again to resume" line for every such command.

Run as the program (``main()`` without ``argv``), a process that loaded Ray ends with
``os._exit`` once its exit handlers ran and its output is flushed: Ray's native threads
can outlive ``ray.shutdown`` and crash the interpreter's teardown (a SIGSEGV in Ray's
metrics timer after Ctrl-C), which would turn exit status 130 into -11.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import re
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from likeme.base.errors import LikemeError, os_error_text

__all__ = ["main", "COMMANDS"]

COMMANDS: tuple[str, ...] = (
    "learn", "infer", "evaluate", "show",
    "watch", "look", "fit-appearance",
    "explore", "imitate", "reproduce", "demo",
    "export", "export-lerobot", "import-bag", "check-robot",
)


def _available(names: Sequence[str] = COMMANDS) -> dict[str, object]:
    mods: dict[str, object] = {}
    for name in names:
        module = f"likeme.commands.{name.replace('-', '_')}"
        try:
            mods[name] = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
    return mods


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error: ``likeme CMD: error: ...; see likeme CMD --help``
    (argparse's own prints the whole usage first), exit status 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # A value that starts with a minus and a digit is a value, not an option, as in
        # Python 3.13's argparse: 3.11's takes only a lone number so, and would read the
        # point in ``--to -0.1,0.15`` as an unknown option.
        self._negative_number_matcher = re.compile(r"-\.?\d")

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}; see {self.prog} --help\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with ``only``, just that command's (so that running one
    command does not import the others' dependencies)."""
    parser = _Parser(
        prog="likeme", allow_abbrev=False,
        description="Goal-based imitation learning: explore, learn, watch, imitate or ask.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, mod in _available((only,) if only else COMMANDS).items():
        info = mod.HELP  # type: ignore[attr-defined]
        p = sub.add_parser(name, help=info, description=info, allow_abbrev=False)
        mod.add_arguments(p)  # type: ignore[attr-defined]
        p.set_defaults(_run=mod.run,  # type: ignore[attr-defined]
                       _resume=getattr(mod, "resume_hint", None))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command ``argv`` (default: the program's arguments); its exit status."""
    code = _main(list(sys.argv[1:] if argv is None else argv))
    if argv is None and "ray" in sys.modules:
        _end(code)
    return code


def _end(code: int) -> NoReturn:
    """End the process with ``code`` past the interpreter's teardown (see the module doc)."""
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe or stream: nothing left to say
            pass
    os._exit(code)


def _main(argv: list[str]) -> int:
    only = argv[0] if argv and argv[0] in COMMANDS else None
    parser = build_parser(only)
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except LikemeError as exc:
        return _fail(args.command, str(exc))
    except OSError as exc:  # the OS error family
        if isinstance(exc, BrokenPipeError):
            return 0
        return _fail(args.command, os_error_text(exc))
    except RecursionError:
        return _fail(args.command, "input nested too deeply to read")
    except KeyboardInterrupt:
        print(_interrupted(args), file=sys.stderr)
        return 130


def _interrupted(args: argparse.Namespace) -> str:
    """The Ctrl-C line: what the run kept and how to resume, for a command that resumes."""
    hint = args._resume(args) if args._resume is not None else None
    if hint is None:
        return f"likeme {args.command}: interrupted"
    return f"likeme {args.command}: interrupted; {hint}: run the same command again to resume"


def _fail(command: str, message: str) -> int:
    first = " ".join(message.split()) or "failed"
    print(f"likeme {command}: error: {first}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
