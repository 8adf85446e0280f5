"""Broken lab robots for the boundary tests (``--robot tests.lab.broken:nan_state``): each
is the lab robot with one thing wrong, only on the box (so that the cup's trials of a run
come first, are logged, and the run stops at the box's)."""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

from examples.lab_robot import LabRobot


class _OnBox(LabRobot):
    def _box(self, name: str) -> bool:
        return self._objects[name][0] == "box"


class NanState(_OnBox):
    def act(self, name, action):
        done = super().act(name, action)
        return dataclasses.replace(done, final_state=float("nan")) if self._box(name) else done


class UnknownState(_OnBox):
    def act(self, name, action):
        done = super().act(name, action)
        return dataclasses.replace(done, final_state="shelf") if self._box(name) else done


class UnknownReason(_OnBox):
    def act(self, name, action):
        done = super().act(name, action)
        if self._box(name):
            return dataclasses.replace(done, completed=False, reason="gremlins")
        return done


class RaisingAct(_OnBox):
    def act(self, name, action):
        if self._box(name) and action == "slide_far_left":
            raise RuntimeError("gripper fault 17")
        return super().act(name, action)


class RaisingReset(LabRobot):
    def reset(self, objects, *, seed=None):
        if any(kind == "box" for kind, _ in objects.values()):
            raise OSError("the box's fixture is missing")
        super().reset(objects, seed=seed)


class FloatDepth(_OnBox):
    def observe(self):
        frame = super().observe()
        if any(self._box(n) for n in self._objects):
            return dataclasses.replace(frame, depth=frame.depth.astype(np.float32))
        return frame


class WrongType(_OnBox):
    def act(self, name, action):
        done = super().act(name, action)
        return done.final_state if self._box(name) else done


def nan_state(domain=None):
    return NanState(domain=domain)


def unknown_state(domain=None):
    return UnknownState(domain=domain)


def unknown_reason(domain=None):
    return UnknownReason(domain=domain)


def raising_act(domain=None):
    return RaisingAct(domain=domain)


def raising_reset(domain=None):
    return RaisingReset(domain=domain)


def float_depth(domain=None):
    return FloatDepth(domain=domain)


def wrong_type(domain=None):
    return WrongType(domain=domain)


def raising_factory(domain=None):
    raise ValueError("no robot on the bench today")


def exiting_factory(domain=None):
    sys.exit(0)  # a script's habit: must not end explore with status 0 having done nothing
