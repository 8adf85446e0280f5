"""Tabletop: the MuJoCo world as a ``likeme.robot.Robot`` and ``Demonstrator``.

Everything domain-specific comes from one ``likeme.spec.DomainSpec`` (default: the
paper's, ``likeme/data/domains/paper.toml``): the table, the states' regions, the
actions (skill + target + params), the object kinds. Compiled models are cached per
object set (names and kinds); ``reset`` restores the nominal materials, randomises them
and the poses from ``numpy.random.default_rng(seed)`` and lets the objects settle with
the arm at home. ``act`` never renders; frames show the arm in its observe posture.

Poses: uniform over the state's spawn area (``Region.sample``), ``MIN_SEPARATION`` apart,
yaw uniform in [0, 2 pi); objects in a region outside the table rest on the shelf.

Laid by the robot (``[scene] lay_with`` in the domain file): an object whose state is the
target of one of those actions is put there by the robot's own hand, as a real robot's
next trial starts where its last one left the object: spawned in another start state
and moved by one of those actions (seeded choices), again until it ends in its state
(at most ``LAY_TRIES``, then spawned there). Objects then lie where the robot's actions
leave them, fallen over or short of a region's middle, both when it explores and when a
plan's second step starts: the region is the same place for the model either way (the
state is Markov in the region). Without the key, every object is spawned.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path

import mujoco
import numpy as np

from likeme.base.errors import UnknownNameError, WorldError
from likeme.perception.frames import Camera, Frame
from likeme.robot import Failure, Outcome
from likeme.spec import ActionSpec, DomainSpec, load_domain
from likeme.spec.params import with_params
from likeme.world import layout, objects, scene, skills
from likeme.world.arms import get_arm, with_arm
from likeme.world.arms.ik import ArmIK
from likeme.world.motion import Driver, Unstable
from likeme.world.simulable import check_domain

__all__ = ["Tabletop", "SETTLE_SECONDS", "check_domain"]

SETTLE_SECONDS = 0.3   # [s] objects settle after reset and after each action
MAX_SIM_SECONDS = 30.0  # [s] an action that takes longer has timed out
MIN_SEPARATION = 0.15  # [m] between objects at reset
_PLACE_TRIES = 200     # seeded tries for a pose MIN_SEPARATION from the others
LAY_TRIES = 8          # laid-by-the-robot attempts before an object is spawned instead


class Tabletop:
    """The simulated arm, Kinect and human on the domain's table.

    domain: the domain it speaks (a DomainSpec, a domain file, or None: the paper's).
    arm: the arm (``likeme.world.arms.ARM_NAMES``; None: the domain's ``[robot] arm``,
    else the Gambit arm); an arm other than the domain's makes the domain say it.
    width, height: camera image size [px].  noise: depth and colour noise on frames.
    """

    def __init__(self, *, domain: DomainSpec | str | Path | None = None,
                 arm: str | None = None, width: int = 640, height: int = 480,
                 noise: bool = True) -> None:
        spec = domain if isinstance(domain, DomainSpec) else load_domain(domain)
        self._spec = with_arm(spec, arm, where="arm")
        self.arm = get_arm(self._spec.arm, where=f"{self._spec.source}: robot.arm")
        self._rest = check_domain(self._spec)
        self._size = (width, height)
        self._noise = noise
        self._cache: dict[tuple, tuple[mujoco.MjModel, mujoco.MjModel]] = {}
        self._ik = ArmIK(self.arm)
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None
        self._kinect = None
        self._kinect_model = None
        self._drv: Driver | None = None
        self._kinds: dict[str, str] = {}
        self._rng = np.random.default_rng(0)
        self.ik_seconds = 0.0

    # ---- Robot -------------------------------------------------------------------------
    @property
    def domain(self) -> DomainSpec:
        """The domain the simulator speaks."""
        return self._spec

    def reset(self, objects_: Mapping[str, tuple[str, str]], *, seed: int | None = None) -> None:
        """Put the named objects on the scene: name -> (kind, state)."""
        items = []
        names = self.domain.domain
        for name, (kind, state) in objects_.items():
            if kind not in self.domain.kinds:
                raise UnknownNameError("object kind", kind, names.kinds, where=name)
            if state not in names.states:
                raise UnknownNameError("state", state, names.states, where=name)
            items.append((name, kind))
        key = tuple(items)
        if key not in self._cache:
            model = scene.build_model(items, self.domain, self.arm)
            self._cache[key] = (model, scene.build_model(items, self.domain, self.arm))
        self.model, nominal = self._cache[key]
        self.data = mujoco.MjData(self.model)
        self._kinds = dict(items)
        seeds = np.random.SeedSequence(seed).spawn(3)
        rng = np.random.default_rng(seeds[0])
        self._rng = np.random.default_rng(seeds[1])
        self._render_rng = np.random.default_rng(seeds[2])
        placed: list[np.ndarray] = []
        for name, (kind, state) in objects_.items():
            objects.randomise(self.model, nominal, name, self.domain.kinds[kind], rng)
            self._place(name, state, rng, placed)
        self.data.ctrl[:] = 0.0
        self._arm_home()
        try:
            self._driver().wait(SETTLE_SECONDS)
            for i, (name, (_, state)) in enumerate(objects_.items()):
                self._lay(name, state, rng, placed[:i] + placed[i + 1:])
        except Unstable as exc:
            raise WorldError(f"reset: the scene diverged while settling ({exc})") from exc

    def act(self, name: str, action: str) -> Outcome:
        """Perform ``action`` on object ``name``; physics decides the final state."""
        if self.data is None:
            raise WorldError("act: call reset() first")
        if name not in self._kinds:
            raise UnknownNameError("object", name, list(self._kinds), where="act")
        if action not in self.domain.actions:
            raise UnknownNameError("action", action, self.domain.domain.actions, where="act")
        return self._perform(name, self.domain.actions[action])

    def act_with(self, name: str, action: str, params: Mapping[str, float]) -> Outcome:
        """Perform the parameterised ``action`` (``[actions.NAME] ranges``: a place at
        ``x, y``, a push along ``heading`` for ``distance``) with ``params``."""
        if self.data is None:
            raise WorldError("act_with: call reset() first")
        if name not in self._kinds:
            raise UnknownNameError("object", name, list(self._kinds), where="act_with")
        return self._perform(name, with_params(self.domain.actions, action, params,
                                               where="act_with"))

    def position(self, name: str) -> tuple[float, float]:
        """The true (x, y) of object ``name``'s centre of mass [m]."""
        model, data = self._live("position")
        x, y = data.xipos[model.body(name).id][:2]
        return float(x), float(y)

    def _perform(self, name: str, spec: ActionSpec) -> Outcome:
        skill = skills.skill_of(spec)
        model, data = self._live("act")
        body = model.body(name).id
        drv = self._driver()
        t0, wall0, ik0 = data.time, time.perf_counter(), drv.ik_seconds
        reason: Failure | None
        try:
            reason = skill(drv, body, spec, self.domain, self._rng)
            drv.wait(SETTLE_SECONDS)
            if data.time - t0 > MAX_SIM_SECONDS:
                reason = "timeout"
        except Unstable:
            reason = "unstable"
        self.ik_seconds += drv.ik_seconds - ik0
        return Outcome(final_state=skills.state_of(data, body, self.domain),
                       completed=reason is None, reason=reason,
                       sim_seconds=float(data.time - t0),
                       wall_seconds=time.perf_counter() - wall0)

    @property
    def camera(self) -> Camera:
        return self._camera().camera

    def observe(self) -> Frame:
        """The current RGB-D frame (the arm in its observe posture, ``Arm.observe_q``)."""
        kinect = self._camera()
        data = self._live("observe")[1]
        return kinect.render(data, rng=self._render_rng, time=float(data.time))

    def observe_background(self) -> Frame:
        """The empty table: objects and hand hidden, the arm in its observe posture."""
        kinect = self._camera()
        data = self._live("observe_background")[1]
        return kinect.render(data, rng=self._render_rng, time=0.0,
                             hide_groups=(layout.GROUP_OBJECTS, layout.GROUP_HAND))

    # ---- Demonstrator ------------------------------------------------------------------
    def demonstrate_at(self, name: str, *, motion: str, point: tuple[float, float]
                       ) -> list[Frame]:
        """The human moves ``name`` to ``point`` (x, y) [m] by ``motion``."""
        xy = (float(point[0]), float(point[1]))
        return self.demonstrate(name, motion=motion, target=self.domain.state_of(xy), point=xy)

    def demonstrate(self, name: str, *, motion: str, target: str,
                    point: tuple[float, float] | None = None) -> list[Frame]:
        """The human moves ``name`` to state ``target`` (to ``point`` in it, if given) by
        ``motion`` (one of the domain's demonstration motions: lifted or slid)."""
        from likeme.world import human

        if name not in self._kinds:
            raise UnknownNameError("object", name, list(self._kinds), where="demonstrate")
        if target not in self.domain.domain.states:
            raise UnknownNameError("state", target, self.domain.domain.states,
                                   where="demonstrate")
        if motion not in self.domain.motions:
            raise UnknownNameError("motion", motion, list(self.domain.motions),
                                   where="demonstrate")
        model, data = self._live("demonstrate")
        return human.demonstrate(model, data, body=name, motion=motion,
                                 target=target, kinect=self._camera(), rng=self._render_rng,
                                 domain=self.domain, arm_base=self.arm.base, point=point)

    def state(self, name: str) -> str:
        """The true state of object ``name``."""
        model, data = self._live("state")
        return skills.state_of(data, model.body(name).id, self.domain)

    def close(self) -> None:
        if self._kinect is not None:
            self._kinect.close()
            self._kinect = None

    # ---- internals ---------------------------------------------------------------------
    def _live(self, where: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """The scene's model and data; WorldError before the first reset."""
        if self.model is None or self.data is None:
            raise WorldError(f"{where}: call reset() first")
        return self.model, self.data

    def _driver(self) -> Driver:
        if self._drv is None or self._drv.data is not self.data:
            model, data = self._live("driver")
            self._drv = Driver(model, data, self._ik)
        return self._drv

    def _camera(self):
        from likeme.world.camera import Kinect

        if self.model is None:
            self.reset({}, seed=0)
        if self._kinect is None or self._kinect_model is not self.model:
            if self._kinect is not None:
                self._kinect.close()
            (w, h), arm = self._size, self.arm
            posture = None if arm.observe is None else (self._driver().qadr, arm.observe_q)
            self._kinect = Kinect(self.model, width=w, height=h, noise=self._noise,
                                  table_radius=self.domain.table.radius, posture=posture)
            self._kinect_model = self.model
        return self._kinect

    def _lay(self, name: str, state: str, rng: np.random.Generator,
             others: list[np.ndarray]) -> None:
        """Put ``name`` in ``state`` with one of the domain's ``lay_with`` actions aimed
        there, from another reachable start state (no such action: leave it spawned)."""
        spec = self.domain
        ways = [a for a in spec.lay_with if spec.actions[a].target == state]
        froms = [s for s in spec.domain.start_states if s != state and spec.regions[s].reachable]
        if not ways or not froms:
            return
        model, data = self._live("reset")
        body, drv = model.body(name).id, self._driver()
        for _ in range(LAY_TRIES):
            start, action = froms[rng.integers(len(froms))], ways[rng.integers(len(ways))]
            self._respawn(name, start, rng, others)
            skills.skill_of(spec.actions[action])(drv, body, spec.actions[action], spec, rng)
            drv.wait(SETTLE_SECONDS)
            if skills.state_of(data, body, spec) == state:
                return
        self._respawn(name, state, rng, others)

    def _respawn(self, name: str, state: str, rng: np.random.Generator,
                 others: list[np.ndarray]) -> None:
        """Spawn ``name`` anew in ``state`` at rest, the arm at home, and let it settle."""
        self._place(name, state, rng, list(others))
        self._live("reset")[1].qvel[:] = 0.0
        self._arm_home()
        self._driver().wait(SETTLE_SECONDS)

    def _arm_home(self) -> None:
        """The arm at home, at rest and commanded to stay there."""
        drv = self._driver()
        model, data = self._live("reset")
        drv.q_ref = self.arm.home_q
        data.qpos[drv.qadr] = self.arm.home_q
        data.ctrl[drv.act] = self.arm.home_q
        mujoco.mj_forward(model, data)

    def _place(self, name: str, state: str, rng: np.random.Generator,
               placed: list[np.ndarray]) -> None:
        region = self.domain.regions[state]
        for _ in range(_PLACE_TRIES):
            xy = region.sample(rng)
            if all(np.linalg.norm(xy - p) >= MIN_SEPARATION for p in placed):
                break
        placed.append(xy)
        z = 0.0 if region.on_table else layout.OFF_TABLE_SHELF_Z
        z += self._rest[self._kinds[name]]
        yaw = rng.uniform(0.0, 2 * np.pi)
        model, data = self._live("reset")
        adr = model.joint(name).qposadr[0]
        data.qpos[adr:adr + 7] = [*xy, z + 0.001, np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
