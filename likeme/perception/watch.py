"""A demonstration's frames -> per object: initial state, final state, place or push.

Each usable frame is segmented (``segment``), its blobs split where they hold objects that
were apart (``merge``), described (``state``) and tracked (``track``); what the tracks
show is read by ``likeme.perception.reading`` (states, motion, confidence, uncertain).

Before the hand arrives, a blob whose height profile dips between two peaks, or that
holds two coherent colours, is two touching objects (``merge.split_touching``); once
tracked, their priors keep them apart. A skin-coloured object (more than half of its
pixels in the skin band before the hand arrived) is kept out of the hand while it touches
it (``likeme.perception.hand.Keep``: a disc of its size at rest around where it was last
seen, moved with the hand's tip once the tip touches it -- within TIP_TOUCH of its rim --
since what the hand pushes or holds moves with it; but no longer than KEEP_LOST frames
after the object was last seen: one pushed over the edge does not go on with the hand,
whose withdrawing fingers would be carved out as the object). The tracker is told where the hand
is, so that only an object the hand reached (or whose place is empty) can be found
elsewhere (``likeme.perception.track``).

Warnings (``Watch.warnings``): no hand was seen in any frame (nothing was demonstrated,
or the skin model does not fit this camera), and colours that look channel-swapped (no
skin, but the arm crossing the table edge is skin-coloured with red and blue swapped: an
RGB image written as BGR). Frames that cannot be used (no depth readings, unreadable or
malformed files) are skipped and counted; a folder with no usable frame is an error.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Iterable
from typing import Any

import numpy as np

from likeme.base.errors import CameraError, FrameError
from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame
from likeme.perception.merge import split_merged, split_touching
from likeme.perception.reading import Eyes, ObjectTrack, Watch, summarise
from likeme.perception.recording import Recording
from likeme.perception.segment import Blob, Keep, Segmentation, segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import describe_blobs
from likeme.perception.table_grid import table_geometry
from likeme.perception.track import Tracker
from likeme.spec import Disc, DomainSpec, load_domain

__all__ = ["ObjectTrack", "Watch", "watch", "recording_background", "LIFT_THRESHOLD",
           "MOVE_THRESHOLD"]

LIFT_THRESHOLD = 0.03  # [m]
MOVE_THRESHOLD = 0.05  # [m]
EDGE_MARGIN = 0.08     # [m]
SKIN_OBJECT = 0.5      # share of an object's pixels in the skin band that make it skin-like
KEEP_MARGIN = 0.012    # [m] a skin-like object's keep disc: half its length + this
KEEP_ABOVE = 0.015     # [m] ... and up to this above its resting top
TIP_TOUCH = 0.05       # [m] a hand tip this near an object's rim touches it (the disc follows)
KEEP_LOST = 2          # [frames] a disc follows the tip no longer than this after the object
SWAPPED_FRAMES = 2     # frames whose arm is skin only with red and blue swapped: a warning
OCCUPIED_PX = 2        # [grid px] half-window looked at for "something stands there"
OCCUPIED_Z = 0.03      # [m] height of the point looked at (an object's middle)
COLOR_SAMPLE = 64     # pixels of a blob whose colours give its chroma (a mean: 64 suffice)
_ARM_PIXELS = 40       # [grid px] foreground past the table edge that can be an arm


def watch(frames: Iterable[Frame] | Recording, *, camera: Camera | None = None,
          background: Background | None = None, skin: SkinModel | None = None,
          lift_threshold: float = LIFT_THRESHOLD, move_threshold: float = MOVE_THRESHOLD,
          min_lift_frames: int = 2, edge_margin: float = EDGE_MARGIN, gate: float = 0.2,
          step: int = 2, domain: DomainSpec | None = None) -> Watch:
    """Watch a demonstration. With a Recording, camera and background default to its own.
    domain: whose states and motions to report (None: the paper's)."""
    if isinstance(frames, Recording):
        camera = camera or frames.camera
        background = background or recording_background(frames)
    if camera is None or background is None:
        raise FrameError("watch: camera and background are required for plain frame lists")
    skin = SkinModel.for_camera(camera.extra) if skin is None else skin
    domain = load_domain(None) if domain is None else domain
    check_table_radius(camera, domain)
    tracker = Tracker(max_objects=camera.max_objects, gate=gate)
    eyes = Eyes()
    skipped: list[tuple[int, str]] = []
    for index, frame, problem in _frames(frames):
        if problem is None:
            try:
                _look(index, frame, camera, background, skin, step, tracker, eyes,
                      _where(frames, index), domain)
            except FrameError as exc:
                problem = str(exc)
        if problem is not None:
            skipped.append((index, problem))
    if not tracker.frames:
        if isinstance(frames, Recording) and not len(frames):
            raise FrameError(f"{frames.folder}: no frames (a recording needs 000000.color.png "
                             "+ 000000.depth.png and onwards)")
        first = skipped[0][1] if skipped else "no frames"
        raise FrameError(f"watch: no usable frame ({len(skipped)} skipped; first: {first})")
    objects = tuple(summarise(t, tracker.objects, tracker.frames, eyes, domain, lift_threshold,
                               move_threshold, min_lift_frames, edge_margin)
                    for t in tracker.objects)
    return Watch(objects=objects, frames_used=len(tracker.frames),
                 frames_skipped=len(skipped), skipped=tuple(skipped),
                 hand_frames=len(eyes.hands), warnings=_warnings(eyes, len(tracker.frames)))


def _look(index: int, frame: Frame, camera: Camera, background: Background,
          skin: SkinModel, step: int, tracker: Tracker, eyes: Eyes, where: str,
          domain: DomainSpec) -> None:
    """Segment one frame (keeping skin-like objects out of the hand), detect, track."""
    keep = [Keep(t.last.centroid, t.tags["size"] / 2 + KEEP_MARGIN,
                 t.tags["rest"] + KEEP_ABOVE, follow=t.tags.get("tip"))
            for t in tracker.objects if t.tags.get("skin")]
    seg = segment(frame, camera=camera, background=background, skin=skin, step=step,
                  keep=keep, where=where, table=domain.table)
    priors = tracker.priors()
    blobs = split_merged(seg.blobs, priors, colors=lambda b: frame.color[b.v, b.u],
                         step=step) if len(priors) >= 2 else seg.blobs
    hand = seg.has_hand
    if not eyes.hands and not hand and len(blobs) < camera.max_objects:
        blobs = sorted((p for b in blobs for p in split_touching(b, frame.color[b.v, b.u])),
                       key=lambda b: -len(b.u))
    blobs = blobs[:camera.max_objects]
    dets = describe_blobs(blobs, domain=domain, step=step,
                          colors=[_colors(frame, b) for b in blobs])
    eyes.occupied = _occupancy(seg, camera, step)
    if not eyes.hands and not hand and tracker.frames and len(dets) > len(tracker.objects):
        tracker.restart(index, dets)   # the scene before the hand, better separated
    else:
        tracker.update(index, dets, occupied=eyes.occupied, hand=seg.hand_points)
    if hand:
        eyes.hands[index] = seg.hand_points.astype(np.float32)
        eyes.tips[index] = seg.tip
    elif _looks_swapped(seg, frame, camera, skin, step):
        eyes.swapped += 1
    for t in tracker.tracks:
        if t.tags.get("skin") and index in t.seen:   # the tip, if the hand touches it
            near = seg.tip is not None and math.dist(seg.tip, t.last.centroid) <= \
                t.tags["size"] / 2 + TIP_TOUCH
            t.tags["tip"] = seg.tip if near else None
        elif t.tags.get("skin") and \
                len(tracker.frames) - bisect_right(tracker.frames, max(t.seen)) > KEEP_LOST:
            t.tags["tip"] = None    # lost for long: the disc stays where it was last seen
        if "skin" not in t.tags and index in t.seen:
            k = next(k for k, d in enumerate(dets) if d is t.seen[index])
            b = blobs[k]
            share = float(seg.skin[b.v // step, b.u // step].mean())
            t.tags["skin"] = share > SKIN_OBJECT and not hand
            t.tags["rest"] = t.seen[index].height
            t.tags["size"] = max(t.seen[index].size)


def _colors(frame: Frame, blob: Blob) -> np.ndarray:
    """RGB (n, 3) of at most COLOR_SAMPLE of the blob's pixels, evenly drawn."""
    k = max(1, -(-len(blob.u) // COLOR_SAMPLE))
    return frame.color[blob.v[::k], blob.u[::k]]


def _occupancy(seg: Segmentation, camera: Camera, step: int):
    """occupied(xy): foreground within OCCUPIED_PX grid pixels of table point xy's image."""
    def occupied(xy: tuple[float, float]) -> bool:
        uv = camera.table_to_pixels(np.array([[xy[0], xy[1], OCCUPIED_Z]]))[0]
        if not np.all(np.isfinite(uv)):
            return False
        c, r = int(uv[0]) // step, int(uv[1]) // step
        h, w = seg.foreground.shape
        r0, r1 = max(r - OCCUPIED_PX, 0), min(r + OCCUPIED_PX + 1, h)
        c0, c1 = max(c - OCCUPIED_PX, 0), min(c + OCCUPIED_PX + 1, w)
        return bool(r1 > r0 and c1 > c0 and seg.foreground[r0:r1, c0:c1].mean() > 0.5)
    return occupied


def _looks_swapped(seg: Segmentation, frame: Frame, camera: Camera, skin: SkinModel,
                   step: int) -> bool:
    """No hand, but foreground crossing the table edge that is skin once red and blue
    are swapped (an arm in a BGR image)."""
    outside = table_geometry(camera, step).outside.view(bool)   # (0/1 uint8: no copy)
    arm = seg.foreground & outside
    idx = np.flatnonzero(arm)
    if len(idx) < _ARM_PIXELS or not 0.5 > seg.skin[arm].mean():  # (seg.skin: these colours'
        return False                                              # skin test, made already)
    vs, us = np.divmod(idx, outside.shape[1])
    colors = frame.color[vs * step, us * step]
    return bool(skin.classify(colors[:, ::-1]).mean() > 0.5)


def _warnings(eyes: Eyes, used: int) -> tuple[str, ...]:
    out = []
    if not eyes.hands:
        out.append(f"no hand was seen in any of the {used} usable frames (was anything "
                   "demonstrated? does the skin model fit this camera?)")
    if eyes.swapped >= SWAPPED_FRAMES:
        out.append(f"colours look channel-swapped in {eyes.swapped} frames (no skin, but the "
                   "arm is skin-coloured with red and blue swapped: an RGB image written "
                   "as BGR?)")
    return tuple(out)


def recording_background(recording: Recording, *, tolerance_mm: float = 15.0) -> Background:
    """The recording's background (its empty table), its problems named by its file."""
    try:
        return Background.from_frames([recording.background], tolerance_mm=tolerance_mm)
    except FrameError as exc:
        where = recording.folder / "background.depth.png"
        raise FrameError(f"{where}: {str(exc).removeprefix('background: ')}") from None


def _frames(frames: Iterable[Frame] | Recording):
    if isinstance(frames, Recording):
        for i in range(len(frames)):
            try:
                yield i, frames[i], None
            except FrameError as exc:
                yield i, None, str(exc)
    else:
        for i, frame in enumerate(frames):
            yield i, frame, None


def _where(frames: Any, index: int) -> str:
    if isinstance(frames, Recording):
        return str(frames.paths[index][1])
    return f"frame {index}"


#: How far a camera's ``table_radius`` may be from a non-round table's own radius [m]
#: (a rounding of the written value, no more).
RADIUS_TOLERANCE = 1e-3


def check_table_radius(camera: Camera, domain: DomainSpec) -> None:
    """CameraError when the camera's ``table_radius`` claims a round table of another size
    than the domain's table, which is not round: perception takes the table's outline from
    the domain's ``[table]``, so the radius would mean nothing. (On a round table the domain's
    disc is the outline too; ``table_radius`` is what a camera without a domain uses.)"""
    table = domain.table
    if table is None or isinstance(table.outline, Disc):
        return
    if abs(camera.table_radius - table.radius) > RADIUS_TOLERANCE:
        shape = type(table.outline).__name__.lower()
        raise CameraError(f"camera: table_radius = {camera.table_radius:g} m describes a round "
                          f"table, but the domain's table ({domain.source}) is a {shape}, whose "
                          "outline perception takes from the domain's [table]; set table_radius "
                          f"to {table.radius:.4g} (its largest distance from the table origin to "
                          "the edge) or leave the camera's file as likeme writes it")
