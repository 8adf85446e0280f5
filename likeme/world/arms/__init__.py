"""The arms the simulator can stand on the table: one module per arm, one registry.

    arm = get_arm("panda")        # an Arm (likeme.world.arms.arm_spec), or
                                  # UnknownNameError listing the known arms
    ARM_NAMES                     # ("gambit", "panda", "jaco"); DEFAULT_ARM = "gambit"

``gambit`` is written for likeme; ``panda`` (Franka Emika Panda with its hand, from
gymnasium-robotics) and ``jaco`` (Kinova Jaco with its three-finger hand, from dm_control)
are loaded from those installed packages at run time (the ``arms`` extra).
"""

from __future__ import annotations

import importlib
from typing import Any

from likeme.core.errors import UnknownNameError
from likeme.world.arms.arm_spec import Arm

__all__ = ["Arm", "get_arm", "with_arm", "ARM_NAMES", "DEFAULT_ARM"]

_MODULES = {"gambit": "likeme.world.arms.gambit", "panda": "likeme.world.arms.panda",
            "jaco": "likeme.world.arms.jaco"}
ARM_NAMES = tuple(_MODULES)
DEFAULT_ARM = "gambit"


def get_arm(name: str | None, *, where: str = "arm") -> Arm:
    """The declared arm called ``name`` (None: the default)."""
    name = DEFAULT_ARM if name is None else name
    if name not in _MODULES:
        raise UnknownNameError("arm", name, ARM_NAMES, where=where)
    arm: Arm = importlib.import_module(_MODULES[name]).ARM
    return arm


def with_arm(spec: Any, arm: str | None, *, where: str = "--arm") -> Any:
    """DomainSpec ``spec`` with the simulator's arm ``arm`` (None: unchanged; the default
    arm: none said, so a run on it is the same run as one without the choice)."""
    if arm is None:
        return spec
    get_arm(arm, where=where)
    return spec.with_arm(None if arm == DEFAULT_ARM else arm)
