"""The fast per-frame paths give what the direct ones give, bit for bit: components from
outlines against OpenCV's labelling with statistics, blobs against the label-image path,
the skin model's hue table against the per-pixel test, split_merged's distances against
the norm, and one state call per frame against one per blob."""

from __future__ import annotations

import importlib

import cv2
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from likeme.perception import SkinModel
from likeme.perception.merge import _distances
from likeme.perception.skin import _hsv, _hue_distance
from likeme.perception.state import describe_blob, describe_blobs
from likeme.spec import load_domain

seg = importlib.import_module("likeme.perception.segment")
components = importlib.import_module("likeme.perception.components").components


def _mask(rng: np.random.Generator, shape=(120, 160)) -> np.ndarray:
    """Blobs, rings (holes, with a blob inside one), specks and shapes cut by the border."""
    m = np.zeros(shape, np.uint8)
    for _ in range(rng.integers(3, 9)):
        c = (int(rng.integers(-10, shape[1] + 10)), int(rng.integers(-10, shape[0] + 10)))
        r = int(rng.integers(3, 25))
        if rng.uniform() < 0.3:   # a ring, sometimes with something in its hole
            cv2.circle(m, c, r, 1, thickness=int(rng.integers(1, 4)))
            if rng.uniform() < 0.5 and r > 6:
                cv2.circle(m, c, r // 3, 1, thickness=-1)
        else:
            axes = (r, int(rng.integers(2, 25)))
            cv2.ellipse(m, c, axes, float(rng.uniform(0, 180)), 0, 360, 1, thickness=-1)
    m[rng.uniform(size=shape) < 0.01] = 1    # speckle
    return m


def _stats_components(mask, min_area):
    """The direct path: OpenCV's labelling with statistics, filtered the same way."""
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    h, w = mask.shape
    x, y, bw, bh = stats[:, 0], stats[:, 1], stats[:, 2], stats[:, 3]
    big = (x > 0) & (y > 0) & (x + bw < w) & (y + bh < h) & (bw * bh >= min_area)
    big[0] = False
    return labels, [tuple(int(v) for v in stats[k, :4]) for k in np.flatnonzero(big)], \
        np.flatnonzero(big)


def _label_blobs(mask, raw, min_area):
    """The label-image path: per big component, its outline filled, then & raw."""
    labels, boxes, ks = _stats_components(mask, min_area)
    out = []
    for (x0, y0, cw, ch), k in zip(boxes, ks, strict=True):
        sub = (labels[y0:y0 + ch, x0:x0 + cw] == k).view(np.uint8)
        outline, _ = cv2.findContours(sub, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        cv2.drawContours(sub, outline, -1, 1, thickness=cv2.FILLED)
        sub &= raw[y0:y0 + ch, x0:x0 + cw]
        vs, us = np.divmod(np.flatnonzero(sub.view(bool)), cw)
        out.append(sorted((vs + y0) * mask.shape[1] + us + x0))
    return sorted(out)


def test_components_are_opencvs_labelled_components(monkeypatch):
    rng = np.random.default_rng(0)
    module = importlib.import_module("likeme.perception.components")
    for _ in range(60):
        mask = _mask(rng)
        min_area = float(rng.uniform(1, 60))
        fast = components(mask, min_area)
        for many in (0, 10**9):   # boxes from all outlines at once, and one by one
            monkeypatch.setattr(module, "MANY_CONTOURS", many)
            assert [(c.tobytes(), b) for c, b in components(mask, min_area)] == \
                [(c.tobytes(), b) for c, b in fast]
        monkeypatch.undo()
        assert sorted(box for _, box in fast) == sorted(_stats_components(mask, min_area)[1])


def test_filled_outlines_hold_the_same_pixels_as_the_label_path():
    rng = np.random.default_rng(1)
    for _ in range(40):
        mask = _mask(rng)
        raw = mask & (rng.uniform(size=mask.shape) > 0.2).astype(np.uint8)
        fast = []
        for outline, (x0, y0, cw, ch) in components(mask, 20.0):
            sub = np.zeros((ch, cw), np.uint8)
            cv2.drawContours(sub, [outline], -1, 1, thickness=cv2.FILLED, offset=(-x0, -y0))
            sub &= raw[y0:y0 + ch, x0:x0 + cw]
            vs, us = np.divmod(np.flatnonzero(sub.view(bool)), cw)
            fast.append(sorted((vs + y0) * mask.shape[1] + us + x0))
        assert sorted(fast) == _label_blobs(mask, raw, 20.0)


@settings(max_examples=80, deadline=None)
@given(centre=st.floats(0, 180), width=st.floats(0, 100), s_min=st.floats(-10, 300),
       v_min=st.floats(-10, 300), seed=st.integers(0, 2**16))
def test_skin_hsv_boxes_and_hue_table_are_the_per_pixel_test(centre, width, s_min, v_min,
                                                             seed):
    model = SkinModel(hue_centre=centre, hue_width=width, s_min=s_min, v_min=v_min)
    rgb = np.random.default_rng(seed).integers(0, 256, (500, 3), dtype=np.uint8)
    rgb[:4] = [(255, 0, 0), (255, 0, 1), (0, 0, 0), (255, 255, 255)]   # hue 0, 179, grey
    hsv = _hsv(rgb)
    direct = (_hue_distance(hsv[:, 0], centre) <= width) & (hsv[:, 1] > s_min) & \
        (hsv[:, 2] > v_min)
    assert np.array_equal(model.classify(rgb), direct)            # the HSV boxes
    table = SkinModel(hue_centre=centre, hue_width=width, s_min=s_min, v_min=v_min)
    object.__setattr__(table, "_boxes", None)                     # the hue table
    assert np.array_equal(table.classify(rgb), direct)
    assert model == SkinModel.from_json(model.to_json())


def test_distances_are_the_norms_bit_for_bit():
    rng = np.random.default_rng(2)
    for n, k in ((1, 1), (50, 2), (700, 4)):
        xy = rng.normal(0, 0.3, (n, 2)).astype(np.float32).astype(np.float64)
        centres = rng.normal(0, 0.3, (k, 2))
        assert np.array_equal(_distances(xy, centres),
                              np.linalg.norm(xy[:, None, :] - centres[None], axis=2))


def test_one_state_call_per_frame_is_the_classifier_of_each_blob():
    domain = load_domain(None)
    rng = np.random.default_rng(3)
    blobs = []
    for _ in range(12):
        n = int(rng.integers(10, 200))
        pts = np.column_stack([rng.normal(rng.uniform(-0.7, 0.7, 2), 0.02, (n, 2)),
                               rng.uniform(0, 0.08, n)]).astype(np.float32)
        blobs.append(seg.Blob(u=rng.integers(0, 640, n), v=rng.integers(0, 480, n),
                              points=pts))
    many = describe_blobs(blobs, domain=domain)
    assert many == [describe_blob(b, domain=domain) for b in blobs]
    assert [d.state for d in many] == [domain.state_of(d.centroid) for d in many]


def test_skin_pixels_are_the_same_from_a_non_contiguous_image(camera):
    geo = seg.table_geometry(camera, 2)
    rng = np.random.default_rng(4)
    color = rng.integers(0, 256, (camera.height, camera.width, 3), dtype=np.uint8)
    fg = (rng.uniform(size=geo.table.shape) < 0.2).astype(np.uint8)
    flat = seg._skin(color, fg, SkinModel(), geo)
    assert flat.any()
    assert np.array_equal(flat, seg._skin(np.asfortranarray(color), fg, SkinModel(), geo))


def test_means_and_extents_are_numpys():
    from likeme.base.fast import mean_rows as _mean
    from likeme.perception.state import _ptp

    rng = np.random.default_rng(5)
    for n in (3, 17, 200, 5000):
        a = rng.normal(0, 0.3, (n, 3)).astype(np.float32)[:, :2]
        assert np.array_equal(_mean(a), a.mean(axis=0))
        assert _ptp(a[:, 0].astype(np.float64)) == np.ptp(a[:, 0].astype(np.float64))


def test_table_geometry_is_made_once_per_camera_and_stays_with_it(camera):
    import pickle
    from dataclasses import replace

    fresh = replace(camera)  # a new camera object: a memo of its own
    geo = seg.table_geometry(fresh, 2)
    assert seg.table_geometry(fresh, 2) is geo
    assert seg.table_geometry(fresh, 1) is not geo and len(fresh.geometry_memo) == 2
    moved = replace(fresh, camera_to_table=fresh.camera_to_table @ np.diag([1, 1, 1, 1.0]))
    assert moved.geometry_memo == {}
    sent = pickle.loads(pickle.dumps(fresh))  # e.g. to a worker: the memo stays behind
    assert sent.geometry_memo == {}
    assert np.array_equal(seg.table_geometry(sent, 2).table, geo.table)


def test_colours_of_all_blobs_at_once_are_each_ones():
    from likeme.perception.state import _chromas, chroma

    rng = np.random.default_rng(6)
    for _ in range(200):
        sets = [rng.integers(0, 256, (int(rng.integers(1, 80)), 3), dtype=np.uint8)
                for _ in range(int(rng.integers(1, 6)))]
        assert _chromas(sets) == [chroma(c) for c in sets]


def test_the_table_edge_once_per_call_is_each_regions_own():
    domain = load_domain(None)
    xy = np.random.default_rng(7).uniform(-0.8, 0.8, (500, 2))
    xy[:3] = [(0.0, 0.0), (0.6, 0.0), (0.1, 0.0)]   # on the lines and the edge
    direct = np.argmax(np.stack([r.depth(xy) >= 0.0 for r in domain.regions.values()]), axis=0)
    assert np.array_equal(domain.state_index(xy), direct)


def test_near_line_is_the_classifier_of_each_point_around():
    from likeme.perception.reading import LINE_MARGIN, _near_line

    domain = load_domain(None)
    for xy in [(0.1, 0.0), (0.1, LINE_MARGIN), (0.1, LINE_MARGIN * 1.01), (0.3, -0.2),
               (0.59, 0.1), (0.0, 0.6 - LINE_MARGIN / 2), (-0.2, 0.5)]:
        here = domain.state_of(xy)
        each = any(domain.state_of((xy[0] + LINE_MARGIN * np.cos(a),
                                    xy[1] + LINE_MARGIN * np.sin(a))) != here
                   for a in np.linspace(0, 2 * np.pi, 8, endpoint=False))
        assert _near_line(xy, domain) == each


def test_the_depth_grid_is_every_other_pixel():
    rng = np.random.default_rng(8)
    full = rng.integers(0, 65536, (61, 84), dtype=np.uint16)
    for depth in (full, full[:, 1:81], full[:, :83], full[1::3], full.astype(">u2"),
                  np.asfortranarray(full)):
        for step in (1, 2, 3):
            got = seg._grid(depth, step)
            assert got.flags.c_contiguous and got.dtype == depth.dtype
            assert np.array_equal(got, depth[::step, ::step])


def test_the_quick_all_there_test_changes_no_split(monkeypatch):
    merge = importlib.import_module("likeme.perception.merge")
    rng = np.random.default_rng(9)
    quick = 0
    for _ in range(300):
        blobs, priors = [], []
        for _ in range(int(rng.integers(1, 4))):
            centre = rng.uniform(-0.4, 0.4, 2)
            n = int(rng.integers(30, 400))
            pts = np.column_stack([rng.normal(centre, 0.02, (n, 2)), rng.uniform(0, 0.05, n)])
            blobs.append(seg.Blob(u=rng.integers(0, 640, n), v=rng.integers(0, 480, n),
                                  points=pts.astype(np.float32)))
            for _ in range(int(rng.integers(1, 3))):
                priors.append(merge.Prior(xy=tuple(centre + rng.normal(0, 0.03, 2))))
        out = merge.split_merged(blobs, priors)
        quick += merge._enough_near(blobs, np.array([p.xy for p in priors]), merge.REACH)
        with monkeypatch.context() as m:
            m.setattr(merge, "_enough_near", lambda *a: False)
            full = merge.split_merged(blobs, priors)
        assert [(b.u.tobytes(), b.points.tobytes()) for b in out] == \
            [(b.u.tobytes(), b.points.tobytes()) for b in full]
    assert 30 < quick < 270   # both ways taken


def test_detections_made_without_init_are_the_dataclasss():
    from dataclasses import fields

    from likeme.perception.state import Detection

    blob = seg.Blob(u=np.arange(40), v=np.arange(40) // 4,
                    points=np.random.default_rng(10).normal(0, 0.02, (40, 3)).astype(np.float32))
    (fast,) = describe_blobs([blob], domain=load_domain(None),
                             colors=[np.full((5, 3), 120, np.uint8)])
    made = Detection(**{f.name: getattr(fast, f.name) for f in fields(Detection)})
    assert fast == made and hash(fast) == hash(made) and repr(fast) == repr(made)
    assert list(vars(fast)) == [f.name for f in fields(Detection)] and vars(fast) == vars(made)


def test_the_hand_worked_out_in_its_box_is_the_whole_grids():
    from likeme.perception.hand import find_hands

    rng = np.random.default_rng(11)
    for _ in range(60):
        fg = _mask(rng)
        skin = fg & (rng.uniform(size=fg.shape) < rng.uniform(0.3, 1.0)).astype(np.uint8)
        outside = np.zeros(fg.shape, np.uint8)
        outside[:, :int(rng.integers(1, 40))] = 1   # hands come in from the left
        hand, _, box = find_hands(skin, fg, outside)
        assert (box is None) == (not hand.any())
        if box is None:
            continue
        ys, xs = np.nonzero(hand)
        assert box[0] <= xs.min() and box[1] <= ys.min() and xs.max() < box[2] and \
            ys.max() < box[3]
        whole = cv2.subtract(fg, cv2.dilate(hand.view(np.uint8), seg._FRINGE))
        assert np.array_equal(seg._without_hand(fg, hand, box), whole)
