"""The parameters of a parameterised action (``[actions.NAME] ranges``), checked."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from likeme.base.errors import DataError, UnknownNameError
from likeme.spec.actions import ActionSpec

__all__ = ["check_params", "with_params"]


def check_params(where: str, action: str, ranges: Mapping[str, tuple[float, float]],
                 params: Any) -> tuple[float, ...]:
    """The parameters as a tuple in ``ranges``' order: exactly its keys, each a finite
    number inside its ``(low, high)``. DataError naming ``where``, the key and the value."""
    if not isinstance(params, dict) or set(params) != set(ranges):
        shown = json.dumps(params, default=str)[:60]
        raise DataError(f"{where}: params = {shown} must give exactly "
                        f"{', '.join(ranges)} for {action}")
    out = []
    for p, (lo, hi) in ranges.items():
        x = params[p]
        if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
            raise DataError(f"{where}: params.{p} = {x!r} is not a finite number")
        if not lo <= x <= hi:
            raise DataError(f"{where}: params.{p} = {x!r} is outside {action}'s range "
                            f"[{lo:g}, {hi:g}]")
        out.append(float(x))
    return tuple(out)


def with_params(actions: Mapping[str, ActionSpec], action: str, params: Any, *,
                where: str) -> ActionSpec:
    """The parameterised ``action`` of ``actions`` as an ActionSpec without a target whose
    params carry ``params`` (checked: UnknownNameError for an action without ranges,
    DataError for a bad parameter)."""
    valid = [a for a, s in actions.items() if s.ranges]
    if action not in valid:
        raise UnknownNameError("parameterised action", action, valid, where=where)
    spec = actions[action]
    check_params(where, action, spec.ranges, dict(params) if isinstance(params, Mapping)
                 else params)
    return ActionSpec(skill=spec.skill, target=None, params={**spec.params, **params})
