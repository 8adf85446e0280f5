"""MkDocs hook: the CLI reference, generated from ``likeme.cli``'s argparse parsers.

A page that holds the marker ``<!-- likeme-cli -->`` gets, in its place, one section
per command: its help line, its usage and a table of every argument (flags, value,
default, help). Nothing is written by hand, so the page cannot drift from the code.
"""

from __future__ import annotations

import argparse
import html

__all__ = ["MARKER", "cli_markdown", "on_page_markdown"]

MARKER = "<!-- likeme-cli -->"


def _cell(text: str) -> str:
    return html.escape(" ".join(str(text).split())).replace("|", "\\|")


def _names(action: argparse.Action) -> str:
    if action.option_strings:
        names = ", ".join(f"`{o}`" for o in action.option_strings)
        if action.nargs != 0:
            metavar = action.metavar or action.dest.upper()
            if isinstance(metavar, tuple):
                metavar = " ".join(metavar)
            names += f" {_cell(metavar)}"
        return names
    metavar = action.metavar or action.dest
    return f"`{metavar}`"


def _default(action: argparse.Action) -> str:
    if action.nargs == 0 or action.default in (None, argparse.SUPPRESS):
        return ""
    if action.required:
        return "required"
    if isinstance(action.default, (list, tuple)):
        return _cell(" ".join(map(str, action.default))) or ""
    return f"`{_cell(action.default)}`" if str(action.default) else ""


def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    text = parser._get_formatter()._expand_help(action) if action.help else ""
    if action.choices and not isinstance(action, argparse._SubParsersAction):
        text += f" (one of: {', '.join(map(str, action.choices))})"
    if action.option_strings and action.required:
        text += " (required)"
    return _cell(text)


def _command(name: str, parser: argparse.ArgumentParser) -> str:
    usage = parser.format_usage().removeprefix("usage: ").strip()
    lines = [f"## likeme {name}", "", _cell(parser.description or ""), "",
             "```text", usage, "```", "",
             "| argument | default | meaning |", "|---|---|---|"]
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        lines.append(f"| {_names(action)} | {_default(action)} | {_help(parser, action)} |")
    return "\n".join(lines) + "\n"


def cli_markdown() -> str:
    """Every ``likeme`` command's section, in the order ``likeme --help`` lists them."""
    from likeme.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    intro = [f"`likeme` has {len(sub.choices)} commands. "
             "Every one takes `--help`; no option may be abbreviated.", "",
             "| command | what it does |", "|---|---|"]
    intro += [f"| [`{n}`](#likeme-{n}) | {_cell(p.description or '')} |"
              for n, p in sub.choices.items()]
    return "\n".join(intro) + "\n\n" + "\n".join(
        _command(n, p) for n, p in sub.choices.items())


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    if MARKER not in markdown:
        return markdown
    return markdown.replace(MARKER, cli_markdown())
