"""Teleoperation inputs, fuzzed: whatever a source delivers (wrong sizes, text, NaN/inf, huge
values, nested lists), the loop rejects or clamps and counts it and the arm only ever receives
finite joint commands."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.ik import make_solver
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop import CallbackSource, KinematicArm, SafetyConfig, TaskMap, TeleopLoop

ROBOT = preset("planar3")
GOOD = TaskMap(ROBOT).pose(ROBOT.fk(ROBOT.q_home) + np.array([2.0, -1.0]))
FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(1e308))
SAMPLES = st.one_of(
    st.just(list(GOOD)),
    st.lists(FLOATS, min_size=5, max_size=5),
    st.lists(FLOATS, max_size=7),
    st.sampled_from(["text", None, b"x", [[1.0] * 5], {"x": 1}, 10**400, [10**400] * 5]),
)


class RecordingArm(KinematicArm):
    def __init__(self, n: int):
        super().__init__(n)
        self.commands: list[np.ndarray] = []

    def command(self, q):
        self.commands.append(np.array(q, dtype=float))
        super().command(q)


@settings(max_examples=25, deadline=None)
@given(st.lists(SAMPLES, min_size=1, max_size=20))
def test_malformed_samples_never_reach_the_arm(samples):
    stream = iter(samples)

    def poses(now):
        return next(stream, GOOD)

    arm = RecordingArm(ROBOT.n)
    loop = TeleopLoop(ROBOT, make_solver("dls", ROBOT), CallbackSource(poses), arm, rate=20.0,
                      safety=SafetyConfig(watchdog_timeout=1.0))
    log = loop.run(0.5)
    assert arm.commands and np.all(np.isfinite(np.array(arm.commands)))
    received, rejected = log.meta["samples_received"], log.meta["samples_rejected"]
    assert 0 <= rejected <= received and log.meta["samples_clamped"] <= received - rejected


@settings(max_examples=50, deadline=None)
@given(st.lists(SAMPLES, min_size=1, max_size=5))
def test_the_browser_slot_takes_anything_and_counts_on(samples):
    from fuzzyarm.teleop.inputs import LatestSlot

    slot = LatestSlot()
    for k, pose in enumerate(samples):
        assert slot.put(pose, t=float(k))
        assert slot.latest(float(k)).seq == k + 1
