"""Tasks for the executor tests: module-level, so that local worker processes import them
and Ray workers get them by value (the tests register this module with cloudpickle)."""

from __future__ import annotations

import os
import time
from typing import Any

from likeme.base.errors import DataError
from likeme.loops.trial import TrialSpec

__all__ = ["JOBS", "die_at", "fail_at", "record_start"]

#: Trial-shaped jobs: (TrialSpec, seed), as explore hands them to an executor.
JOBS = [(TrialSpec("pear", "left", "push_right", t), 1000 + t) for t in range(12)]
DOOMED = 5  # the trial that kills its worker or fails


def die_at(robot: Any, spec: TrialSpec, seed: int) -> int:
    """Kill the worker process on trial DOOMED (as a segfault or the OOM killer would)."""
    if spec.trial == DOOMED:
        os._exit(1)
    time.sleep(0.02)
    return seed


def fail_at(robot: Any, spec: TrialSpec, seed: int) -> int:
    """Raise a likeme error on trial DOOMED."""
    if spec.trial == DOOMED:
        raise DataError(f"trial {spec.trial} is bad on purpose")
    return seed


def record_start(robot: Any, path: str, index: int, seconds: float) -> int:
    """Note that job ``index`` started (one line in ``path``), then work ``seconds``."""
    with open(path, "a") as f:
        f.write(f"{index}\n")
    time.sleep(seconds)
    return index
