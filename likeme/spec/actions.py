"""Actions and demonstration motions: what the robot can do, how the human moves things.

An action is a *skill* of the robot (whatever the robot calls them -- the robot says
which it has) aimed at a *target* state, with skill parameters (a flat mapping of numbers,
booleans and strings that the robot's skill validates). A demonstration motion is how
the human moved an object -- ``lifted`` (carried through the air) or slid along the table
-- and the skill the trajectory baseline repeats it with.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

__all__ = ["ActionSpec", "MotionSpec"]


@dataclass(frozen=True)
class ActionSpec:
    """skill: the robot's skill (None in a names-only domain); target: a state (or None);
    params: skill parameters; ranges: for a parameterised action (``likeme.continuous``),
    each continuous parameter's ``(low, high)`` range that exploration samples from (empty:
    a discrete action)."""

    skill: str | None
    target: str | None
    params: Mapping[str, Any] = field(default_factory=dict)
    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", MappingProxyType(dict(self.params)))
        object.__setattr__(self, "ranges", MappingProxyType(dict(self.ranges)))

    def __hash__(self) -> int:
        return hash((self.skill, self.target, tuple(sorted(self.params.items())),
                     tuple(sorted(self.ranges.items()))))

    def param(self, key: str, default: Any) -> Any:
        return self.params.get(key, default)

    def to_dict(self) -> dict:
        d: dict[str, Any] = {}
        if self.skill is not None:
            d["skill"] = self.skill
        if self.target is not None:
            d["target"] = self.target
        if self.params:
            d["params"] = dict(self.params)
        if self.ranges:
            d["ranges"] = {k: list(r) for k, r in self.ranges.items()}
        return d


@dataclass(frozen=True)
class MotionSpec:
    """lifted: the human carries the object (else slides it); skill: the robot's skill the
    trajectory baseline repeats the motion with (None: no skill mimics it)."""

    lifted: bool
    skill: str | None = None

    def to_dict(self) -> dict:
        d: dict[str, Any] = {"lifted": self.lifted}
        if self.skill is not None:
            d["skill"] = self.skill
        return d
