"""Looking at the table again: which named object is where, from one RGB-D frame.

The loops that act on several objects (the tidy loop, exploration with distractors) must
know, after each action, where every object is -- through the robot's camera, not its
ground truth. :class:`TableView` keeps the identity of the named objects across frames:

    view = TableView(robot, kinds={"a": "pear", "b": "lemon"}, appearance=looks)
    first = view.look(hints=believed)   # believed: name -> state, e.g. the scene's initial
    robot.act("a", action)              # any action of the domain
    after = view.look(moved={"a"})
    after.states["a"], after.objects["a"].kind, after.objects["a"].kind_p

Each look segments the frame (``likeme.perception``: background, skin, the table's
outline; touching objects split at the objects' last positions), describes every blob
(its centroid, so its state by ``DomainSpec.state_of``) and, with an appearance model, its
colour and size. Blobs are then assigned to objects by the cheapest assignment (Hungarian,
``scipy.optimize.linear_sum_assignment``) of a cost that adds:

- how unlike the object's kind the blob looks: the mean squared z-score of its features
  under the kind's Gaussian (with an appearance model);
- for an object that should not have moved (not in ``moved``) and was seen before, how
  far the blob is from where it was, in ``MATCH_RADIUS`` units, squared;
- for an object whose position is not known (not seen before, or hidden at the last
  look), ``STATE_MISMATCH`` when the blob is not in the state hinted or last believed.

Blobs are split first where touching objects merged: at the objects' last positions
(``merge.split_merged``), and, at the first look, when fewer blobs are seen than objects
are hinted on the table, by the height dip or the two colours where they meet
(``merge.split_touching``).

An object may also be left unseen at ``UNSEEN_COST``. One that may have moved and is
left unseen while a blob is matched to no object is that blob, however unlike its kind
it looks (two objects that came to rest touching merge into one blob of mixed colour);
with no blob left over, it is in the domain's state outside the table (the camera masks
everything beyond the table's edge), or, in a domain without one, unknown (``None``: the
caller falls back to what the action reported). One that should not have moved keeps
the state it was last believed in (hidden or merged with another, not gone).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from likeme.perception.appearance import AppearanceModel, KindGuess, appearance_features
from likeme.perception.background import Background
from likeme.perception.frames import Frame
from likeme.perception.merge import split_merged, split_touching
from likeme.perception.segment import segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import Detection, describe_blob
from likeme.robot import Robot

__all__ = ["TableView", "Look", "Sighting", "has_camera", "MATCH_RADIUS", "UNSEEN_COST",
           "MOVED_UNSEEN_COST", "STATE_MISMATCH"]

#: A blob this far from where an unmoved object was costs 1 (as much as a kind's mean
#: squared z-score of 1) [m]: half the objects' spacing on the paper's table.
MATCH_RADIUS = 0.08
#: The cost of leaving an object unseen: an unmoved object more than two match radii
#: away, or a blob two standard deviations off the kind's looks on every feature.
UNSEEN_COST = 4.0
#: The cost of leaving an object that may have moved unseen: less than an unmoved one's,
#: so that it never takes a blob from an object that stayed where it was (its own costs
#: nothing for position); a blob left over is given to it afterwards (see the module).
MOVED_UNSEEN_COST = UNSEEN_COST / 2
#: The cost of sighting an object whose position is not known (never seen, or hidden at
#: the last look) outside the state it is believed to be in: more than leaving it unseen.
STATE_MISMATCH = 9.0
_FORBIDDEN = 1e9  # an assignment that must not happen (another object's "unseen" slot)


def has_camera(robot: Robot) -> bool:
    """Whether ``robot`` offers frames (``observe`` and ``observe_background``)."""
    return all(callable(getattr(robot, m, None)) for m in ("observe", "observe_background"))


@dataclass(frozen=True)
class Sighting:
    """One object as the camera saw it: its ``state``, ``centroid`` (x, y) [m] (None when
    not seen), and the appearance model's ``kind`` guess with its probability ``kind_p``
    and ``ambiguous`` flag (None without a model or when not seen)."""

    state: str | None
    centroid: tuple[float, float] | None
    kind: str | None = None
    kind_p: float | None = None
    ambiguous: bool | None = None

    @property
    def seen(self) -> bool:
        return self.centroid is not None


@dataclass(frozen=True)
class Look:
    """One look: ``objects`` name -> Sighting; ``extra``: blobs matched to no object."""

    objects: Mapping[str, Sighting]
    extra: int

    @property
    def states(self) -> dict[str, str | None]:
        return {n: s.state for n, s in self.objects.items()}


class TableView:
    """The named objects ``kinds`` (name -> kind) on ``robot``'s table, followed from frame
    to frame (see the module). The empty-table background is taken once, here."""

    def __init__(self, robot: Robot, *, kinds: Mapping[str, str],
                 appearance: AppearanceModel | None = None) -> None:
        self.robot = robot
        self.kinds = dict(kinds)
        self.appearance = appearance
        self.background = Background.from_frames([robot.observe_background()])
        self.where_: dict[str, tuple[float, float]] = {}
        self.believed_: dict[str, str | None] = {}

    def look(self, *, moved: Collection[str] = (), hints: Mapping[str, str] | None = None,
             frame: Frame | None = None) -> Look:
        """Where every object is now. ``moved``: the objects that may have moved since
        the last look (the one acted on); ``hints``: states believed for objects not seen
        before; ``frame``: the robot's frame to read (default: a new one)."""
        spec = self.robot.domain
        frame = self.robot.observe() if frame is None else frame
        camera = self.robot.camera
        seg = segment(frame, camera=camera, background=self.background,
                      skin=SkinModel.for_camera(camera.extra), table=spec.table)
        priors = list(self.where_.values())
        blobs = split_merged(seg.blobs, priors) if len(priors) >= 2 else list(seg.blobs)
        if not self.where_ and len(blobs) < self._on_table(hints or {}):
            blobs = [p for b in blobs for p in split_touching(b, frame.color[b.v, b.u])]
        dets = [describe_blob(b, domain=spec) for b in blobs]
        feats = [appearance_features(b, d, frame) for b, d in zip(blobs, dets, strict=True)]
        names = list(self.kinds)
        believed = {n: s for n, s in self.believed_.items() if s is not None and n not in moved}
        cost = self._costs(names, dets, feats, set(moved), {**believed, **(hints or {})})
        rows, cols = linear_sum_assignment(cost)
        cols = _leftovers(cols, cost, [n in moved for n in names], len(dets))
        out: dict[str, Sighting] = {}
        used = 0
        for i, j in zip(rows, cols, strict=True):
            name = names[i]
            if j < len(dets):
                used += 1
                out[name] = self._sighting(dets[j], feats[j])
                self.where_[name] = dets[j].centroid
            else:
                out[name] = Sighting(state=self._unseen(name, moved, hints), centroid=None)
                self.where_.pop(name, None)
            self.believed_[name] = out[name].state
        return Look(objects={n: out[n] for n in names}, extra=len(dets) - used)

    def _on_table(self, hints: Mapping[str, str]) -> int:
        regions = self.robot.domain.regions
        return sum(s in regions and regions[s].on_table for s in hints.values())

    def _unseen(self, name: str, moved: Collection[str],
                hints: Mapping[str, str] | None) -> str | None:
        outside = self.robot.domain.outside_state
        if name in moved:
            return outside
        if name in self.believed_:
            return self.believed_[name]
        return (hints or {}).get(name, outside)

    def _sighting(self, det: Detection, x: np.ndarray) -> Sighting:
        if self.appearance is None:
            return Sighting(state=det.state, centroid=det.centroid)
        g: KindGuess = self.appearance.guess(x)
        return Sighting(state=det.state, centroid=det.centroid, kind=g.kind,
                        kind_p=round(g.p, 4), ambiguous=g.ambiguous)

    def _costs(self, names: list[str], dets: list[Detection], feats: list[np.ndarray],
               moved: set[str], hints: dict[str, str]) -> np.ndarray:
        """(n_objects, n_blobs + n_objects): blob costs, then each object's unseen slot."""
        n, m = len(names), len(dets)
        cost = np.full((n, m + n), _FORBIDDEN)
        cost[np.arange(n), m + np.arange(n)] = [MOVED_UNSEEN_COST if x in moved else UNSEEN_COST
                                                for x in names]
        if not m:
            return cost
        centroids = np.array([d.centroid for d in dets], dtype=float)
        states = [d.state for d in dets]
        look = self._looks(names, np.stack(feats)) if self.appearance is not None else None
        for i, name in enumerate(names):
            row = np.zeros(m) if look is None else look[i]
            if name in self.where_ and name not in moved:
                d = np.hypot(*(centroids - np.asarray(self.where_[name])).T)
                row = row + (d / MATCH_RADIUS) ** 2
            elif name not in self.where_ and name in hints:
                row = row + STATE_MISMATCH * np.array([s != hints[name] for s in states])
            cost[i, :m] = row
        return cost

    def _looks(self, names: list[str], x: np.ndarray) -> np.ndarray:
        """(n_objects, n_blobs) mean squared z-score of each blob under each object's kind."""
        model = self.appearance
        assert model is not None
        kinds = tuple(model.kinds)
        k = np.array([kinds.index(self.kinds[n]) for n in names])
        return model.squared_z(x)[:, k].mean(axis=-1).T  # (n_blobs, n_objects), transposed


def _leftovers(cols: np.ndarray, cost: np.ndarray, moved: list[bool], m: int) -> np.ndarray:
    """Give each unseen moved object the cheapest blob matched to no object, if any."""
    cols = cols.copy()
    free = set(range(m)) - {int(j) for j in cols if j < m}
    for i in np.argsort([cost[i, cols[i]] for i in range(len(cols))]):
        if moved[i] and cols[i] >= m and free:
            j = min(free, key=lambda b: cost[i, b])
            cols[i] = j
            free.discard(j)
    return cols
