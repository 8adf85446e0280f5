"""The arms the simulator can stand on the table: one module per arm, one registry.

    arm = get_arm("panda")        # an Arm (likeme.world.arms.arm_spec), or
                                  # UnknownNameError listing the known arms
    ARM_NAMES                     # ("gambit", "panda", "jaco"); DEFAULT_ARM = "gambit"

``gambit`` is written for likeme; ``panda`` (Franka Emika Panda with its hand, from
gymnasium-robotics) and ``jaco`` (Kinova Jaco with its three-finger hand, from dm_control)
are loaded from those installed packages at run time (the ``arms`` extra). Your own arm:
an ``Arm`` named ``MODULE:NAME`` (e.g. ``mylab.arms:UR5E``), importable from the current
folder as ``--robot MODULE:FACTORY`` is.
"""

from __future__ import annotations

import importlib
import os
import sys
from typing import Any

from likeme.base.errors import DataError, UnknownNameError
from likeme.world.arms.arm_spec import Arm

__all__ = ["Arm", "get_arm", "with_arm", "ARM_NAMES", "DEFAULT_ARM"]

_MODULES = {"gambit": "likeme.world.arms.gambit", "panda": "likeme.world.arms.panda",
            "jaco": "likeme.world.arms.jaco"}
ARM_NAMES = tuple(_MODULES)
DEFAULT_ARM = "gambit"


def get_arm(name: str | None, *, where: str = "arm") -> Arm:
    """The declared arm called ``name`` (None: the default)."""
    name = DEFAULT_ARM if name is None else name
    if ":" in name:
        return _own(name, where=where)
    if name not in _MODULES:
        raise UnknownNameError("arm", name, (*ARM_NAMES, "MODULE:NAME"), where=where)
    arm: Arm = importlib.import_module(_MODULES[name]).ARM
    return arm


def _own(text: str, *, where: str) -> Arm:
    """The ``Arm`` called ``NAME`` in ``MODULE`` (``MODULE:NAME``)."""
    here = os.getcwd()
    if here not in sys.path and "" not in sys.path:
        sys.path.insert(0, here)  # as ``python -m`` would; spawned workers inherit it
    module, _, attr = text.partition(":")
    try:
        found = getattr(importlib.import_module(module), attr, None)
    except ImportError as exc:
        raise DataError(f"{where} {text}: cannot import {module!r} ({exc})") from None
    if not isinstance(found, Arm):
        got = "nothing" if found is None else type(found).__name__
        raise DataError(f"{where} {text}: module {module!r} has no Arm {attr!r} (found {got})")
    return found


def with_arm(spec: Any, arm: str | None, *, where: str = "--arm") -> Any:
    """DomainSpec ``spec`` with the simulator's arm ``arm`` (None: unchanged; the default
    arm: none said, so a run on it is the same run as one without the choice)."""
    if arm is None:
        return spec
    get_arm(arm, where=where)
    return spec.with_arm(None if arm == DEFAULT_ARM else arm)
