"""What any robot, simulated or real, must offer likeme.

``likeme.world.Tabletop`` is one implementation (a MuJoCo simulation). To run the
loops on your own arm and camera, write a class with these methods; nothing needs
to inherit from anything (the protocols are structural). Object states and actions
are the names of your ``likeme.core.Domain``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal, Protocol, runtime_checkable

from likeme.perception.frames import Camera, Frame

__all__ = ["Outcome", "Robot", "Demonstrator", "REASONS"]

#: Why an action did not complete. ``None`` on an Outcome means it completed.
REASONS = ("ik_failed", "not_lifted", "dropped", "timeout", "unstable")


@dataclass(frozen=True)
class Outcome:
    """The result of one action on one object.

    final_state: the object's state afterwards, as the robot's ground truth knows it
        (the simulator's true pose; on a real robot, your best measurement).
    completed: whether the motion ran to its end.
    reason: ``None`` if completed, else one of ``REASONS``.
    sim_seconds: simulated time the action took [s] (real robots: wall time).
    wall_seconds: wall-clock time the action took [s].
    """

    final_state: str
    completed: bool
    reason: Literal["ik_failed", "not_lifted", "dropped", "timeout", "unstable"] | None
    sim_seconds: float
    wall_seconds: float


@runtime_checkable
class Robot(Protocol):
    """An arm that acts on objects on a table, and a camera that looks at them."""

    @property
    def camera(self) -> Camera:
        """The calibrated RGB-D camera (intrinsics and its pose in the table frame)."""
        ...

    def reset(self, objects: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        """Put the named objects on the scene: name -> (kind, state). Seeded randomness
        (poses within the state's region, materials) comes from ``seed`` only."""
        ...

    def act(self, name: str, action: str) -> Outcome:
        """Perform ``action`` on object ``name`` and report what happened."""
        ...

    def observe(self) -> Frame:
        """The current RGB-D frame."""
        ...

    def observe_background(self) -> Frame:
        """An RGB-D frame of the empty table, as recorded when the system starts."""
        ...


@runtime_checkable
class Demonstrator(Protocol):
    """A human (or a stand-in) that shows the robot what to do, and helps when asked."""

    def demonstrate(self, name: str, *, motion: Literal["place", "push"],
                    target: str) -> list[Frame]:
        """Move object ``name`` to state ``target`` by lifting it (``place``) or sliding it
        (``push``); return the camera frames seen meanwhile, hand included."""
        ...
