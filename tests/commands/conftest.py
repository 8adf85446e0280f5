"""Shared set-up of the command tests: the paper's model, learned once by the CLI."""

from __future__ import annotations

import pytest

from tests.commands.cli_run import likeme


@pytest.fixture(scope="session")
def gambit_model(tmp_path_factory):
    """``likeme learn gambit -o model.json``: the paper's Gambit counts as a model file."""
    path = tmp_path_factory.mktemp("gambit") / "model.json"
    done = likeme("learn", "gambit", "-o", path)
    assert done.returncode == 0, done.stderr
    return path
