"""The ScriptedRobot's parameterised skills: where an object ends, without physics.

Two skills, by the parameters they read (the robot's own vocabulary, as the simulator's
skills are its): ``place`` at ``(x, y)`` and ``push`` along ``heading`` [rad] for
``distance`` [m]. Every kind (by its index in the domain, so no kind name is special)
has its own hand: how precisely it places, how likely it drops, how far a push slides
and how likely the object tips over. Random draws come from the generator given.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from likeme.robot.protocol import Failure

__all__ = ["SKILL_PARAMS", "move", "PLACE_SD", "DROP_BASE", "DROP_PER_M", "SLIP", "HEADING_SD",
           "TIP"]

#: The parameters each parameterised skill reads.
SKILL_PARAMS = {"place": ("x", "y"), "push": ("heading", "distance")}
#: Placement scatter per kind index [m]: a firm grip, a rounder fruit, a floppy toy.
PLACE_SD = (0.004, 0.008, 0.015)
#: Chance of dropping at zero reach, per kind index [probability].
DROP_BASE = (0.02, 0.05, 0.10)
#: Extra chance of dropping per metre carried [1/m].
DROP_PER_M = 0.15
#: A dropped object lands on the carry line at a uniform fraction, scattered this much [m].
DROP_SD = 0.03
#: How far a push slides, as a share of the commanded distance, per kind index.
SLIP = (1.0, 0.85, 0.7)
#: Relative scatter of the slide [share of distance].
SLIP_SD = 0.05
#: Heading scatter per kind index [rad].
HEADING_SD = (0.03, 0.06, 0.10)
#: Chance of tipping over during a push, per kind index [probability].
TIP = (0.0, 0.03, 0.08)
#: A tipped object stops this share of the way, scattered by TIP_SD [m].
TIP_SHARE, TIP_SD = 0.5, 0.02


def move(*, skill: str, start: np.ndarray, params: Mapping[str, float], kind: int,
         rng: np.random.Generator) -> tuple[np.ndarray, bool, Failure | None]:
    """(end position (2,) [m], completed, reason) of ``skill`` on an object of kind index
    ``kind`` at ``start`` (2,) [m]."""
    k = kind % len(PLACE_SD)
    start = np.asarray(start, dtype=float)
    a, b = (float(params[p]) for p in SKILL_PARAMS[skill])
    return _SKILLS[skill](start, a, b, k, rng)


def _place(start: np.ndarray, x: float, y: float, k: int,
           rng: np.random.Generator) -> tuple[np.ndarray, bool, Failure | None]:
    target = np.array([x, y])
    reach = float(np.hypot(*(target - start)))
    u = rng.random(4)
    if u[0] < DROP_BASE[k] + DROP_PER_M * reach:
        end = start + u[1] * (target - start) + rng.normal(0.0, DROP_SD, 2)
        return end, False, "dropped"
    return target + rng.normal(0.0, PLACE_SD[k], 2), True, None


def _push(start: np.ndarray, heading: float, distance: float, k: int,
          rng: np.random.Generator) -> tuple[np.ndarray, bool, Failure | None]:
    h = heading + rng.normal(0.0, HEADING_SD[k])
    d = distance * SLIP[k] * (1.0 + rng.normal(0.0, SLIP_SD))
    tipped = rng.random() < TIP[k]
    if tipped:
        d *= TIP_SHARE
    end = start + d * np.array([np.cos(h), np.sin(h)])
    if tipped:
        return end + rng.normal(0.0, TIP_SD, 2), False, "fell_over"
    return end, True, None


_SKILLS = {"place": _place, "push": _push}
