"""The executed Table I on the scripted robot when perception doubts what it saw: the
interactive robot asks the person about every demonstration left on a region line (and
the person does what they demonstrated), while the baselines do what they always do."""

from __future__ import annotations

import numpy as np

from likeme.core import learn
from likeme.experiments.cache import RunCache
from likeme.experiments.executed import executed_table
from likeme.experiments.settings import ReproduceSettings
from likeme.testing import ScriptedRobot


class LeavesItOnTheLine(ScriptedRobot):
    """A person who leaves what they move on the table right by the line between the
    paper's left and right (y = 0): it ends in the state they meant, but barely."""

    _leaving = False

    def demonstrate(self, name, *, motion, target):
        self._leaving = True
        try:
            return super().demonstrate(name, motion=motion, target=target)
        finally:
            self._leaving = False

    def _point(self, state, *, moving=None):
        p = super()._point(state, moving=moving)
        if self._leaving and self.domain.regions[state].on_table:
            return np.array([p[0], 0.004 if p[1] > 0 else -0.004])
        return p


def test_every_doubted_demonstration_is_asked_for_by_the_interactive_robot(tmp_path):
    gambit = learn("gambit")
    cache = RunCache(None)
    once = ReproduceSettings(executions=1, kinds=["lemon"])
    doubted = executed_table(gambit, LeavesItOnTheLine, settings=once,
                             strips=tmp_path / "strips", cache=cache)
    plain = executed_table(gambit, ScriptedRobot, settings=once)
    on_table = [d for d in doubted.demos if d.final != "off_table"]
    assert len(doubted.demos) == 8 and len(on_table) == 4
    for d, p in zip(doubted.demos, plain.demos, strict=True):
        asked = [deed for deed in d.deeds["interactive"] if deed.what == "ask"]
        if d in on_table:
            assert d.seen.uncertain and "rests near a line between states" in d.seen.doubts
            assert all(x.reason == "perception-uncertain" for x in d.decisions)
            assert len(asked) == 1 and all(x.target == d.final for x in asked)
            assert d.rates["interactive"] == 1.0  # the person did what they meant
        else:
            assert not d.seen.uncertain and d.deeds == p.deeds
        assert not p.seen.uncertain
        assert d.strip == tmp_path / "strips" / f"demo{doubted.demos.index(d):02d}.png"
        assert d.strip.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plain.demos[0].strip is None
    lost = doubted.demos[3].strip
    picture = lost.read_bytes()
    lost.unlink()  # a cached watch without its picture is watched again, the same
    again = executed_table(gambit, LeavesItOnTheLine, settings=once,
                           strips=tmp_path / "strips", cache=cache)
    assert again.runs == 1 and lost.read_bytes() == picture
    assert again.rates == doubted.rates
