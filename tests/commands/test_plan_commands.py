"""`likeme infer` with costs and a horizon, through a real subprocess: the plan in words,
all of it in --json, costs from the domain file, and one-line errors naming the flag."""

from __future__ import annotations

import json

import numpy as np
import pytest

from likeme.core import Domain, Model
from tests.commands.cli_run import likeme

FOUR = Domain(states=["left", "centre", "right", "off_table"],
              actions=["push_left", "push_right", "push_off_table"], kinds=["box"],
              start_states=["left", "centre", "right"])


@pytest.fixture(scope="module")
def four(tmp_path_factory):
    """Pushes stop at the next region: left -> centre -> right takes two."""
    c = np.zeros(FOUR.shape, dtype=np.int64)
    c[0, 0, 1, [1, 0]] = [8, 2]        # left, push_right: centre 0.8, stays 0.2
    c[0, 1, 1, [2, 1, 3]] = [7, 2, 1]  # centre, push_right: right 0.7, stays 0.2, off 0.1
    c[0, 1, 0, 0] = 10
    c[0, 2, 0, 1] = 10
    c[0, :3, 2, 3] = 10
    path = tmp_path_factory.mktemp("four") / "model.json"
    Model.from_counts(c, FOUR).save(path)
    return path


def test_two_step_plan_in_words_and_json(four):
    base = ["infer", four, "--kind", "box", "--from", "left", "--to", "right",
            "--cost-ask", "0.5", "--cost-fail", "0.5"]
    one = likeme(*base)
    assert one.returncode == 0, one.stderr
    assert "ask the human (impossible" in one.stdout  # one push never reaches right
    proc = likeme(*base, "--horizon", "2")
    assert proc.returncode == 0, proc.stderr
    assert ("plan: push_right to centre, then push_right to right; ask if the 1st push_right "
            "leaves it in left; P = 0.56 by itself, 0.20 by asking") in proc.stdout
    js = json.loads(likeme(*base, "--horizon", "2", "--json").stdout)
    assert js["goal"] == "right" and js["horizon"] == 2 and js["action"] == "push_right"
    plan = js["plan"]
    assert plan["p_self"] == pytest.approx(0.56) and plan["p_ask"] == pytest.approx(0.2)
    assert plan["expected_actions"] == pytest.approx(1.8)
    assert plan["costs"]["horizon"] == 2 and plan["now"] == "push_right"
    assert [p["steps_left"] for p in plan["policy"]] == [2, 1]
    assert plan["policy"][1]["steps"]["left"]["do"] == "ask"


def test_costs_from_the_domain_file_and_flags_override(four, tmp_path):
    dom = tmp_path / "four.toml"
    dom.write_text('states = ["left", "centre", "right", "off_table"]\n'
                   'start_states = ["left", "centre", "right"]\nhorizon = 2\n'
                   '[actions.push_left]\nskill = "push"\ntarget = "left"\n'
                   '[actions.push_right]\nskill = "push"\ntarget = "right"\n'
                   '[actions.push_off_table]\nskill = "push"\ntarget = "off_table"\n'
                   '[kinds.box]\nmass = 0.1\n'
                   'geoms = [{ type = "box", size = [0.03, 0.03, 0.03] }]\n'
                   '[costs]\nask = 0.5\nfail = 0.5\n')
    base = ["infer", four, "--kind", "box", "--from", "left", "--to", "right", "--json"]
    proc = likeme(*base, "--domain", dom)
    assert proc.returncode == 0, proc.stderr
    js = json.loads(proc.stdout)
    assert js["horizon"] == 2 and js["plan"]["costs"]["ask"] == 0.5
    js = json.loads(likeme(*base, "--domain", dom, "--horizon", "1").stdout)
    assert js["horizon"] == 1 and js["ask_human"]


@pytest.mark.parametrize(("flags", "named"), [
    (["--reward", "-1"], "--reward"), (["--cost-ask", "nan"], "--cost-ask"),
    (["--horizon", "0"], "--horizon"), (["--cost-act", "fly=1"], "--cost-act"),
    (["--cost-fail", "x"], "--cost-fail"), (["--tau", "0.3", "--cost-ask", "1"], "--tau"),
])
def test_nonsense_costs_are_one_line_naming_the_flag(four, flags, named):
    proc = likeme("infer", four, "--kind", "box", "--from", "left", "--to", "right", *flags)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], proc.stderr
