"""Shared logs for the continuous tests: the ScriptedRobot explored with positions."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from likeme.continuous import learn_continuous
from likeme.loops.param_trials import explore_continuous
from likeme.spec import load_domain
from likeme.testing import ScriptedRobot


def continuous_spec():
    """The shipped domain with parameterised actions."""
    path = resources.files("likeme").joinpath("data/domains/continuous.toml")
    return load_domain(Path(str(path)))


@pytest.fixture(scope="session")
def spec():
    return continuous_spec()


@pytest.fixture(scope="session")
def small_log(tmp_path_factory, spec) -> Path:
    """12 trials per (kind, start state, parameterised action): 144 trials."""
    log = tmp_path_factory.mktemp("cont") / "explore.jsonl"
    explore_continuous(ScriptedRobot(domain=spec), log=log, trials=12, seed=3)
    return log


@pytest.fixture(scope="session")
def small_model(small_log, spec):
    return learn_continuous(small_log, spec)
