"""The arms: each one declared, loaded from its package, reaching what it says it reaches,
grasping and placing with the same skills; the registry and the missing extra speak in
one line."""

from __future__ import annotations

import dataclasses
import pickle
from importlib import resources

import numpy as np
import pytest

from likeme.base.errors import DataError, DomainError, UnknownNameError
from likeme.base.extras import MissingExtraError
from likeme.loops.explore import RobotFactory
from likeme.spec import load_domain
from likeme.world import Tabletop, layout, skills
from likeme.world.arms import ARM_NAMES, DEFAULT_ARM, get_arm
from likeme.world.arms.ik import ArmIK
from likeme.world.arms.packaged import package_file
from likeme.world.camera import Kinect

PACKAGED = [a for a in ARM_NAMES if a != DEFAULT_ARM]


@pytest.fixture(scope="module", params=PACKAGED)
def table(request):
    t = Tabletop(arm=request.param)
    yield t
    t.close()


def _place_between_table_states(spec):
    """An action lifting an object into an on-table state (the skill that mimics the
    domain's lifted demonstration motion), and another start state."""
    lifting = spec.motions[spec.motion(lifted=True)].skill
    for name, act in spec.actions.items():
        starts = [s for s in spec.domain.start_states if s != act.target]
        if act.skill == lifting and spec.regions[act.target].on_table and starts:
            return name, starts[0]
    raise AssertionError("the paper's domain places between table states")


def test_unknown_arm_lists_the_known_ones():
    with pytest.raises(UnknownNameError) as err:
        get_arm("ur5e")
    assert str(err.value) == f"arm: unknown arm 'ur5e'; valid: {', '.join(ARM_NAMES)}, MODULE:NAME"
    with pytest.raises(UnknownNameError, match="valid: gambit, panda, jaco"):
        Tabletop(arm="ur5e")


def test_missing_package_is_one_line_naming_the_extra():
    with pytest.raises(MissingExtraError) as err:
        package_file("likeme_no_such_package", "arm.xml", arm="panda")
    text = str(err.value)
    assert "\n" not in text and "pip install 'likeme[arms]'" in text
    assert "'likeme_no_such_package', which is not installed" in text


def test_the_default_arm_is_the_same_run_and_another_arm_another(tmp_path):
    paper = load_domain(None)
    assert Tabletop(arm=DEFAULT_ARM).domain.digest == paper.digest
    panda = Tabletop(arm="panda").domain
    assert panda.arm == "panda" and panda.digest != paper.digest
    text = resources.files("likeme").joinpath("data/domains/paper.toml").read_text("utf-8")
    file = tmp_path / "d.toml"
    file.write_text(text + '\n[robot]\narm = "jaco"\n')
    assert load_domain(file).arm == "jaco"
    file.write_text(text + '\n[robot]\nhand = "jaco"\n')
    with pytest.raises(DomainError, match=r"robot\.hand: unknown key; valid: arm"):
        load_domain(file)


def test_factory_carries_the_arm_to_workers():
    factory = pickle.loads(pickle.dumps(RobotFactory(arm="jaco")))
    assert factory.arm == "jaco" and factory.spec().arm == "jaco"


@pytest.mark.parametrize("name", PACKAGED)
def test_reach_is_what_the_ik_reaches(name):
    """Top-down grasps converge within the declared reach at the skills' heights, and the
    arm says so beyond it."""
    arm = get_arm(name)
    ik = ArmIK(arm)
    for height in (skills.PUSH_Z, skills.CARRY_Z):
        for radius in (0.45 * arm.reach, 0.97 * arm.reach):
            for turn in (-0.5, 0.0, 0.5):
                p = np.array([arm.base[0] + radius * np.cos(turn),
                              arm.base[1] + radius * np.sin(turn), height])
                assert arm.reachable(p)
                q = arm.seed(p)
                for _ in range(60):
                    q, err = ik.solve(q, p, turn)
                    if err < 1e-3:
                        break
                assert err < 1e-3, (name, height, radius, turn, err)
    far = np.array([arm.base[0] + 1.05 * arm.reach, arm.base[1]])
    assert not arm.reachable(far)


def test_only_the_fingers_touch_and_the_arm_is_drawn_as_the_arm(table):
    table.reset({}, seed=0)
    model = table.model
    arm = table.arm
    bodies = {i for i in range(model.nbody) if model.body(i).name.startswith(arm.prefix)}
    touching = {model.geom_bodyid[g] for g in range(model.ngeom)
                if model.geom_bodyid[g] in bodies
                and (model.geom_contype[g] or model.geom_conaffinity[g])}
    assert touching and all("finger" in model.body(b).name for b in touching)
    for g in range(model.ngeom):
        if model.geom_bodyid[g] in bodies:
            assert model.geom_group[g] == layout.GROUP_ARM


def _table_pixels(camera) -> np.ndarray:
    """(H, W): the pixels whose ray meets the table plane on the table top."""
    v, u = np.mgrid[0:camera.height, 0:camera.width]
    rays = np.stack([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy,
                     np.ones(u.shape)], axis=-1) @ camera.camera_to_table[:3, :3].T
    origin = camera.camera_to_table[:3, 3]
    hit = origin[:2] + rays[..., :2] * (-origin[2] / rays[..., 2:3])
    return np.hypot(hit[..., 0], hit[..., 1]) < layout.TABLE_RADIUS


@pytest.mark.parametrize("name", ARM_NAMES)
def test_the_camera_sees_the_arm_in_its_observe_posture_and_moves_nothing(name):
    table = Tabletop(arm=name, noise=False, width=160, height=120)
    table.reset({}, seed=0)
    before = (table.data.qpos.copy(), table.data.xpos.copy(), table.data.time)
    seen = table.observe().depth
    assert np.array_equal(table.data.qpos, before[0]) and table.data.time == before[2]
    assert np.array_equal(table.data.xpos, before[1])
    as_it_is = Kinect(table.model, width=160, height=120, noise=False)  # the arm at home
    rng = np.random.default_rng(0)
    home = as_it_is.render(table.data, rng=rng).depth
    empty = as_it_is.render(table.data, rng=rng, hide_groups=(layout.GROUP_ARM,)).depth
    on_table = _table_pixels(as_it_is.camera)
    as_it_is.close()
    table.close()
    hidden, hidden_home = ((on_table & (d != empty)).sum() for d in (seen, home))
    if table.arm.observe is None:
        assert np.array_equal(seen, home)
    else:
        assert hidden < 0.5 * hidden_home, (hidden, hidden_home)


def test_an_observe_posture_has_one_angle_per_joint():
    with pytest.raises(ValueError, match="observe needs 6 joint angles"):
        dataclasses.replace(get_arm(DEFAULT_ARM), observe=(0.0,))


@pytest.mark.parametrize(("name", "seed"), [("panda", 3), ("jaco", 1)])
def test_places_an_object_in_another_region(name, seed):
    """The Panda (parallel jaw) and the Jaco (three fingers) grasp, carry and release."""
    t = Tabletop(arm=name)
    action, start = _place_between_table_states(t.domain)
    t.reset({"o": ("lemon", start)}, seed=seed)
    out = t.act("o", action)
    assert out.completed and out.reason is None
    assert out.final_state == t.domain.actions[action].target != start
    t.close()


def test_an_object_beyond_reach_fails_through_reachable(table):
    """Seed 4 lays the object beyond either packaged arm's reach: the skill refuses
    before moving (ik_failed), the object stays, and the trial is a trial like any other."""
    action, start = _place_between_table_states(table.domain)
    table.reset({"o": ("lemon", start)}, seed=4)
    body = table.model.body("o").id
    assert not table.arm.reachable(table.data.xpos[body][:2])
    out = table.act("o", action)
    assert out.reason == "ik_failed" and not out.completed and out.final_state == start
    assert out.sim_seconds < 1.0  # it settled, it did not move


def test_cli_names_the_known_arms_and_the_missing_extra(tmp_path, capsys, monkeypatch):
    from likeme.cli import main
    from likeme.world.arms import panda

    log = str(tmp_path / "x.jsonl")
    assert main(["explore", "--arm", "ur5e", "--trials", "1", "--log", log]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("likeme explore: error: --arm: unknown arm 'ur5e'; valid: "
                   f"{', '.join(ARM_NAMES)}, MODULE:NAME")
    monkeypatch.setattr(panda, "PACKAGE", "likeme_no_such_package")
    assert main(["explore", "--arm", "panda", "--trials", "1", "--log", log,
                 "--workers", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.endswith("pip install 'likeme[arms]'")


#: Carries the packaged arms cannot finish (a target beyond reach on the way, the object
#: already in the hand): (arm, start, action, seed) from check_robot's sweep.
FAILED_CARRIES = [("panda", "left", "place_right", 2), ("jaco", "left", "place_off_table", 2)]
HOLD_RADIUS = 0.08  # [m] an object's centre this near the grip site is in the hand


@pytest.mark.slow
@pytest.mark.parametrize(("name", "start", "action", "seed"), FAILED_CARRIES)
def test_a_failed_carry_leaves_the_object_where_the_camera_sees_it(name, start, action,
                                                                   seed):
    """ik_failed while holding: the hand lets go where it is, so the object does not go
    home in the hand, under the arm's links where the overhead camera cannot see it; the
    camera reads the state the simulator says."""
    from likeme.perception import Background
    from likeme.robot.sweep import NOTHING, read_state

    t = Tabletop(arm=name)
    t.reset({"o": ("lemon", start)}, seed=seed)
    empty = Background.from_frames([t.observe_background()])
    out = t.act("o", action)
    assert out.reason == "ik_failed"
    grip = t.data.site_xpos[t.model.site(t.arm.prefix + t.arm.grip_site).id]
    assert np.linalg.norm(t.data.xipos[t.model.body("o").id] - grip) > HOLD_RADIUS
    seen = read_state(t, t.observe(), empty)
    assert (t.domain.outside_state if seen is NOTHING else seen) == t.state("o")
    t.close()


@pytest.mark.slow
def test_each_packaged_arm_passes_check_robot(table):
    """Checked like any robot: one action of each skill (check_robot's own checks)."""
    from likeme.testing import check_robot

    spec = table.domain
    one_per_skill = {act.skill: name for name, act in spec.actions.items()}
    report = check_robot(table, trials=1, actions=list(one_per_skill.values()))
    assert report.trials >= len(one_per_skill)


def test_your_own_arm_by_module_and_name(tmp_path, monkeypatch):
    """An Arm declared in your module (here the Gambit arm on another base) is found by
    MODULE:NAME; anything else there is named."""
    (tmp_path / "mylab_arms.py").write_text(
        "import dataclasses\nfrom likeme.world.arms import get_arm\n"
        "SHIFTED = dataclasses.replace(get_arm('gambit'), name='shifted', base=(-0.75, 0.1))\n"
        "NOT_AN_ARM = 3\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    arm = get_arm("mylab_arms:SHIFTED")
    assert arm.name == "shifted" and arm.base == (-0.75, 0.1)
    with pytest.raises(DataError, match="has no Arm 'NOT_AN_ARM' \\(found int\\)"):
        get_arm("mylab_arms:NOT_AN_ARM")
    table = Tabletop(arm="mylab_arms:SHIFTED")
    table.reset({}, seed=0)
    assert table.model.body("arm_turret").pos[:2].tolist() == [-0.75, 0.1]
