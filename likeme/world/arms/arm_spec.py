"""Arm: what the simulator and the skills need to know about one arm, declared as data.

Every arm follows one convention, so the skills never ask which arm they drive:

- ``joints``: the arm's joints, base rotation first (the IK's ``q``, (n,) [rad]);
- ``grip_site``: a site between the fingertips whose frame is the world's when the hand
  points straight down: a top-down grasp with yaw ``psi`` is ``Rz(psi)``, and the hand
  closes along the site's x axis;
- ``fingers``: the finger actuators; ``finger_closed`` / ``finger_open`` their targets
  (position actuators) for a closed and a fully open hand (opening ``max_opening`` [m]);
- ``home`` / ``ready``: the posture after every action and the IK's seed posture [rad];
- ``observe``: the posture the arm holds while the camera looks, out of the table's view
  (None: ``home``). A lab's arm moves there to take a picture; the simulator draws it
  there in every frame and leaves the physics where it is (only the fingers touch the
  world, and the move is through the free space behind the table, so it would disturb
  nothing) [rad];
- ``base``: the base's rotation axis on the table frame (x, y) [m]; ``reach``: how far
  from that axis [m] a top-down grasp can be aimed at table height (beyond it the arm
  says "unreachable", the skills answer ``ik_failed``);
- ``push_front`` / ``push_side``: how far the closed hand's pushing face is ahead of the
  grip site [m], pushing with the fingers' face and turned parallel to the boundary.

An arm is either built inline as MJCF text (``mjcf(arm)``: body tree, actuators, contact
excludes) or as a ``mujoco.MjSpec`` (``spec``: a model with the arm alone, base at the
origin; it is attached at ``base`` under ``prefix``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["Arm", "InlineMjcf"]

#: (bodies for <worldbody>, rows for <actuator>, rows for <contact>) of an inline arm.
InlineMjcf = tuple[str, str, str]


@dataclass(frozen=True)
class Arm:
    """One arm, declared (see the module docstring for the convention)."""

    name: str
    joints: tuple[str, ...]
    fingers: tuple[str, ...]
    grip_site: str
    home: tuple[float, ...]
    ready: tuple[float, ...]
    base: tuple[float, float]
    reach: float
    max_opening: float
    finger_closed: tuple[float, ...]
    finger_open: tuple[float, ...]
    push_front: float
    push_side: float
    source: str
    licence: str
    base_z: float = 0.0
    base_sign: float = 1.0
    prefix: str = ""
    observe: tuple[float, ...] | None = None
    mjcf: Callable[[Arm], InlineMjcf] | None = None
    spec: Callable[[], mujoco.MjSpec] | None = None

    def __post_init__(self) -> None:
        if (self.mjcf is None) == (self.spec is None):
            raise ValueError(f"arm {self.name!r}: give exactly one of mjcf= and spec=")
        n = len(self.joints)
        if len(self.home) != n or len(self.ready) != n:
            raise ValueError(f"arm {self.name!r}: home and ready need {n} joint angles")
        if self.observe is not None and len(self.observe) != n:
            raise ValueError(f"arm {self.name!r}: observe needs {n} joint angles (or None)")
        if not len(self.finger_closed) == len(self.finger_open) == len(self.fingers):
            raise ValueError(f"arm {self.name!r}: one closed and one open target per finger")

    @property
    def home_q(self) -> np.ndarray:
        """The home posture, (n,) [rad]."""
        return np.array(self.home, dtype=float)

    @property
    def observe_q(self) -> np.ndarray:
        """The posture the camera sees the arm in, (n,) [rad] (``home`` unless declared)."""
        return np.array(self.home if self.observe is None else self.observe, dtype=float)

    def finger_targets(self, width: float) -> np.ndarray:
        """Finger actuator targets for an opening ``width`` [m] (0 = closed)."""
        closed = np.asarray(self.finger_closed, dtype=float)
        share = np.clip(width / self.max_opening, 0.0, 1.0)
        return closed + (np.asarray(self.finger_open, dtype=float) - closed) * share

    def reachable(self, point) -> bool:
        """Whether a top-down grasp can be aimed at table point ``point`` (2,) [m]."""
        return bool(np.hypot(point[0] - self.base[0], point[1] - self.base[1]) <= self.reach)

    def seed(self, point) -> np.ndarray:
        """The IK's seed posture for a grip at ``point`` [m]: ``ready`` turned to face it."""
        q = np.array(self.ready, dtype=float)
        q[0] = self.base_sign * np.arctan2(point[1] - self.base[1], point[0] - self.base[0])
        return q

    def attach(self, scene: mujoco.MjSpec) -> None:
        """Attach a ``spec`` arm to the scene at its base."""
        if self.spec is None:
            raise ValueError(f"arm {self.name!r} is inline MJCF; nothing to attach")
        frame = scene.worldbody.add_frame(pos=[*self.base, self.base_z])
        frame.attach_body(self.spec().worldbody.first_body(), self.prefix, "")

    def alone(self) -> mujoco.MjModel:
        """The arm alone at its base (the IK's kinematic copy)."""
        if self.mjcf is not None:
            xml = ('<mujoco><compiler angle="radian"/><worldbody>'
                   f"{self.mjcf(self)[0]}</worldbody></mujoco>")
            return mujoco.MjModel.from_xml_string(xml)
        scene = mujoco.MjSpec()
        self.attach(scene)
        return scene.compile()
