"""What the simulated human looks like and how it moves its hand: ``Person`` (grasp and push
style, the table side the arm enters from, skin tone, sleeve), ``random_person(rng)``, the
hand's geoms (``hand_mjcf``) and their layout and colours per style (``dress``).

The hand is a mocap body of non-colliding geoms: a palm, a thumb and fingers, a wrist and
a long forearm. Hand frame: the origin is the palm's contact point, +x the heading (into
the object), z up. The forearm runs back from the wrist, rising at ``_FOREARM_RISE``, and
is long enough that in the image the skin always crosses the table's edge, as a person's
arm reaching in does (perception removes skin blobs that touch the edge).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from likeme.base.errors import UnknownNameError
from likeme.world import layout

__all__ = ["Person", "random_person", "dress", "hand_mjcf", "GRASPS", "PUSHES", "SKIN_RGBA",
           "SKIN_DARK", "SKIN_LIGHT"]

SKIN_RGBA = (0.74, 0.42, 0.30, 1.0)  # rendered: OpenCV hue 8-10, S > 100, V > 60: skin by default
GRASPS = ("side", "top", "pinch")
PUSHES = ("flat", "fingertips")
_FOREARM_LENGTH = 1.45  # [m] wrist to elbow-and-beyond: long, so it always leaves the table
_FOREARM_RISE = np.radians(20.0)
_WRIST = 0.12           # [m] bare skin from the wrist before a sleeve starts
# A realistic range of skin tones (rendered RGB in [0, 1]), dark to light: all inside the
# default skin band (OpenCV hue 5-15, S > 80, V > 90 under the scene's lights).
SKIN_DARK = (0.45, 0.25, 0.16)
SKIN_LIGHT = (0.86, 0.60, 0.48)


# The hand's geoms in the hand frame, per grasp style: name -> (type, size, fromto or pos).
# "side" is the hand of a side grasp and of every push (palm facing +x, the fingers at +y);
# "top" lays the palm flat over the object (the origin is the object's top centre) with
# the fingers hanging at its far side; the forearm always runs back (-x) rising.
def _layout(style: str) -> dict[str, tuple[str, tuple[float, ...], tuple[float, ...]]]:
    c, s = np.cos(_FOREARM_RISE), np.sin(_FOREARM_RISE)
    if style == "top":
        wrist = (-0.05, 0.0, 0.025)
        geoms = {"palm": ("box", (0.045, 0.042, 0.012), (0.0, 0.0, 0.014)),
                 "thumb": ("capsule", (0.011,), (-0.01, -0.045, 0.012, 0.02, -0.05, -0.01)),
                 "fingers": ("box", (0.012, 0.035, 0.022), (0.05, 0.0, -0.004))}
    else:
        wrist = (-0.04, 0.0, 0.0)
        geoms = {"palm": ("box", (0.014, 0.045, 0.03), (-0.014, 0.0, 0.0)),
                 "thumb": ("capsule", (0.011,), (-0.024, -0.03, 0.02, -0.006, -0.052, 0.002)),
                 "fingers": ("box", (0.013, 0.012, 0.022), (-0.013, 0.05, 0.004))}
    elbow = (wrist[0] - _WRIST * c, 0.0, wrist[2] + _WRIST * s)
    end = (wrist[0] - _FOREARM_LENGTH * c, 0.0, wrist[2] + _FOREARM_LENGTH * s)
    geoms["wrist"] = ("capsule", (0.034,), (*wrist, *elbow))
    geoms["forearm"] = ("capsule", (0.036,), (*elbow, *end))
    return geoms


def hand_mjcf() -> str:
    """The mocap body ``layout.HAND_BODY`` (for ``<worldbody>``), parked at HAND_PARK."""
    rgba = " ".join(f"{c:g}" for c in SKIN_RGBA)
    common = f'group="{layout.GROUP_HAND}" contype="0" conaffinity="0" rgba="{rgba}" mass="0.01"'
    park = " ".join(f"{v:g}" for v in layout.HAND_PARK)
    name = layout.HAND_BODY
    lines = [f'<body name="{name}" mocap="true" pos="{park}">']
    for part, (kind, size, where) in _layout("side").items():
        size_s = " ".join(f"{v:g}" for v in size)
        place = ("fromto" if len(where) == 6 else "pos") + '="' + \
            " ".join(f"{v:.4f}" for v in where) + '"'
        lines.append(f'  <geom name="{name}_{part}" type="{kind}" size="{size_s}" {place} '
                     f'{common}/>')
    return "\n".join([*lines, "</body>"])


@dataclass(frozen=True)
class Person:
    """How the simulated person demonstrates: ``grasp`` (GRASPS: "side" from beside,
    "top" with the palm over the object, "pinch" with the fingertips at its top),
    ``push`` (PUSHES: "flat" the flat hand behind it, "fingertips" low and narrow),
    ``side``: polar angle [rad] of the table side the arm enters from (a place comes from
    there; a push from behind the object, whatever the side), ``skin`` RGB in [0, 1], and
    ``sleeve`` RGB (None: a bare forearm)."""

    grasp: str = "side"
    push: str = "flat"
    side: float = 0.0
    skin: tuple[float, float, float] = SKIN_RGBA[:3]
    sleeve: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if self.grasp not in GRASPS:
            raise UnknownNameError("grasp style", self.grasp, GRASPS, where="Person")
        if self.push not in PUSHES:
            raise UnknownNameError("push style", self.push, PUSHES, where="Person")


def random_person(rng: np.random.Generator) -> Person:
    """A person drawn from ``rng``: grasp, push style, side, skin tone and sleeve."""
    tone = rng.uniform()
    sr, sg, sb = (float(a + (b - a) * tone) for a, b in zip(SKIN_DARK, SKIN_LIGHT, strict=True))
    skin = (sr, sg, sb)
    sleeve: tuple[float, float, float] | None = None
    if rng.uniform() >= 0.4:
        r, g, b = (float(v) for v in rng.uniform(0, 1, 3))
        sleeve = (r, g, b)
    return Person(grasp=GRASPS[rng.integers(len(GRASPS))],
                  push=PUSHES[rng.integers(len(PUSHES))],
                  side=float(rng.uniform(-np.pi, np.pi)), skin=skin, sleeve=sleeve)


def dress(model: mujoco.MjModel, person: Person, *, style: str) -> None:
    """Lay the hand's geoms out for ``style`` ("side" or "top") and colour them."""
    name = layout.HAND_BODY
    for part, (_kind, size, where) in _layout(style).items():
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{name}_{part}")
        if g < 0:
            continue
        if len(where) == 6:
            a, b = np.asarray(where[:3]), np.asarray(where[3:])
            axis = b - a
            model.geom_pos[g] = 0.5 * (a + b)
            quat = np.zeros(4)
            mujoco.mju_quatZ2Vec(quat, axis / np.linalg.norm(axis))
            model.geom_quat[g] = quat
            model.geom_size[g, :2] = (size[0], 0.5 * np.linalg.norm(axis))
        else:
            model.geom_pos[g] = where
            model.geom_quat[g] = (1.0, 0.0, 0.0, 0.0)
            model.geom_size[g] = size
        rgb = person.sleeve if part == "forearm" and person.sleeve is not None else person.skin
        model.geom_rgba[g] = (*rgb, 1.0)


