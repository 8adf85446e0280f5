"""Robot factories for the CLI tests (``--robot tests.robots:make``)."""

from __future__ import annotations

from likeme.testing import ScriptedRobot


def make(domain: str | None = None) -> ScriptedRobot:
    return ScriptedRobot(domain=domain)


def make_paper() -> ScriptedRobot:
    return ScriptedRobot()


NOT_CALLABLE = 3
