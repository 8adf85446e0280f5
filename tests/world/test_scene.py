"""The scene compiles from primitives, with the groups, names and colours others rely on."""

import cv2
import mujoco
import numpy as np
import pytest

from likeme.spec import BUILTIN_KINDS, load_domain
from likeme.world import layout, scene
from likeme.world.arms import gambit as arm

PAPER = load_domain(None)


@pytest.mark.parametrize("items", [[], [("p", "pear")],
                                   [("a", "pear"), ("b", "lemon"), ("c", "chicken")]])
def test_scene_compiles_with_named_free_bodies(items):
    model = scene.build_model(items, PAPER)
    assert model.opt.timestep == scene.TIMESTEP
    for name, _ in items:
        body = model.body(name).id
        assert model.jnt_type[model.body_jntadr[body]] == mujoco.mjtJoint.mjJNT_FREE
        geoms = np.flatnonzero(model.geom_bodyid == body)
        assert set(model.geom_group[geoms]) == {layout.GROUP_OBJECTS}
    assert model.camera(layout.CAMERA_NAME).id >= 0
    assert model.body(layout.HAND_BODY).mocapid[0] >= 0
    for j in (*arm.JOINTS, *arm.FINGERS):
        assert model.actuator(j).trntype == mujoco.mjtTrn.mjTRN_JOINT


def test_groups_of_arm_and_static_geoms():
    model = scene.build_model([], PAPER)
    arm_bodies = {model.body(b).id for b in ("arm_turret", "upper_arm", "hand", "finger_l")}
    for g in range(model.ngeom):
        if model.geom_bodyid[g] in arm_bodies:
            assert model.geom_group[g] == layout.GROUP_ARM
        elif model.geom_bodyid[g] == 0:
            assert model.geom_group[g] in (layout.GROUP_STATIC, scene.GROUP_COLLISION)


def test_off_table_area_is_off_the_table():
    shelf = PAPER.regions[PAPER.outside_state].centre
    assert -PAPER.table.edge_distance(shelf) > 0.15
    assert layout.OFF_TABLE_SHELF_Z < 0.0


@pytest.mark.parametrize("kind", sorted(BUILTIN_KINDS))
def test_object_colours_are_not_skin(kind):
    rgba = np.array(BUILTIN_KINDS[kind].rgba[:3])
    for shade in (0.5, 0.8, 1.0):  # lit and shaded
        pixel = np.clip(rgba * shade * 255, 0, 255).astype(np.uint8).reshape(1, 1, 3)
        h, s, v = cv2.cvtColor(pixel, cv2.COLOR_RGB2HSV)[0, 0].astype(int)
        assert not ((h <= 20 or h >= 160) and s > 50 and v > 50), (kind, h, s, v)


def test_nominal_masses():
    model = scene.build_model([(k, k) for k in BUILTIN_KINDS], PAPER)
    for kind, spec in BUILTIN_KINDS.items():
        assert model.body_mass[model.body(kind).id] == pytest.approx(spec.mass, rel=1e-3)
