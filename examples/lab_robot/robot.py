"""The lab robot: an arm with two skills (``carry`` lifts an object and puts it down,
``shove`` slides it) over a rectangular table, seen by an overhead RGB-D camera; and a
person (the Demonstrator) who lifts or slides objects for it to watch.

No physics: an action's outcome is drawn from the robot's true probabilities
(:func:`true_probabilities`), and the object lands at a random point of the outcome's
region; the camera renders what is on the table (``camera.py``). It speaks its own domain
(``lab.toml`` beside this file) and offers the ground-truth hook ``state(name)``.

    likeme check-robot examples.lab_robot:make
    likeme explore --robot examples.lab_robot:make --trials 5 --log lab.jsonl
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from examples.lab_robot.camera import FLOOR_Z, SKIN_RGB, Prism, Renderer, overhead_camera
from likeme.base.errors import UnknownNameError
from likeme.perception import Camera, Frame
from likeme.robot import Outcome
from likeme.spec import DomainSpec, load_domain

__all__ = ["LabRobot", "make", "true_probabilities", "DOMAIN_FILE", "PUT_SUCCESS",
           "SHOVE_SUCCESS"]

#: The lab's domain file.
DOMAIN_FILE = Path(__file__).with_name("lab.toml")
#: P(a carried object lands where it was aimed), per kind: the box slips from the gripper.
PUT_SUCCESS = {"cup": 0.9, "box": 0.75}
#: P(a shove moves the object to the neighbouring quadrant it aims at), per kind: the cup
#: tips and stops short.
SHOVE_SUCCESS = {"cup": 0.55, "box": 0.85}
#: Of a failed carry: the share of drops that fall off the table (the rest land in place).
FALL_SHARE = 0.4
#: A shove across a diagonal reaches the target half as often as one to a neighbour, and
#: leaves the object in each of the two quadrants between with this share of the success.
DIAGONAL, BETWEEN = 0.5, 0.2
#: Two region centres [m] closer than this are neighbours (sides 0.6 and 0.4 m apart,
#: diagonals 0.72 m).
NEIGHBOUR_M = 0.65
_LIFT = 0.12       # [m] how high the person lifts an object
_STEPS = 8         # frames of a demonstration's movement
_ARM = 0.03        # [m] half-width of the person's forearm seen from above


def true_probabilities(spec: DomainSpec) -> np.ndarray:
    """(n_kinds, n_states, n_actions, n_states) P(final | kind, start, action) of the lab
    robot, from the skill and target of each action and the regions' centres."""
    dom = spec.domain
    probs = np.zeros(dom.shape)
    centre = {s: np.asarray(spec.regions[s].centre, float) for s in dom.states}
    for k, kind in enumerate(dom.kinds):
        for i, start in enumerate(dom.states):
            for a, action in enumerate(dom.actions):
                row = probs[k, i, a]
                act = spec.actions[action]
                target = act.target
                if target is None or not spec.regions[start].reachable:
                    row[i] = 1.0
                elif act.skill == "carry":
                    p = PUT_SUCCESS.get(kind, 0.8)
                    row[dom.index("state", target)] += p
                    outside = spec.outside_state
                    row[dom.index("state", outside) if outside else i] += (1 - p) * FALL_SHARE
                    row[i] += (1 - p) * (1 - FALL_SHARE)
                else:
                    p = SHOVE_SUCCESS.get(kind, 0.7)
                    gap = np.linalg.norm(centre[target] - centre[start])
                    if target == start:
                        row[i] = 1.0
                    elif gap < NEIGHBOUR_M:
                        row[dom.index("state", target)] = p
                        row[i] = 1 - p
                    else:
                        between = [s for s in dom.start_states if max(
                            np.linalg.norm(centre[s] - centre[start]),
                            np.linalg.norm(centre[s] - centre[target])) < NEIGHBOUR_M]
                        row[dom.index("state", target)] = DIAGONAL * p
                        for s in between:
                            row[dom.index("state", s)] = BETWEEN * p
                        row[i] = 1 - row.sum()
    return probs


def _bodies(spec: DomainSpec, kind: str, xy: np.ndarray, z: float) -> list[Prism]:
    """The kind's geoms (cylinders and boxes of the domain file) as prisms at ``xy``,
    standing on height ``z`` [m]."""
    info = spec.kinds[kind]
    red, green, blue = (int(round(255 * c)) for c in info.rgba[:3])
    rgb = (red, green, blue)
    prisms = []
    for g in info.geoms:
        cx, cy = float(xy[0]) + g.pos[0], float(xy[1]) + g.pos[1]
        if g.type == "cylinder":
            r, h = g.size[0], g.size[1]
            prisms.append(Prism((cx, cy), z + g.pos[2] - h, z + g.pos[2] + h, rgb, radius=r))
        else:
            hx, hy, hz = g.size[:3]
            prisms.append(Prism((cx, cy), z + g.pos[2] - hz, z + g.pos[2] + hz, rgb,
                                half=(hx, hy)))
    return prisms


class LabRobot:
    """The lab robot on ``domain`` (a DomainSpec or file; default ``lab.toml``) with
    ``probabilities`` ((n_kinds, n_states, n_actions, n_states); default
    :func:`true_probabilities`)."""

    def __init__(self, *, domain: DomainSpec | str | Path | None = None,
                 probabilities: np.ndarray | None = None) -> None:
        self._spec = domain if isinstance(domain, DomainSpec) else load_domain(
            DOMAIN_FILE if domain is None else domain)
        self.probabilities = (true_probabilities(self._spec) if probabilities is None
                              else np.asarray(probabilities, float))
        self._camera = overhead_camera(table_radius=self._spec.geometry.radius)
        self._renderer = Renderer(self._camera, self._spec.geometry.contains)
        self._objects: dict[str, list[Any]] = {}   # name -> [kind, state, xy]
        self._rng = self._streams(0)

    @staticmethod
    def _streams(seed: int | None) -> dict[str, np.random.Generator]:
        names = ("pose", "act", "camera")
        seeds = np.random.SeedSequence(seed).spawn(len(names))
        return {n: np.random.default_rng(s) for n, s in zip(names, seeds, strict=True)}

    @property
    def domain(self) -> DomainSpec:
        return self._spec

    @property
    def camera(self) -> Camera:
        return self._camera

    # ---- Robot ---------------------------------------------------------------------------
    def reset(self, objects: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        dom = self._spec.domain
        for name, (kind, state) in objects.items():
            dom.index("kind", kind, where=name)
            dom.index("state", state, where=name)
        self._rng = self._streams(seed)
        self._objects = {n: [k, s, self._point(s)] for n, (k, s) in objects.items()}

    def act(self, name: str, action: str) -> Outcome:
        start = time.perf_counter()
        kind, state, _ = self._object(name)
        dom = self._spec.domain
        a = dom.index("action", action, where="act")
        if not self._spec.regions[state].reachable:
            return Outcome(state, False, "ik_failed", 0.0, time.perf_counter() - start)
        row = self.probabilities[dom.index("kind", kind), dom.index("state", state), a]
        new = dom.states[int(self._rng["act"].choice(len(row), p=row))]
        target = self._spec.actions[action].target
        self._objects[name][1:] = [new, self._point(new)]
        failed = new != target and new == self._spec.outside_state
        return Outcome(new, not failed, "dropped" if failed else None, 2.5,
                       time.perf_counter() - start)

    def observe(self) -> Frame:
        return self._render(self._prisms())

    def observe_background(self) -> Frame:
        return self._render([])

    def state(self, name: str) -> str:
        """Ground truth: the state the object is in."""
        return str(self._object(name)[1])

    # ---- Demonstrator --------------------------------------------------------------------
    def demonstrate(self, name: str, *, motion: str, target: str) -> list[Frame]:
        """The person lifts (a lifted motion) or slides the object to a point of
        ``target``'s region, reaching in from the table's far side."""
        kind, _, xy = self._object(name)
        self._spec.domain.index("state", target, where="demonstrate")
        if motion not in self._spec.motions:
            raise UnknownNameError("motion", motion, list(self._spec.motions),
                                   where="demonstrate")
        lift = _LIFT if self._spec.motions[motion].lifted else 0.0
        goal = self._point(target)
        others = self._prisms(skip=name)
        frames = [self._render(others + self._at(kind, xy, 0.0)) for _ in range(2)]
        path = [(xy, 0.0)] * 2 + [(xy + (goal - xy) * t, lift) for t in
                                  np.linspace(0.0, 1.0, _STEPS)] + [(goal, 0.0)] * 2
        for p, z in path:
            frames.append(self._render(others + self._at(kind, p, z) + self._hand(p, z)))
        end = self._at(kind, goal, 0.0)
        frames += [self._render(others + end) for _ in range(2)]
        self._objects[name][1:] = [target, goal]
        return frames

    # ---- internals -----------------------------------------------------------------------
    def _object(self, name: str) -> list[Any]:
        if name not in self._objects:
            raise UnknownNameError("object", name, list(self._objects))
        return self._objects[name]

    def _point(self, state: str) -> np.ndarray:
        return np.asarray(self._spec.regions[state].sample(self._rng["pose"]), float)

    def _at(self, kind: str, xy: np.ndarray, lift: float) -> list[Prism]:
        on_table = bool(self._spec.geometry.contains(xy))
        return _bodies(self._spec, kind, xy, lift if on_table else FLOOR_Z)

    def _prisms(self, skip: str | None = None) -> list[Prism]:
        return [p for n, (kind, _, xy) in self._objects.items() if n != skip
                for p in self._at(kind, xy, 0.0)]

    def _hand(self, xy: np.ndarray, lift: float) -> list[Prism]:
        """The person's forearm, from beside the object to beyond the far edge (+x)."""
        x0 = float(xy[0]) + 0.07
        x1 = float(self._spec.geometry.bounds()[1]) + 0.5
        top = lift + 0.12
        return [Prism(((x0 + x1) / 2, float(xy[1])), top - 0.06, top, SKIN_RGB,
                      half=((x1 - x0) / 2, _ARM))]

    def _render(self, prisms: list[Prism]) -> Frame:
        return self._renderer.frame(prisms, rng=self._rng["camera"])


def make(domain: str | Path | None = None) -> LabRobot:
    """The factory ``--robot examples.lab_robot:make`` names."""
    return LabRobot(domain=domain)
