"""Every command on a domain of other names (tests/domains/lab.toml: near/far/floor,
put_*/nudge_*, motions lift/slide, kinds cup/box) with the scripted robot, reduced sizes:
demo, learn (with the domain file a log was explored with, and a corrected one), evaluate,
infer, imitate --horizon 2 --json; bad domains are one line, exit 2."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from tests.commands.cli_run import likeme

LAB = Path(__file__).parents[1] / "domains" / "lab.toml"
ROBOT = ("--robot", "likeme.testing:ScriptedRobot", "--domain", LAB)
PAPER_WORDS = {"place", "push", "pear", "lemon", "chicken", "off_table", "Gambit",
               "simulator"}   # (left and right are also plain English: "looks right")


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("lab-demo")
    done = likeme("demo", *ROBOT, "--trials", "1", "--executions", "1", "--out", out / "d")
    assert done.returncode == 0, done.stderr
    return out / "d", done.stdout


def _one_line_error(done, *needles):
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1
    for needle in needles:
        assert needle in done.stderr, (needle, done.stderr)


@pytest.mark.slow
def test_demo_tells_the_story_in_the_domains_names(demo):
    out, text = demo
    assert "on likeme.testing:ScriptedRobot (A test lab" in text.splitlines()[0]
    assert "moves the cup near -> far by lift" in text and "by slide" in text
    assert "**Lift Demonstration**" in text and "| Box |" in text
    words = set(re.findall(r"[A-Za-z_]+", text))
    assert not words & PAPER_WORDS, words & PAPER_WORDS
    assert (out / "report.html").stat().st_size > 0 and (out / "fig5.png").stat().st_size > 0


@pytest.mark.slow
def test_learn_evaluate_infer_imitate_on_the_lab_domain(demo, tmp_path):
    out, _ = demo
    log, model = out / "explore.jsonl", tmp_path / "model.json"
    done = likeme("learn", log, "--domain", LAB, "-o", model)   # the file it was explored with
    assert done.returncode == 0, done.stderr
    assert "24 trials, 2 kinds, 3 states, 6 actions" in done.stdout
    fixed = tmp_path / "fixed.toml"   # a corrected [mimic]: one pair, the rest kept
    fixed.write_text(LAB.read_text() + '\n[mimic.slide]\nfloor = "put_floor"\n')
    relearned = tmp_path / "relearned.json"
    assert likeme("learn", log, "--domain", fixed, "-o", relearned).returncode == 0
    mimic = json.loads(relearned.read_text())["domain"]["mimic"]
    assert mimic["slide"] == {"near": "nudge_near", "far": "nudge_far", "floor": "put_floor"}
    rates = json.loads(likeme("evaluate", model, "--json").stdout)["rates"]
    assert set(rates) == {"cup", "box"} and set(rates["cup"]) == {"lift", "slide"}
    infer = json.loads(likeme("infer", model, "--kind", "box", "--from", "near", "--to", "far",
                              "--domain", LAB, "--json").stdout)
    assert infer["goal"] == "far" and infer["action"] in ("put_far", "nudge_far")
    run = likeme("imitate", model, *ROBOT, "--kind", "cup", "--from", "near", "--to", "floor",
                 "--motion", "slide", "--horizon", "2", "--json")
    assert run.returncode == 0, run.stderr
    ep = json.loads(run.stdout)
    d, first = ep["decision"], ep["steps"][0]
    assert (first["do"] == "ask") == d["ask_human"] and d["goal"] == ep["plan"]["goal"]
    assert first["do"] == "ask" or first["action"] == d["action"]


def test_bad_lab_domains_are_one_line(tmp_path):
    text = LAB.read_text()
    cases = {
        "dup.toml": (text.replace('kinds = ["cup", "box"]', 'kinds = ["cup", "box", "cup"]'),
                     ("kinds", "'cup' is listed twice")),
        "typo.toml": (text.replace('lifted = false\nskill = "nudge"', 'lifted = false\nskill = '
                                   '"nudg"'), ("motions.slide.skill", "nudg", "carry, nudge")),
        "mimic.toml": (text + '\n[mimic.slid]\nfloor = "put_floor"\n',
                       ("mimic", "'slid'", "lift, slide")),
    }
    for name, (body, needles) in cases.items():
        (tmp_path / name).write_text(body)
        _one_line_error(likeme("learn", "gambit", "--domain", tmp_path / name, "-o",
                               tmp_path / "m.json"), *needles)
    names = tmp_path / "names.toml"   # a names-only file whose actions are not the log's
    names.write_text('states = ["near", "far", "floor"]\nkinds = ["cup", "box"]\n'
                     'actions = ["carry_near", "carry_far", "carry_floor"]\n')
    log = tmp_path / "log.jsonl"
    assert likeme("explore", *ROBOT, "--trials", "1", "--kinds", "cup", "--states", "near",
                  "--log", log, "--quiet").returncode == 0
    _one_line_error(likeme("learn", log, "--domain", names, "-o", tmp_path / "m.json"),
                    "action 1 is 'put_near' in the log but 'carry_near'")
    _one_line_error(likeme("explore", *ROBOT, "--trials", "1", "--states", "floor", "--log",
                           tmp_path / "x.jsonl"), "--states floor", "unreachable", "near, far")
    unmimicked = tmp_path / "unmimicked.toml"
    unmimicked.write_text(text.replace('[actions.nudge_floor]\nskill = "nudge"\n'
                                       'target = "floor"\n', ""))
    _one_line_error(likeme("demo", "--robot", "likeme.testing:ScriptedRobot", "--domain",
                           unmimicked, "--out", tmp_path / "demo"),
                    "motion 'slide' toward 'floor'", "[mimic.slide] floor = ")
    assert not (tmp_path / "demo").exists()
