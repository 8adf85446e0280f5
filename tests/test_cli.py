"""The dispatcher: no parser accepts abbreviated options (argparse's prefix matching would
read one option as another)."""

from __future__ import annotations

import argparse
import subprocess
import sys

import pytest

from likeme.cli import COMMANDS, build_parser


def _parsers(parser: argparse.ArgumentParser):
    yield parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _parsers(sub)


def test_every_parser_refuses_abbreviations():
    parsers = list(_parsers(build_parser()))
    assert len(parsers) == len(COMMANDS) + 1
    assert all(p.allow_abbrev is False for p in parsers), [p.prog for p in parsers
                                                           if p.allow_abbrev]


@pytest.mark.parametrize("args, prefix", [
    (["imitate", "gambit", "--robot-f", "left"], "--robot-f"),
    (["learn", "gambit", "-o", "m.json", "--pri", "1"], "--pri"),
])
def test_a_prefix_of_an_option_is_not_that_option(args, prefix, tmp_path):
    done = subprocess.run([sys.executable, "-m", "likeme.cli", *args], capture_output=True,
                          text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 2
    assert "unrecognized arguments" in done.stderr and prefix in done.stderr
    assert not (tmp_path / "m.json").exists()


def test_a_value_that_starts_with_a_minus_and_a_digit_is_a_value():
    parsers = list(_parsers(build_parser()))
    explore = next(p for p in parsers if p.prog.endswith(" explore"))
    assert explore.parse_args(["--trials", "-1", "--log", "x"]).trials == -1  # refused later
    infer = next(p for p in parsers if p.prog.endswith(" infer"))
    args = infer.parse_args(["m.json", "--to", "-0.1,0.15", "--from", "-.2,-0.3"])
    assert (args.final, args.initial) == ("-0.1,0.15", "-.2,-0.3")
    with pytest.raises(SystemExit):   # an option that is no number is still an option
        infer.parse_args(["m.json", "--to", "-x"])
