"""Each failure mode of perception beyond its own simulator, pinned by a seeded scene in
both renderers: a carry hidden under the palm (top grasp), skin-coloured objects touching
the hand, a sleeve, an object carried in from the floor, one carried past another, an
object on the region line (uncertain), no hand and channel-swapped colours (warnings)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from perception_scenes import CHICKEN, LEMON, OBJECTS, PEAR

from likeme.perception import watch
from likeme.perception.synthetic import Demonstrator, Ellipsoid, demonstration, render

SKINNY = replace(CHICKEN, color=(205, 140, 105))   # hue inside the skin band


def _read(camera, background, objects, mover, target, motion, person, seed=3):
    frames = demonstration(camera, objects, mover=mover, target=target, lifted=motion == "place",
                           rng=np.random.default_rng(seed), person=person)
    return frames, watch(frames, camera=camera, background=background)


def _mover(w, xy):
    return min(w.objects, key=lambda o: math.dist(o.centroid_start, xy))


@pytest.mark.slow
@pytest.mark.parametrize("objects, mover", [(OBJECTS, 1), ((PEAR, LEMON, SKINNY), 2)])
def test_a_carry_hidden_under_the_palm_is_a_place(camera, background, objects, mover):
    _, w = _read(camera, background, objects, mover, (-0.15, 0.3), "place",
                 Demonstrator(grasp="top"))
    assert len(w.objects) == 3
    obj = _mover(w, objects[mover].centre[:2])
    assert obj.max_lift < 0.03                 # never seen lifted: the palm hid it
    assert (obj.final, obj.motion) == ("left", "place")
    assert obj.cues["hidden_lift_frames"] >= 2 and not obj.uncertain
    assert all(o.motion == "none" for o in w.objects if o is not obj)


@pytest.mark.parametrize("motion, target", [("place", (0.25, 0.25)), ("push", (0.25, 0.2))])
def test_a_skin_coloured_object_stays_an_object_while_touching_the_hand(camera, background,
                                                                        motion, target):
    person = Demonstrator(grasp="side", push="flat", arm_from=-0.3)
    _, w = _read(camera, background, (PEAR, LEMON, SKINNY), 2, target, motion, person)
    assert len(w.objects) == 3
    obj = _mover(w, SKINNY.centre[:2])
    assert (obj.initial, obj.final, obj.motion) == ("right", "left", motion)


@pytest.mark.slow
def test_a_sleeve_is_never_an_object(camera, background):
    person = Demonstrator(grasp="pinch", sleeve=(40, 60, 160), arm_from=2.5)
    _, w = _read(camera, background, OBJECTS, 1, (-0.15, 0.3), "place", person)
    assert len(w.objects) == 3
    assert (_mover(w, LEMON.centre[:2]).motion, len(w.moved)) == ("place", 1)


@pytest.mark.slow
def test_carried_in_from_the_floor_is_a_place(camera, background):
    floor = replace(LEMON, centre=(-0.15, -0.8, -0.75 + LEMON.axes[2]))
    _, w = _read(camera, background, (PEAR, floor), 1, (-0.1, -0.25), "place",
                 Demonstrator(grasp="side"))
    assert len(w.objects) == 2
    obj = next(o for o in w.objects if o.motion != "none")
    assert (obj.initial, obj.final, obj.motion) == ("off_table", "right", "place")


@pytest.mark.slow
def test_identities_survive_a_carry_past_another_object(camera, background):
    near_pear = (PEAR.centre[0] - 0.16, PEAR.centre[1])
    _, w = _read(camera, background, OBJECTS, 1, near_pear, "place", Demonstrator(grasp="top"))
    pear = _mover(w, PEAR.centre[:2])
    assert pear.motion == "none" and math.dist(pear.centroid_end, PEAR.centre[:2]) < 0.02
    lemon = _mover(w, LEMON.centre[:2])
    assert lemon.motion == "place" and math.dist(lemon.centroid_end, near_pear) < 0.02


def test_an_object_on_the_region_line_is_uncertain(camera, background):
    on_line = replace(LEMON, centre=(-0.2, -0.25, LEMON.axes[2]))
    _, w = _read(camera, background, (PEAR, on_line), 1, (-0.2, 0.002), "push",
                 Demonstrator(push="fingertips"))
    obj = _mover(w, on_line.centre[:2])
    assert obj.uncertain and w.uncertain and obj.confidence < 0.75
    _, sure = _read(camera, background, (PEAR, on_line), 1, (-0.2, 0.2), "push",
                    Demonstrator(push="fingertips"))
    assert not _mover(sure, on_line.centre[:2]).uncertain


def test_no_hand_and_swapped_channels_are_warned_about(camera, background):
    rng = np.random.default_rng(5)
    still = [render(camera, OBJECTS, rng=rng, noise_mm=2.0) for _ in range(6)]
    w = watch(still, camera=camera, background=background)
    assert w.hand_frames == 0 and any("no hand" in m for m in w.warnings)
    frames, ok = _read(camera, background, OBJECTS, 0, (0.05, -0.28), "place",
                       Demonstrator())
    assert ok.warnings == () and ok.hand_frames > 5
    bgr = [replace(f, color=np.ascontiguousarray(f.color[..., ::-1])) for f in frames]
    swapped = watch(bgr, camera=camera, background=background)
    assert any("channel-swapped" in m for m in swapped.warnings)


@pytest.mark.slow
def test_simulated_top_grasp_and_skin_toned_chicken_are_read(table):
    from likeme.perception import Background
    from likeme.world.human import Person, demonstrate

    scene = {"pear": ("pear", "left"), "lemon": ("lemon", "right"),
             "chicken": ("chicken", "right")}
    table.reset(scene, seed=6)
    chicken = np.flatnonzero(table.model.geom_bodyid == table.model.body("chicken").id)
    nominal = table.model.geom_rgba[chicken].copy()
    table.model.geom_rgba[chicken] = (0.74, 0.47, 0.35, 1.0)   # skin-toned
    try:
        background = Background.from_frames([table.observe_background()])
        frames = demonstrate(table.model, table.data, body="lemon", motion="place",
                             target="left", kinect=table._camera(),
                             rng=np.random.default_rng(6), person=Person(grasp="top"))
        w = watch(frames, camera=table.camera, background=background)
    finally:
        table.model.geom_rgba[chicken] = nominal
    assert table.state("lemon") == "left" and len(w.objects) == 3
    lemon = [o for o in w.objects if o.motion != "none"]
    assert [(o.initial, o.final, o.motion) for o in lemon] == [("right", "left", "place")]


@pytest.mark.parametrize("other, cue", [
    (Ellipsoid((-0.116, -0.25, 0.03), (0.045, 0.035, 0.03), (235, 220, 40)), "depth"),
    (Ellipsoid((-0.2, -0.178, 0.06), (0.048, 0.046, 0.06), (150, 190, 60)), "colour"),
])
def test_objects_touching_from_the_first_frame_are_two(camera, background, other, cue):
    lemon = Ellipsoid((-0.2, -0.25, 0.03), (0.043, 0.03, 0.03), (235, 220, 40), yaw=0.3)
    _, w = _read(camera, background, (PEAR, other, lemon), 0, (0.05, -0.1), "place",
                 Demonstrator(grasp="top"))
    assert len(w.objects) == 3, cue
    for truth in (other, lemon):
        obj = _mover(w, truth.centre[:2])
        assert math.dist(obj.centroid_start, truth.centre[:2]) < 0.01 and obj.motion == "none"


def test_tracker_keeps_the_lifted_object_lifted_when_it_passes_over_another():
    from likeme.perception import Tracker
    from likeme.perception.state import Detection

    def det(x, y, h):
        return Detection(centroid=(x, y), angle=0.0, size=(0.08, 0.06), height=h,
                         area_px=400, pixel_centroid=(0.0, 0.0), state="left")

    t = Tracker(max_objects=3)
    t.update(0, [det(0.0, 0.0, 0.06), det(0.3, 0.0, 0.06)])
    t.update(1, [det(0.0, 0.0, 0.06), det(0.1, 0.0, 0.16)])    # object 1 lifted, coming over
    t.update(2, [det(-0.03, 0.0, 0.16), det(0.01, 0.0, 0.07)])  # nearer in x-y alone: a swap
    still, carried = t.objects
    assert still.last.centroid == (0.01, 0.0) and carried.last.centroid == (-0.03, 0.0)
