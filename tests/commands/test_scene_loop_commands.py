"""The multi-object loop through real subprocesses: fit-appearance on the robot's own
frames, watch --appearance --json on a multi-move recording, infer --scene on its
output, and imitate --scene finishing the job; bad inputs are one line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from likeme.perception import save_recording
from likeme.perception.scene_watch import join_demonstrations
from likeme.testing import ScriptedRobot
from tests.commands.cli_run import likeme

TIDY = Path(__file__).resolve().parents[2] / "examples" / "domains" / "tidy.toml"
ROBOT = ("--robot", "likeme.testing:ScriptedRobot", "--domain", str(TIDY))


@pytest.fixture(scope="module")
def files(tmp_path_factory, gambit_model):
    d = tmp_path_factory.mktemp("loop")
    model, looks = gambit_model, d / "looks.json"
    fit = likeme("fit-appearance", "--out", looks, "--trials", "2", *ROBOT)
    assert fit.returncode == 0, fit.stderr
    human = ScriptedRobot(domain=TIDY)
    dom = human.domain.domain
    pear, lemon, chicken = dom.kinds
    left, right, _ = dom.states
    human.reset({"p": (pear, right), "l": (lemon, right), "c": (chicken, right)}, seed=3)
    background = human.observe_background()
    frames = join_demonstrations([human.demonstrate("p", motion="place", target=left),
                                  human.demonstrate("l", motion="place", target=left)])
    rec = save_recording(d / "rec", human.camera, background, frames)
    return model, looks, rec, d


@pytest.mark.slow
def test_watch_infer_imitate_on_a_multi_move_recording(files) -> None:
    model, looks, rec, d = files
    text = likeme("watch", rec, "--appearance", looks, "--domain", TIDY)
    assert text.returncode == 0, text.stderr
    assert "move 1" in text.stdout and "move 2" in text.stdout
    done = likeme("watch", rec, "--appearance", looks, "--domain", TIDY, "--json")
    assert done.returncode == 0, done.stderr
    scene = json.loads(done.stdout)
    moves = [o for o in scene["objects"] if o["name"] in scene["moves"]]
    assert sorted(o["kind"] for o in moves) == ["lemon", "pear"]
    assert all(o["initial"] == "right" and o["final"] == "left" for o in moves)
    assert all(o["kind_p"] > 0.9 and not o["ambiguous"] for o in scene["objects"])
    path = d / "scene.json"
    path.write_text(done.stdout)
    infer = likeme("infer", model, "--scene", path, "--domain", TIDY, "--json")
    assert infer.returncode == 0, infer.stderr
    post = json.loads(infer.stdout)["rules"]
    assert max(post, key=post.get) in ("fruit_left", "all_left")
    run = likeme("imitate", model, "--scene", path, *ROBOT, "--appearance", looks, "--json")
    assert run.returncode == 0, run.stderr
    ep = json.loads(run.stdout)
    assert all(s["source"] == "camera" for s in ep["steps"])  # it looked again each time
    assert all(s["seen_kind"] == s["kind"] for s in ep["steps"] if s["what"] == "act")
    assert ep["rule"] in ("fruit_left", "all_left")
    if ep["rule"] == "all_left":  # the untouched chicken is the robot's job (or asked for)
        assert [s["name"] for s in ep["steps"]][:1] == [o["name"] for o in scene["objects"]
                                                       if o["kind"] == "chicken"]
    assert all(s["truth"] == s["seen"] for s in ep["steps"])
    told = likeme("imitate", model, "--scene", path, *ROBOT, "--rule", "all_left")
    assert told.returncode == 0, told.stderr
    assert "step 1:" in told.stdout and "request(s) for help" in told.stdout
    assert "(camera)" in told.stdout
    pear = next(o for o in moves if o["kind"] == "pear")
    pear["uncertain"] = True  # as watch marks an object resting on a region line
    doubted = d / "doubted.json"
    doubted.write_text(json.dumps(scene))
    asks = likeme("imitate", model, "--scene", doubted, *ROBOT, "--rule", "fruit_left", "--json")
    assert asks.returncode == 0, asks.stderr
    first = json.loads(asks.stdout)["steps"][0]  # asked about, though it seems in place
    assert (first["name"], first["what"], first["target"]) == (pear["name"], "ask", "left")


def test_bad_inputs_are_one_line(files) -> None:
    model, looks, rec, d = files
    unknown = likeme("watch", rec, "--domain", TIDY, "--json")
    path = d / "unknown.json"
    path.write_text(unknown.stdout)
    good = d / "good.json"
    good.write_text(json.dumps({"objects": [{"name": "a", "kind": "pear", "initial": "right",
                                             "final": "left"}]}))
    for args, words in (
            (("infer", model, "--scene", path, "--domain", TIDY), "kind unknown"),
            (("imitate", model, "--scene", good, *ROBOT, "--rule", "nope"), "nope"),
            (("watch", rec, "--appearance", d / "missing.json"), "missing.json"),
            (("fit-appearance", "--out", d / "x.json", "--trials", "0", *ROBOT), "trials")):
        proc = likeme(*args)
        assert proc.returncode == 2, (args, proc.stdout)
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0], proc.stderr
