"""ScriptedRobot: a robot without physics, for tests and for trying the loops.

Its "arm" moves an object by a transition table ``P(X_f | X_i, A)`` per kind (by default
the Gambit robot's own counts, the built-in dataset ``gambit``, when the domain is the
paper's; else every action reaches its target state) and puts it at a point of the new
state's region; its "camera" renders the scene with the procedural ray-caster
(``likeme.perception.synthetic``), so what the loops see goes through the real
perception. It is also a Demonstrator (a scripted human who lifts or slides the object
to a point of the target region, a forearm in view) and offers the ground-truth hook.

    from likeme.testing import ScriptedRobot
    robot = ScriptedRobot()                      # the paper's domain, Gambit's counts
    dom = robot.domain.domain
    robot.reset({"object": (dom.kinds[0], dom.start_states[0])}, seed=0)
    robot.act("object", dom.actions[0]).final_state
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from likeme.base.errors import DataError, UnknownNameError
from likeme.core import dataset_text, read_counts
from likeme.perception.frames import Camera, Frame, look_at
from likeme.perception.synthetic import Ellipsoid, demonstration, render
from likeme.robot import Outcome
from likeme.robot.scripted_motion import move
from likeme.spec import DomainSpec, load_domain
from likeme.spec.params import with_params

__all__ = ["ScriptedRobot", "DEFAULT_COUNTS", "OBJECT_AXES"]

#: The transition table used on the paper's domain when none is given.
DEFAULT_COUNTS = "gambit"
#: Semi-axes (a, b, c) [m] of every object's ellipsoid: a pear-sized body.
OBJECT_AXES = (0.05, 0.035, 0.035)
#: Object colours by kind index (RGB): saturated, never skin (perception removes skin).
_COLOURS = ((70, 170, 60), (230, 210, 40), (60, 90, 200), (150, 60, 170), (40, 170, 170),
            (200, 60, 60))
_FLOOR_Z = -0.75      # [m] the floor below the table plane, as the ray-caster draws it
_NOISE_MM = 2.0       # [mm] depth noise, a Kinect's order of magnitude at 1.5 m
_LIFT = 0.1           # [m] how high the scripted human lifts an object
#: Centres closer than this would make two objects overlap (twice the long semi-axis) [m].
_SPACING = 2 * OBJECT_AXES[0]
#: Draws of a point before accepting one that overlaps (a crowded region) [count].
_PLACE_TRIES = 20
_IMAGE = (160, 120)   # [px] frames large enough for perception, small enough to be quick
_FOCAL = 131.25       # [px] a Kinect's 525 px focal length at a quarter of its resolution


def _spec(domain: DomainSpec | str | Path | None) -> DomainSpec:
    return domain if isinstance(domain, DomainSpec) else load_domain(domain)


def _table(spec: DomainSpec, counts: np.ndarray | str | None) -> np.ndarray:
    """(K, S, A, S) transition probabilities; a row never tried leaves the object put."""
    dom = spec.domain
    if counts is None and spec.source == "paper":
        counts = DEFAULT_COUNTS
    if counts is None:
        table = np.zeros(dom.shape)
        for a, action in enumerate(dom.actions):
            target = spec.actions[action].target
            if target is None:   # a parameterised action (act_with): act leaves it put
                table[:, :, a] = np.eye(len(dom.states))
            else:
                table[:, :, a, dom.index("state", target)] = 1.0
        return table
    if isinstance(counts, str):
        counts = read_counts(counts, dom, text=dataset_text(counts))
    counts = np.asarray(counts, dtype=float)
    if counts.shape != dom.shape or (counts < 0).any() or not np.isfinite(counts).all():
        raise DataError(f"ScriptedRobot: counts must be non-negative, of shape "
                        f"(n_kinds, n_states, n_actions, n_states) = {dom.shape}")
    total = counts.sum(axis=-1, keepdims=True)
    stay = np.broadcast_to(np.eye(len(dom.states))[None, :, None, :], dom.shape)
    return np.where(total > 0, counts / np.where(total > 0, total, 1.0), stay)


class ScriptedRobot:
    """A robot on ``domain`` (a DomainSpec, a domain file, or None: the paper's) whose
    actions follow ``counts`` ((n_kinds, n_states, n_actions, n_states) trial counts, or a
    built-in dataset name; default above). ``camera``: default a 320x240 camera 1.5 m
    above the table, tilted, looking at its centre."""

    def __init__(self, *, domain: DomainSpec | str | Path | None = None,
                 counts: np.ndarray | str | None = None, camera: Camera | None = None) -> None:
        self._spec = _spec(domain)
        self.probs = _table(self._spec, counts)
        self._camera = camera or look_at((-0.5, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0),
                                         width=_IMAGE[0], height=_IMAGE[1], fx=_FOCAL,
                                         fy=_FOCAL, table_radius=self._spec.geometry.radius)
        self._objects: dict[str, list[Any]] = {}   # name -> [kind, state, (x, y)]
        self._rngs = self._streams(0)

    @staticmethod
    def _streams(seed: int | None) -> dict[str, np.random.Generator]:
        names = ("pose", "act", "render")
        seeds = np.random.SeedSequence(seed).spawn(len(names))
        return {n: np.random.default_rng(s) for n, s in zip(names, seeds, strict=True)}

    @property
    def domain(self) -> DomainSpec:
        """The domain the robot speaks."""
        return self._spec

    @property
    def camera(self) -> Camera:
        return self._camera

    # ---- Robot -------------------------------------------------------------------------
    def reset(self, objects: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        """Put the named objects at seeded points of their states' regions."""
        dom = self._spec.domain
        for name, (kind, state) in objects.items():
            dom.index("kind", kind, where=name)
            dom.index("state", state, where=name)
        self._rngs = self._streams(seed)
        self._objects = {}
        for name, (kind, state) in objects.items():
            self._objects[name] = [kind, state, self._point(state)]

    def act(self, name: str, action: str) -> Outcome:
        """Sample the object's next state from the table; it lands in that region."""
        start = time.perf_counter()
        kind, state, _ = self._object(name, "act")
        dom = self._spec.domain
        a = dom.index("action", action, where="act")
        if not self._spec.regions[state].reachable:
            return Outcome(state, False, "ik_failed", 0.0, time.perf_counter() - start)
        row = self.probs[dom.index("kind", kind), dom.index("state", state), a]
        new = dom.states[int(self._rngs["act"].choice(len(row), p=row))]
        self._objects[name][1:] = [new, self._point(new, moving=name)]
        return Outcome(new, True, None, 0.0, time.perf_counter() - start)

    def observe(self) -> Frame:
        return render(self._camera, self._shapes(), floor_z=_FLOOR_Z, rng=self._rngs["render"],
                      noise_mm=_NOISE_MM)

    def observe_background(self) -> Frame:
        return render(self._camera, (), floor_z=_FLOOR_Z, rng=self._rngs["render"],
                      noise_mm=_NOISE_MM)

    def state(self, name: str) -> str:
        """Ground truth: the state the object is in."""
        return self._object(name, "state")[1]

    def position(self, name: str) -> tuple[float, float]:
        """Ground truth: the object's (x, y) in the table frame [m]."""
        xy = self._object(name, "position")[2]
        return float(xy[0]), float(xy[1])

    def act_with(self, name: str, action: str, params: Mapping[str, float]) -> Outcome:
        """A parameterised action (its skill in ``scripted_motion.SKILL_PARAMS``): the
        object ends where that skill's hand for its kind puts it."""
        start = time.perf_counter()
        kind, state, xy = self._object(name, "act_with")
        spec = with_params(self._spec.actions, action, params, where="act_with")
        if not self._spec.regions[state].reachable:
            return Outcome(state, False, "ik_failed", 0.0, time.perf_counter() - start)
        end, completed, reason = move(skill=str(spec.skill), start=xy, params=params,
                                      kind=self._spec.domain.kinds.index(kind),
                                      rng=self._rngs["act"])
        new = self._spec.state_of(end)
        self._objects[name][1:] = [new, end]
        return Outcome(new, completed, reason, 0.0, time.perf_counter() - start)

    # ---- Demonstrator ------------------------------------------------------------------
    def demonstrate(self, name: str, *, motion: str, target: str) -> list[Frame]:
        """A scripted human lifts (a motion that lifts) or slides the object to a point of
        ``target``'s region; the frames show the forearm reaching in."""
        self._object(name, "demonstrate")
        self._spec.domain.index("state", target, where="demonstrate")
        motions = self._spec.motions
        if motion not in motions:
            raise UnknownNameError("motion", motion, list(motions), where="demonstrate")
        names = list(self._objects)
        goal = self._point(target, moving=name)
        frames = demonstration(self._camera, self._shapes(), mover=names.index(name),
                               target=(float(goal[0]), float(goal[1])),
                               lifted=motions[motion].lifted,
                               rng=self._rngs["render"], lift=_LIFT, floor_z=_FLOOR_Z,
                               noise_mm=_NOISE_MM)
        self._objects[name][1:] = [target, goal]
        return frames

    def demonstrate_at(self, name: str, *, motion: str, point: tuple[float, float]
                       ) -> list[Frame]:
        """The scripted human moves the object to ``point`` (x, y) [m] on the table by
        ``motion``: a demonstration whose goal is a place."""
        self._object(name, "demonstrate_at")
        motions = self._spec.motions
        if motion not in motions:
            raise UnknownNameError("motion", motion, list(motions), where="demonstrate_at")
        goal = np.asarray(point, dtype=float)
        frames = demonstration(self._camera, self._shapes(),
                               mover=list(self._objects).index(name),
                               target=(float(goal[0]), float(goal[1])),
                               lifted=motions[motion].lifted,
                               rng=self._rngs["render"], lift=_LIFT, floor_z=_FLOOR_Z,
                               noise_mm=_NOISE_MM)
        self._objects[name][1:] = [self._spec.state_of(goal), goal]
        return frames

    # ---- internals ---------------------------------------------------------------------
    def _object(self, name: str, where: str) -> list[Any]:
        if name not in self._objects:
            raise UnknownNameError("object", name, list(self._objects), where=where)
        return self._objects[name]

    def _point(self, state: str, *, moving: str | None = None) -> np.ndarray:
        """A point of the state's region clear of the other objects (``moving`` excepted)
        when one is found in ``_PLACE_TRIES`` draws."""
        others = [xy for n, (_, _, xy) in self._objects.items() if n != moving]
        for _ in range(_PLACE_TRIES):
            p = np.asarray(self._spec.regions[state].sample(self._rngs["pose"]), dtype=float)
            if all(np.hypot(*(p - q)) >= _SPACING for q in others):
                break
        return p

    def _shapes(self) -> list[Ellipsoid]:
        shapes = []
        kinds = self._spec.domain.kinds
        for kind, _state, xy in self._objects.values():
            on_table = bool(self._spec.geometry.contains(xy))
            z = OBJECT_AXES[2] if on_table else _FLOOR_Z + OBJECT_AXES[2]
            shapes.append(Ellipsoid((float(xy[0]), float(xy[1]), z), OBJECT_AXES,
                                    _COLOURS[kinds.index(kind) % len(_COLOURS)]))
        return shapes
