"""Multi-move recordings: watch lists every move in order, names each object's kind by
its appearance (fitted from the robot's own frames), and says when it cannot tell."""

from __future__ import annotations

import numpy as np
import pytest

from likeme.core.tidying.scene import Scene
from likeme.loops.explore.appearance_trials import collect_appearance, fit_appearance
from likeme.perception import load_recording, save_recording
from likeme.perception.appearance import AppearanceModel
from likeme.perception.scene_watch import join_demonstrations, watch_scene
from likeme.testing import ScriptedRobot

ROBOT = ScriptedRobot()
DOM = ROBOT.domain.domain
PEAR, LEMON, CHICKEN = DOM.kinds
A, B, OUT = DOM.states


@pytest.fixture(scope="module")
def appearance():
    return fit_appearance(ScriptedRobot(), trials=3, seed=1)


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """Three objects; the human moves the lemon to A, then the pear out (OUT)."""
    human = ScriptedRobot()
    human.reset({"p": (PEAR, B), "l": (LEMON, B), "c": (CHICKEN, A)}, seed=3)
    background = human.observe_background()
    parts = [human.demonstrate("l", motion="place", target=A),
             human.demonstrate("p", motion="place", target=OUT)]
    frames = join_demonstrations(parts)
    assert all(b.time > a.time for a, b in zip(frames, frames[1:], strict=False))
    folder = save_recording(tmp_path_factory.mktemp("moves") / "rec", human.camera,
                            background, frames)
    return load_recording(folder), len(parts[0])


def test_watch_lists_every_move_in_order_with_kinds(recording, appearance) -> None:
    rec, first_part = recording
    seen = watch_scene(rec, appearance=appearance)
    kinds = {o.guess.kind for o in seen.objects}
    assert kinds == {PEAR, LEMON, CHICKEN}
    moves = [(o.guess.kind, o.track.initial, o.end, o.motion) for o in seen.moves]
    assert moves == [(LEMON, B, A, "place"), (PEAR, B, OUT, "place")]
    assert seen.moves[0].moved_at < first_part <= seen.moves[1].moved_at
    assert all(o.guess.p > 0.99 and not o.guess.ambiguous for o in seen.objects)
    scene = Scene.from_dict(DOM, seen.to_scene())
    assert sorted((o.kind, o.initial, o.final) for o in scene.objects) == sorted(
        [(LEMON, B, A), (PEAR, B, OUT), (CHICKEN, A, A)])


def test_kinds_unknown_without_appearance(recording) -> None:
    seen = watch_scene(recording[0])
    assert all(o.guess is None for o in seen.objects)
    with pytest.raises(Exception, match="kind unknown"):
        Scene.from_dict(DOM, seen.to_scene())


def test_kinds_that_look_alike_are_ambiguous(recording) -> None:
    samples = collect_appearance(ScriptedRobot(), trials=2, seed=2)
    labels = np.array(samples.labels)
    # The lemon's frames are also called chicken: the camera cannot tell those two apart.
    y = [*labels[labels != CHICKEN], *[CHICKEN] * int((labels == LEMON).sum())]
    x = np.concatenate([samples.features[labels != CHICKEN], samples.features[labels == LEMON]])
    look = AppearanceModel(kinds=DOM.kinds).fit(x, y)
    seen = watch_scene(recording[0], appearance=look)
    lemon = max(seen.objects, key=lambda o: min(o.guess.probs[LEMON], o.guess.probs[CHICKEN]))
    assert min(lemon.guess.probs[LEMON], lemon.guess.probs[CHICKEN]) > 0.3
    assert lemon.guess.ambiguous and lemon.guess.p < 0.7
    assert set(lemon.guess.probs) == set(DOM.kinds)
    assert lemon.name in [o.name for o in seen.ambiguous]
