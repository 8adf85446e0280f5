"""The reader contract, fuzzed: every reader of a user file -- experience logs (learn's
stream, the exploration log, the run cache), counts CSV, model files, camera.json,
times.txt, PNG frames and domain files (both loaders) -- given a damaged or hostile file
returns a result or raises a LikemeError, never another exception, within bounded time
(hypothesis' deadline) and bounded memory (traced peak per call).

Inputs are valid files mutated at random: bytes flipped, inserted, deleted, truncated,
duplicated; numbers replaced by hostile ones (huge, negative, NaN, fractions, other
types); brackets nested past the parser's recursion limit; a byte-order mark; PNG chunk
CRCs recomputed so that damage reaches the decoder.

Quick suite: FUZZ_EXAMPLES cases per reader (default 50). A longer run:
``LIKEME_FUZZ_EXAMPLES=5000 .venv/bin/python -m pytest tests/test_fuzz_readers.py``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
import tracemalloc
import zlib
from datetime import timedelta
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from likeme.base.errors import LikemeError
from likeme.core import Domain, learn, load_model
from likeme.core.learning.experience import MAX_COUNT, count_log, read_counts
from likeme.experiments.cache import RunCache
from likeme.loops.explore.log import LogWriter, read_log
from likeme.perception import Frame, load_recording, save_recording
from likeme.perception.frames import Camera, look_at
from likeme.perception.recording import read_frame
from likeme.spec import load_domain

FUZZ_EXAMPLES = int(os.environ.get("LIKEME_FUZZ_EXAMPLES", "50"))
#: Largest traced allocation peak one reader call may reach on these small inputs [bytes].
MEMORY_BOUND = 256 << 20
#: Longest one reader call may take on these small inputs: a hang, not a slow machine (one
#: call takes about 1 s alone; a shared 2-core machine under load made 5 s flicker) [s].
HANG_BOUND = timedelta(seconds=30)
FUZZ = settings(max_examples=FUZZ_EXAMPLES, deadline=HANG_BOUND, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

HOSTILE = [b"1e999", b"-1", b"-0", b"1.5", b"NaN", b"Infinity", b"9" * 40, b"9" * 5000,
           str(MAX_COUNT + 1).encode(), b"true", b"null", b'"x"', b"[]", b"{}",
           b"[" * 5000 + b"]" * 5000, b'"\\ud800"', b"\xff\xfe", b"\x00", b"\r", b"\n",
           b'"' + b"a" * 70000 + b'"']

# ---------------------------------------------------------------- mutations
_op = st.one_of(
    st.tuples(st.just("flip"), st.integers(0, 1 << 20), st.integers(0, 255)),
    st.tuples(st.just("insert"), st.integers(0, 1 << 20), st.binary(min_size=1, max_size=8)),
    st.tuples(st.just("delete"), st.integers(0, 1 << 20), st.integers(1, 64)),
    st.tuples(st.just("truncate"), st.integers(0, 1 << 20)),
    st.tuples(st.just("dup"), st.integers(0, 1 << 20), st.integers(1, 256)),
    st.tuples(st.just("token"), st.integers(0, 1 << 20), st.sampled_from(HOSTILE)),
    st.tuples(st.just("bom"),),
)
mutations = st.lists(_op, min_size=1, max_size=4)
_TOKEN = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?|\"[^\"]*\"")


def mutate(data: bytes, ops) -> bytes:
    for op in ops:
        kind, n = op[0], len(data)
        pos = op[1] % (n + 1) if len(op) > 1 else 0
        if kind == "flip" and n:
            data = data[:pos % n] + bytes([op[2]]) + data[pos % n + 1:]
        elif kind == "insert":
            data = data[:pos] + op[2] + data[pos:]
        elif kind == "delete":
            data = data[:pos] + data[pos + op[2]:]
        elif kind == "truncate":
            data = data[:pos]
        elif kind == "dup":
            data = data[:pos] + data[pos:pos + op[2]] + data[pos:]
        elif kind == "token":
            tokens = list(_TOKEN.finditer(data))
            if tokens:
                m = tokens[op[1] % len(tokens)]
                data = data[:m.start()] + op[2] + data[m.end():]
        elif kind == "bom":
            data = b"\xef\xbb\xbf" + data
    return data


def contract(call, *args, **kwargs):
    """Run a reader: a result or a LikemeError (returned), never another exception,
    within MEMORY_BOUND of traced allocations."""
    tracemalloc.start()
    tracemalloc.reset_peak()
    try:
        return call(*args, **kwargs)
    except LikemeError as exc:
        assert "\n" not in str(exc), str(exc)  # one line
        return exc
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert peak < MEMORY_BOUND, f"{call.__name__} peaked at {peak} bytes"


# ---------------------------------------------------------------- valid inputs
@pytest.fixture(scope="module")
def work():
    folder = Path(tempfile.mkdtemp(prefix="likeme-fuzz-"))
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


DOMAIN = Domain.default()
_REC = {"kind": "pear", "state": "left", "action": "push_right", "next_state": "right",
        "true_state": "right", "completed": True, "reason": None, "seed": 7,
        "sim_seconds": 1.5, "wall_seconds": 0.1}
LOG = b"".join(json.dumps({**_REC, "trial": t}).encode() + b"\n" for t in range(4))
CACHE = b"".join(json.dumps({"key": ["robot", "pear", t], "value": {"s": "left"}}).encode()
                 + b"\n" for t in range(3))
CSV = b"kind,state,action,next_state,count\npear,left,push_left,left,10\n" \
      b"lemon,right,place_off_table,off_table,7\nchicken,left,push_right,right,3\n"
CAMERA = look_at((0.0, -0.9, 0.9), (0.0, 0.0, 0.0), width=64, height=48, fx=60, fy=60)
TOML = b'states = ["a", "b"]\nactions = ["push_a", "push_b"]\nkinds = ["pear"]\n' \
       b'start_states = ["a"]\n[goals]\nto_a = "a"\nto_b = "b"\n'


def _write(work: Path, name: str, data: bytes) -> Path:
    path = work / name
    path.write_bytes(data)
    return path


def _check_counts(result):
    if isinstance(result, np.ndarray):
        assert result.dtype == np.int64 and result.shape == DOMAIN.shape
        assert (result >= 0).all() and int(result.sum()) <= MAX_COUNT


# ---------------------------------------------------------------- the readers
@FUZZ
@given(ops=mutations)
def test_experience_log_stream(work, ops):
    path = _write(work, "log.jsonl", mutate(LOG, ops))
    _check_counts(contract(count_log, path, DOMAIN))
    contract(learn, path)


def _open_and_close(cls, path: Path) -> None:
    opened = contract(cls, path)
    if isinstance(opened, cls):
        opened.close()


@FUZZ
@given(ops=mutations)
def test_exploration_log_readers_and_writer(work, ops):
    path = _write(work, "explore.jsonl", mutate(LOG, ops))
    contract(read_log, path)
    _open_and_close(LogWriter, path)


@FUZZ
@given(ops=mutations)
def test_run_cache(work, ops):
    _open_and_close(RunCache, _write(work, "runs.jsonl", mutate(CACHE, ops)))


@FUZZ
@given(ops=mutations)
def test_counts_csv(work, ops):
    _check_counts(contract(read_counts, _write(work, "c.csv", mutate(CSV, ops)), DOMAIN))


@pytest.fixture(scope="module")
def model_bytes():
    return json.dumps(learn("gambit").to_dict()).encode()


@FUZZ
@given(ops=mutations)
def test_model_file(work, model_bytes, ops):
    contract(load_model, _write(work, "m.json", mutate(model_bytes, ops)))


@FUZZ
@given(ops=mutations)
def test_camera_json(work, ops):
    raw = json.dumps(CAMERA.to_json()).encode()
    contract(Camera.load, _write(work, "camera.json", mutate(raw, ops)))


@pytest.fixture(scope="module")
def recording(work):
    frame = Frame(color=np.full((48, 64, 3), 90, np.uint8),
                  depth=np.full((48, 64), 900, np.uint16))
    frames = [Frame(frame.color, frame.depth, time=i / 30) for i in range(2)]
    return save_recording(work / "rec", CAMERA, frame, frames)


@FUZZ
@given(ops=mutations)
def test_times_txt(recording, ops):
    (recording / "times.txt").write_bytes(mutate(b"0.000000\n0.033333\n", ops))
    contract(load_recording, recording)


def _fix_crcs(data: bytes) -> bytes:
    out, pos = bytearray(data[:8]), 8
    while pos + 12 <= len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        end = pos + 12 + length
        if end > len(data):
            break
        body = data[pos + 4:end - 4]
        out += data[pos:pos + 4] + body + zlib.crc32(body).to_bytes(4, "big")
        pos = end
    return bytes(out + data[pos:])


@FUZZ
@given(ops=mutations, which=st.sampled_from(["color", "depth"]), fix=st.booleans())
def test_png_frames(work, ops, which, fix):
    color = cv2.imencode(".png", np.full((48, 64, 3), 90, np.uint8))[1].tobytes()
    depth = cv2.imencode(".png", np.full((48, 64), 900, np.uint16))[1].tobytes()
    files = {"color": color, "depth": depth}
    files[which] = mutate(files[which], ops)
    if fix:
        files[which] = _fix_crcs(files[which])
    paths = [_write(work, f"f.{k}.png", files[k]) for k in ("color", "depth")]
    contract(read_frame, *paths, camera=CAMERA)
    contract(read_frame, *paths)


@pytest.fixture(scope="module")
def paper_toml():
    from importlib import resources

    return resources.files("likeme").joinpath("data/domains/paper.toml").read_bytes()


@FUZZ
@given(ops=mutations, base=st.sampled_from(["names", "paper"]))
def test_domain_files(work, paper_toml, ops, base):
    data = mutate(TOML if base == "names" else paper_toml, ops)
    path = _write(work, "domain.toml", data)
    contract(Domain.from_toml, path)
    contract(load_domain, path)
