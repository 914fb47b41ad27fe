"""The operator front end on the simulated clock: frames, scale, clutch, deadman, glitches,
tracking loss, velocity mode, and a whole loop session driven through it."""

import math
import struct

import numpy as np
import pytest

from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop import (
    BirdConfig,
    BirdEmulator,
    CallbackSource,
    InputMap,
    KinematicArm,
    SimulatedClock,
    TaskMap,
    TeleopLoop,
)
from fuzzyarm.teleop.devices import Gamepad, RecordedTransport, SpaceMouse
from fuzzyarm.teleop.devices import gamepad as gp
from fuzzyarm.teleop.operator import (
    OperatorConfig,
    OperatorSource,
    frame_matrix,
    workspace_limit,
)

ORIGIN = np.array([30.0, 0.0, 20.0, 0.5, 0.0])


class Scripted:
    """A pose stream: ``fn(now)`` → device pose (5,) or None; a new sample every call."""

    period = 0.05

    def __init__(self, fn):
        self.source = CallbackSource(fn)

    def start(self, clock):
        pass

    def latest(self, now):
        return self.source.latest(now)


def run(source, until, step=0.01, clock=None):
    """Targets (poses, or None) at each poll of ``source`` on a simulated clock."""
    clock = clock or SimulatedClock()
    clock.start()
    source.start(clock)
    out = []
    for now in np.arange(0.0, until, step):
        clock.wait_until(now)
        sample = source.latest(now)
        out.append(None if sample is None else (sample.t, sample.pose.copy(), source.state))
    return out


def test_frame_matrix_is_roll_pitch_yaw():
    np.testing.assert_allclose(frame_matrix((0, 0, math.pi / 2)) @ [1, 0, 0], [0, 1, 0],
                               atol=1e-12)
    np.testing.assert_allclose(frame_matrix((math.pi / 2, 0, 0)) @ [0, 1, 0], [0, 0, 1],
                               atol=1e-12)
    R = frame_matrix((0.3, -0.7, 1.1))
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_absolute_mode_is_the_input_map_without_events():
    r = preset("sm2")
    tm = TaskMap(r)
    home = tm.pose(r.fk(r.q_home))
    imap = InputMap(scale=(2.0, 1.0, 0.5), offset=tuple(home))
    bird = BirdEmulator(tm, BirdConfig(), imap, seed=4)
    op = OperatorSource(bird, OperatorConfig(scale=(2.0, 1.0, 0.5, 1, 1, 1), max_jump=None),
                        origin=home)
    for now in np.arange(0.1, 5.0, 0.025):
        sample = op.latest(now)
        np.testing.assert_allclose(sample.pose, imap.to_robot(bird.latest(now).pose),
                                   atol=1e-12)
        assert sample.t == now and op.state == "tracking"


def test_device_frame_rotates_positions_and_scale_is_per_axis():
    pose = np.array([1.0, 0.0, 2.0, 0.1, 0.2])
    op = OperatorSource(Scripted(lambda now: pose), origin=ORIGIN,
                        config=OperatorConfig(frame=(0, 0, math.pi / 2), scale=(3, 1, 1, 2, 5, 1)))
    target = run(op, 0.02)[-1][1]
    # x → y under a quarter turn about z; α takes ry's scale (5), γ rx's (2)
    np.testing.assert_allclose(target, ORIGIN + np.array([0.0, 3.0, 2.0, 0.5, 0.4]), atol=1e-12)


def test_clutch_holds_and_release_captures_a_new_anchor():
    op = OperatorSource(Scripted(lambda now: np.array([10 * now, 0, 0, 0, 0])),
                        OperatorConfig(clutch="c"), origin=ORIGIN)
    clock = SimulatedClock()
    clock.start()
    targets = []
    for k, now in enumerate(np.arange(0.0, 3.0, 0.01)):
        if k == 100:
            op.buttons.press("c")
        if k == 200:
            op.buttons.release("c")
        targets.append(op.latest(now).pose[0] - ORIGIN[0])
        assert op.state == ("clutch" if 100 <= k < 200 else "tracking")
    x = np.array(targets)
    np.testing.assert_allclose(x[:100], 10 * np.arange(100) * 0.01, atol=1e-9)
    assert np.all(x[100:201] == x[99])  # held while the device moved 10 in
    assert np.max(np.abs(np.diff(x))) <= 0.1 + 1e-9  # never a jump: 0.1 in per poll
    assert x[-1] == pytest.approx(x[99] + 9.9, abs=1e-9)  # follows again, offset by 10 in
    assert op.counters["anchors"] == 1


def test_deadman_no_motion_unless_held_and_press_captures_the_reference():
    op = OperatorSource(Scripted(lambda now: np.array([0, 5 * now, 0, 0, 0])),
                        OperatorConfig(deadman="d"), origin=ORIGIN)
    x = []
    for k, now in enumerate(np.arange(0.0, 2.0, 0.01)):
        if k == 50:
            op.buttons.press("d")
        if k == 150:
            op.buttons.release("d")
        x.append(op.latest(now).pose[1])
        assert op.motion_enabled == (50 <= k < 150)
    x = np.array(x)
    assert np.all(x[:51] == 0.0)  # nothing before the press, no jump at it
    assert x[149] == pytest.approx(5 * 0.99, abs=1e-9)
    assert np.all(x[149:] == x[149])


def test_glitches_are_dropped_and_counted_and_a_real_move_is_reacquired():
    def stream(now):
        k = round(now / 0.01)
        if k == 20:
            return np.array([np.nan, 0, 0, 0, 0])
        if k == 30:
            return np.array([40.0, 0, 0, 0, 0])  # a lone 40-in spike
        if k == 40:
            return np.array([0, 0, 0, 0, 0, 0])  # malformed
        if k >= 60:
            return np.array([20.0 + 0.01 * k, 0, 0, 0, 0])  # the tracker re-locks 20 in away
        return np.array([0.01 * k, 0, 0, 0, 0])

    op = OperatorSource(Scripted(stream), OperatorConfig(reacquire=5), origin=ORIGIN)
    x = np.array([target[1][0] - ORIGIN[0] for target in run(op, 1.0)])
    assert op.counters["glitches"] == 3 + 5 and op.counters["reacquired"] == 1
    assert np.max(np.abs(np.diff(x))) <= 0.02 + 1e-9  # nothing of the glitches reached it
    assert x[64] == x[59]  # held through the 5 samples of the re-lock, then relative again
    assert x[-1] == pytest.approx(x[59] + 0.01 * (99 - 64), abs=1e-9)


def test_tracking_loss_lets_the_watchdog_hold_and_regain_does_not_jump():
    def stream(now):
        if 0.5 <= now < 1.0:
            return None
        return np.array([10 * now, 0, 0, 0, 0])

    class Gappy(Scripted):
        def latest(self, now):  # a stream that goes silent: the newest sample ages
            if 0.5 <= now < 1.0:
                return self._held
            self._held = self.source.latest(now)
            return self._held

    op = OperatorSource(Gappy(stream), OperatorConfig(stale=0.1), origin=ORIGIN)
    trace = run(op, 2.0)
    states = [s[2] for s in trace]
    assert states[60] == "lost" and states[55] == "tracking"
    assert trace[70][0] == trace[61][0]  # no fresh sample while lost: its time stands still
    x = np.array([s[1][0] for s in trace]) - ORIGIN[0]
    assert np.max(np.abs(np.diff(x))) <= 0.1 + 1e-9  # regained with a new anchor
    assert op.counters["anchors"] == 1


def _reports(items):
    return [(t, struct.pack("<B6h", 1, *counts)) for t, counts in items]


def test_velocity_mode_integrates_deflections_with_dead_band_and_axis_enable():
    mouse = SpaceMouse(RecordedTransport(_reports([
        (0.0, (350, 0, 0, 0, 0, 0)),           # full right for 1 s
        (1.0, (10, 0, -175, 0, 0, 0)),         # x inside the dead band; half up for 1 s
        (2.0, (0, 350, 0, 0, -350, 350)),      # towards the operator (off), pitch, yaw
        (3.0, (0, 0, 0, 0, 0, 0))])))
    config = OperatorConfig(mode="velocity", axes=("x", "z", "rx", "ry"), deadband=0.05)
    op = OperatorSource(mouse, config, origin=ORIGIN)
    trace = run(op, 4.0, step=0.005)
    target = trace[-1][1] - ORIGIN
    # 10 in/s × 1 s along x, 10 × 0.5 × (0.5 − 0.05)/0.95 … z: half deflection less dead band
    assert target[0] == pytest.approx(10.0, abs=0.06)
    assert target[2] == pytest.approx(10 * (0.5 - 0.05) / 0.95, abs=0.06)
    assert target[1] == 0.0  # y disabled
    # ry (device pitch, −ry counts → +0.5 rad/s after the frame flip) drives α; yaw unused
    assert target[3] == pytest.approx(0.5, abs=0.01) and target[4] == 0.0


def test_velocity_target_stays_in_the_workspace_and_backs_out_at_once():
    r = preset("sm2")
    tm = TaskMap(r)
    home = tm.pose(r.fk(r.q_home))
    mouse = SpaceMouse(RecordedTransport(_reports([(0.0, (350, 0, 0, 0, 0, 0)),
                                                   (30.0, (-350, 0, 0, 0, 0, 0))])))
    op = OperatorSource(mouse, OperatorConfig(mode="velocity"), origin=home,
                        limit=workspace_limit(tm))
    trace = run(op, 31.0, step=0.05)
    reach = np.array([math.dist(s[1][:3], r.base_position) for s in trace])
    assert reach.max() <= tm.outer + 1e-9
    assert trace[619][1][0] < trace[599][1][0] - 9.0  # 1 s back: 10 in back, no wind-up


def test_unplugged_velocity_device_is_lost():
    mouse = SpaceMouse(RecordedTransport(_reports([(0.0, (350, 0, 0, 0, 0, 0))]),
                                         fail_at=0.5))
    op = OperatorSource(mouse, OperatorConfig(mode="velocity"), origin=ORIGIN)
    trace = run(op, 1.0)
    assert trace[49][2] == "tracking" and trace[50][2] == "lost"
    assert trace[-1][0] == pytest.approx(0.49)  # no fresh sample: the loop's watchdog holds


def test_config_is_validated():
    with pytest.raises(InputError, match="valid: absolute, velocity"):
        OperatorConfig(mode="position")
    with pytest.raises(InputError, match="roll, pitch, yaw"):
        OperatorConfig(frame=(0, 0))
    with pytest.raises(InputError, match="valid: x, y, z, rx, ry, rz"):
        OperatorConfig(axes=("q",))
    with pytest.raises(InputError, match="non-zero"):
        OperatorConfig(scale=(1, 0, 1, 1, 1, 1))


def test_a_loop_session_driven_by_a_gamepad_with_deadman():
    """The existing loop runs unchanged on the operator's robot-frame targets."""
    r = preset("sm2")
    tm = TaskMap(r)
    home = tm.pose(r.fk(r.q_home))
    events = [(0.5, (gp.EV_ABS, gp.ABS_X, 32767)),   # stick right from 0.5 s …
              (1.0, (gp.EV_KEY, 0x136, 1)),          # … deadman from 1 s to 2 s
              (2.0, (gp.EV_KEY, 0x136, 0))]
    pad = Gamepad(RecordedTransport(events))
    op = OperatorSource(pad, OperatorConfig(mode="velocity", deadman="lb", speed=(5.0, 0.5)),
                        origin=home, limit=workspace_limit(tm))
    loop = TeleopLoop(r, make_solver("dls", r), op, KinematicArm(r.n), rate=100.0,
                      clock=SimulatedClock(), input_map=InputMap(), task_map=tm)
    log = loop.run(3.0)
    target_x = log.column("target_x") - home[0]
    t = log.column("t")
    assert np.all(np.abs(target_x[t <= 1.0]) < 1e-9)
    assert target_x[-1] == pytest.approx(5.0, abs=0.06)  # 5 in/s for the 1 s held
    assert log.summary()["watchdog_trips"] == 0
    assert abs(log.column("tip_x")[-1] - log.column("target_x")[-1]) < 0.01  # settled
