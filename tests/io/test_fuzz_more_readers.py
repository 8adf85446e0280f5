"""The reader contract (see tests/test_fuzz_readers.py), fuzzed over the readers added
since: scene files, a domain's [rules] and [costs] tables, ROS bags (ROS 1 and rosbag2)
through ``import_bag``, and the logs ``export_lerobot`` takes. Each gives a result or a
LikemeError (one line), never another exception; an import or export that fails leaves
nothing at its output. Same FUZZ_EXAMPLES setting as the main fuzz suite."""

from __future__ import annotations

import itertools
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from bags import COLOR, DEPTH, INFO, write_bag
from hypothesis import given, settings
from test_fuzz_readers import FUZZ, FUZZ_EXAMPLES, contract, mutate, mutations

from likeme.base.errors import LikemeError
from likeme.base.files import load_toml
from likeme.core import Domain
from likeme.core.planning.costs import Costs
from likeme.core.tidying.rules import RuleSet
from likeme.core.tidying.scene import Scene
from likeme.perception import Frame
from likeme.perception.frames import look_at

DOMAIN = Domain.default()
PEAR, LEFT, RIGHT = DOMAIN.kinds[0], DOMAIN.states[0], DOMAIN.states[1]
SCENE = json.dumps({"objects": [{"name": "a", "kind": PEAR, "initial": LEFT, "final": RIGHT},
                                {"name": "b", "kind": DOMAIN.kinds[1], "initial": RIGHT}]})
RULES = (f'threshold = 0.8\np_act = 0.5\n[one]\ntarget = "{LEFT}"\nkinds = ["{PEAR}"]\n'
         f'prior = 2\n[two]\nmap = {{ {PEAR} = "{RIGHT}" }}\n')
COSTS = 'reward = 1.0\nask = 0.5\nfail = 0.2\nhorizon = 2\n[act]\n' + "".join(
    f"{a} = 0.1\n" for a in DOMAIN.actions[:2])
_FRESH = itertools.count()
#: A bag import per case (~20-100 ms): fewer cases by default, all with a long run.
BAGS = settings(FUZZ, max_examples=max(1, FUZZ_EXAMPLES // 3))


@pytest.fixture(scope="module")
def work():
    folder = Path(tempfile.mkdtemp(prefix="likeme-fuzz-io-"))
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


def _write(work: Path, name: str, data: bytes) -> Path:
    path = work / name
    path.write_bytes(data)
    return path


@FUZZ
@given(ops=mutations)
def test_scene_file(work, ops):
    contract(Scene.read, _write(work, "scene.json", mutate(SCENE.encode(), ops)), DOMAIN)


def _table(text: bytes, build):
    table = load_toml(text.decode("utf-8"), where="domain.toml")
    return build(table)


def _text_or_error(data: bytes) -> bytes:
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        return b""
    return data


@FUZZ
@given(ops=mutations)
def test_rules_table(ops):
    data = _text_or_error(mutate(RULES.encode(), ops))
    contract(_table, data, lambda t: RuleSet.from_dict(DOMAIN, t, where="domain.toml"))


@FUZZ
@given(ops=mutations)
def test_costs_table(ops):
    data = _text_or_error(mutate(COSTS.encode(), ops))
    contract(_table, data, lambda t: Costs.from_mapping(t, actions=DOMAIN.actions,
                                                        where="costs"))


# ---------------------------------------------------------------- ROS bags
CAMERA = look_at((0.0, -0.9, 0.9), (0.0, 0.0, 0.0), width=32, height=24, fx=30, fy=30)


@pytest.fixture(scope="module")
def bags(work):
    background = Frame(color=np.full((24, 32, 3), 90, np.uint8),
                       depth=np.full((24, 32), 900, np.uint16))
    frames = [Frame(background.color, background.depth, time=i / 10) for i in range(2)]
    ros1 = write_bag(work / "cam", CAMERA, background, frames, storage="ros1",
                     period_ns=10**8)
    ros2 = write_bag(work / "cam2", CAMERA, background, frames, period_ns=10**8)
    pose = work / "pose.json"
    CAMERA.save(pose)
    return {"ros1": ros1.read_bytes(), "ros2": ros2, "pose": pose}


def _import(bag: Path, work: Path, pose: Path) -> None:
    from likeme.io.bag_import import import_bag

    out = work / f"out{next(_FRESH)}"
    result = contract(import_bag, bag, out, color=COLOR, depth=DEPTH, info=INFO, pose=pose)
    assert out.exists() != isinstance(result, LikemeError)  # nothing left on failure
    shutil.rmtree(out, ignore_errors=True)


@BAGS
@given(ops=mutations)
def test_ros1_bag(work, bags, ops):
    _import(_write(work, "fuzz.bag", mutate(bags["ros1"], ops)), work, bags["pose"])


@BAGS
@given(ops=mutations)
def test_rosbag2_metadata(work, bags, ops):
    folder = work / "fuzz2"
    shutil.rmtree(folder, ignore_errors=True)
    shutil.copytree(bags["ros2"], folder)
    meta = folder / "metadata.yaml"
    meta.write_bytes(mutate(meta.read_bytes(), ops))
    _import(folder, work, bags["pose"])


# ---------------------------------------------------------------- LeRobot export inputs
_REC = {"kind": PEAR, "state": LEFT, "action": DOMAIN.actions[0], "next_state": RIGHT,
        "true_state": RIGHT, "completed": True, "reason": None, "seed": 7, "sim_seconds": 1.5}
LOG = b"".join(json.dumps({**_REC, "trial": t}).encode() + b"\n" for t in range(3))


@FUZZ
@given(ops=mutations)
def test_lerobot_export_of_a_log(work, ops):
    pytest.importorskip("pyarrow")
    from likeme.io.lerobot import export_lerobot

    log = _write(work, "trials.jsonl", mutate(LOG, ops))
    out = work / f"lerobot{next(_FRESH)}"
    result = contract(export_lerobot, [log], out, domain=DOMAIN, video=False)
    assert out.exists() != isinstance(result, LikemeError)
    shutil.rmtree(out, ignore_errors=True)


@pytest.mark.parametrize("field", ["header", "data"])
def test_a_ros1_record_longer_than_the_file_is_refused_before_reading(work, bags, field):
    """What the fuzz suite found: a damaged length made rosbags allocate ~900 MB."""
    from likeme.io.bag_import import import_bag
    from likeme.io.ros1_check import MAGIC
    from likeme.io.rosbag import BagError

    data = bytearray(bags["ros1"])
    at = len(MAGIC) + (0 if field == "header" else 4 + int.from_bytes(
        data[len(MAGIC):len(MAGIC) + 4], "little"))
    data[at:at + 4] = (0xFFFFFFF0).to_bytes(4, "little")
    bag = _write(work, f"long-{field}.bag", bytes(data))
    out = work / f"out-long-{field}"
    error = contract(import_bag, bag, out, color=COLOR, depth=DEPTH, info=INFO,
                     pose=bags["pose"])  # within MEMORY_BOUND
    assert isinstance(error, BagError)
    assert f"long-{field}.bag: damaged bag (the record at byte {len(MAGIC)} declares" \
        in str(error), error
    assert not out.exists()
