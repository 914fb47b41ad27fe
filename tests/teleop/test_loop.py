"""The teleoperation loop: deadlines, watchdog, e-stop, limits, non-finite steps, replay."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import from_dh, preset
from fuzzyarm.teleop import (
    CallbackSource,
    KinematicArm,
    LatestSlot,
    ReplaySource,
    SafetyConfig,
    SessionConfig,
    SessionLog,
    TaskMap,
    TeleopLoop,
    build_loop,
    run_session,
)
from fuzzyarm.teleop.safety import joint_limits


class FakeClock:
    """A wall clock under the test's control: time passes only when ``advance`` is called."""

    realtime = True

    def __init__(self):
        self.t, self.started = 0.0, False

    def start(self):
        self.t, self.started = 0.0, True

    def now(self):
        return self.t

    def wait_until(self, t):
        self.t = max(self.t, t)
        return self.t

    def perf(self):
        return self.t

    def advance(self, dt):
        self.t += dt

    def stop(self):
        self.started = False


class Slow:
    """Wraps a solver; step k of the session costs ``costs(k)`` seconds of the fake clock
    (steps before the clock starts, e.g. the loop's warm-up, are free)."""

    def __init__(self, solver, clock, costs):
        self.solver, self.clock, self.costs, self.k = solver, clock, costs, 0
        self.name = solver.name

    @property
    def diagnostics(self):
        return self.solver.diagnostics

    def reset(self, q0):
        self.solver.reset(q0)

    def step(self, q, dx):
        if self.clock.started:
            self.clock.advance(self.costs(self.k))
            self.k += 1
        return self.solver.step(q, dx)


def fixed_target(robot, pose=None):
    """A source that always offers the home tip pose (or ``pose``), freshly stamped."""
    tm = TaskMap(robot)
    pose = tm.pose(robot.fk(robot.q_home)) if pose is None else np.asarray(pose, float)
    return CallbackSource(lambda now: pose)


def test_overrun_skips_the_missed_deadlines_and_never_bursts():
    robot = preset("planar3")
    clock = FakeClock()
    costs = {5: 0.035, 9: 0.012}  # 40 Hz: 25 ms period; cycle 5 overruns by 1 period + 10 ms
    solver = Slow(make_solver("dls", robot), clock, lambda k: costs.get(k, 0.001))
    loop = TeleopLoop(robot, solver, fixed_target(robot), KinematicArm(robot.n), rate=40.0,
                      clock=clock)
    log = loop.run(0.5)
    t, missed, start = log.column("t"), log.column("missed"), log.column("t_wall")
    assert missed.sum() == 1 and missed[5] == 1  # the deadline at 0.150 s was skipped
    # cycle 6 starts at the next future deadline (0.175 s), not at once to catch up
    assert t[6] == pytest.approx(0.175) and start[6] == pytest.approx(0.175)
    assert np.all(np.diff(t) >= 0.025 - 1e-12)
    assert log.cycles == 20 - 1
    assert log.column("compute_us")[5] == pytest.approx(35000.0)
    assert log.summary()["missed_deadlines"] == 1
    assert log.column("jitter_us")[6] == pytest.approx(0.0)


def test_simulated_clock_has_no_deadlines():
    log = run_session(SessionConfig(robot="planar3", rate=200.0), 1.0)
    assert log.cycles == 200 and log.summary()["missed_deadlines"] == 0
    np.testing.assert_allclose(log.column("t"), np.arange(200) / 200.0)


def stream_with_gap(robot, t_end=3.0, gap=(1.0, 2.0), rate=20.0, drift=(0.5, 0.0)):
    """Poses moving slowly in the plane of a planar arm, with no samples inside ``gap``."""
    tm = TaskMap(robot)
    x0 = robot.fk(robot.q_home)
    t = np.arange(0.0, t_end, 1.0 / rate)
    t = t[(t < gap[0]) | (t >= gap[1])]
    poses = np.array([tm.pose(x0 + np.asarray(drift) * ti) for ti in t])
    return ReplaySource(t, poses)


def test_watchdog_trips_within_one_timeout_holds_still_and_resumes_without_a_jump():
    robot = preset("sm2-planar3")
    source = stream_with_gap(robot)
    loop = TeleopLoop(robot, make_solver("fikm", robot, scheme=3), source,
                      KinematicArm(robot.n), rate=100.0,
                      safety=SafetyConfig(watchdog_timeout=0.15))
    log = loop.run(3.0)
    t, hold = log.column("t"), log.column("watchdog").astype(bool)
    q = np.column_stack([log.column(f"q{j}") for j in (1, 2, 3)])
    last = 0.95  # the last sample before the gap
    tripped = t[hold & (t > 0.5)][0]
    assert last + 0.15 < tripped <= last + 0.15 + 0.01 + 1e-9  # within one timeout (+ a cycle)
    resumed = t[~hold & (t > 1.5)][0]
    assert resumed == pytest.approx(2.0)
    inside = (t >= tripped) & (t < resumed)
    assert np.all(hold[inside])
    np.testing.assert_array_equal(q[inside], np.broadcast_to(q[inside][0], q[inside].shape))
    assert log.meta["watchdog_trips"] == 1
    assert set(log.statuses[i] for i in np.nonzero(inside)[0]) == {"watchdog"}
    steps = np.abs(np.diff(q, axis=0)).max(axis=1)
    assert steps.max() <= 1.0 / 100.0 + 1e-12  # never faster than the 1 rad/s limit
    k = np.nonzero(t == resumed)[0][0]
    np.testing.assert_array_equal(q[k - 1], q[inside][0])  # resumes from the held command
    err = log.column("error")
    assert err[k + 5] < err[k]  # and heads for the new target


def test_emergency_stop_latches_until_reset():
    robot = preset("planar3")
    loop = build_loop(SessionConfig(robot="planar3", rate=50.0))
    seen = []

    def control(snap):
        seen.append(snap["status"])
        if len(seen) == 20:
            loop.estop()
        if len(seen) == 60:
            loop.reset()

    log = loop.run(2.0, on_cycle=control)
    q = np.column_stack([log.column(f"q{j}") for j in range(1, robot.n + 1)])
    stopped = log.column("estop").astype(bool)
    assert stopped.sum() == 40 and stopped[20] and not stopped[60]
    held = q[20:60]
    np.testing.assert_array_equal(held, np.broadcast_to(q[19], held.shape))
    assert not np.allclose(q[60:], q[59])  # tracking resumed


class Faulty:
    """A solver that returns NaN on given cycles."""

    name = "faulty"

    def __init__(self, robot, bad):
        self.inner, self.bad, self.k, self.resets = make_solver("dls", robot), bad, 0, 0
        self.diagnostics = {}

    def reset(self, q0):
        self.resets += 1
        self.inner.reset(q0)

    def step(self, q, dx):
        self.k += 1
        dq = self.inner.step(q, dx)
        return np.full_like(dq, np.nan) if self.k in self.bad else dq


class RecordingArm(KinematicArm):
    def __init__(self, n):
        super().__init__(n)
        self.commands = []

    def command(self, q):
        self.commands.append(np.array(q))
        super().command(q)


def test_non_finite_steps_and_samples_never_reach_the_arm():
    robot = preset("planar3")
    tm = TaskMap(robot)
    good = tm.pose(robot.fk(robot.q_home) + np.array([2.0, -1.0]))
    bad = {3: [np.nan, 0, 0, 0, 0], 6: [1e308, 1e308, 0, 0, 0], 8: [1.0, 2.0],
           9: "text", 11: [np.inf] * 5}
    slot = iter(range(1000))

    def poses(now):
        k = next(slot)
        return bad.get(k, good)

    arm = RecordingArm(robot.n)
    solver = Faulty(robot, bad={4, 5})
    loop = TeleopLoop(robot, solver, CallbackSource(poses), arm, rate=20.0,
                      safety=SafetyConfig(watchdog_timeout=1.0))
    log = loop.run(1.0)
    commands = np.array(arm.commands)
    assert np.all(np.isfinite(commands))
    assert log.meta["samples_rejected"] == 4  # NaN, inf, wrong size, text (1e308 is clamped)
    assert log.meta["samples_clamped"] >= 1
    assert log.statuses.count("non-finite") == 2
    for i in [k for k, status in enumerate(log.statuses) if status == "non-finite"]:
        np.testing.assert_array_equal(commands[i], commands[i - 1])  # held through them


def check_limits(log, robot, safety, rate):
    lo, hi = joint_limits(robot, safety.joint_margin)
    q = np.column_stack([log.column(f"q{j}") for j in range(1, robot.n + 1)])
    q_all = np.vstack([log.meta["q0"], q])
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    assert np.max(np.abs(np.diff(q_all, axis=0))) <= safety.max_joint_speed / rate + 1e-12


@settings(max_examples=25, deadline=None)
@given(robot=st.sampled_from(["planar3", "sm2-planar3", "sm2"]),
       method=st.sampled_from(["pinv", "dls", "fikm", "transpose"]),
       seed=st.integers(0, 10_000), speed=st.floats(0.05, 3.0),
       margin=st.floats(0.0, 0.5))
def test_limits_are_never_exceeded_under_random_and_adversarial_input(robot, method, seed,
                                                                       speed, margin):
    """Targets jump at random, far beyond reach, to the singular stretched pose and back;
    samples are NaN now and then; the commanded joints stay inside the bounds and speed."""
    rng = np.random.default_rng(seed)
    r = preset(robot)
    tm = TaskMap(r)

    def poses(now):
        u = rng.random()
        if u < 0.05:
            return [np.nan] * 5
        pose = rng.normal(0.0, 80.0, 5)
        if u < 0.3:  # the stretched-out pose along a random direction
            d = rng.normal(size=3)
            pose[:3] = d / np.linalg.norm(d) * tm.outer * 1.5
        return pose

    safety = SafetyConfig(max_joint_speed=speed, joint_margin=margin, watchdog_timeout=1.0)
    rate = 50.0
    loop = TeleopLoop(r, make_solver(method, r), CallbackSource(poses), KinematicArm(r.n),
                      rate=rate, safety=safety)
    log = loop.run(2.0)
    check_limits(log, r, safety, rate)


def test_a_tight_bound_stops_one_joint_and_the_others_go_on():
    q0 = preset("planar3").q_home
    safety = SafetyConfig(joint_margin=0.0)
    r = replace(preset("planar3"), q_min=np.array([q0[0] - 0.01, -3.0, -3.0]),
                q_max=np.array([q0[0] + 0.01, 3.0, 3.0]))
    target = TaskMap(r).pose(r.fk(q0) + np.array([-8.0, 6.0]))
    loop = TeleopLoop(r, make_solver("dls", r), fixed_target(r, target), KinematicArm(r.n),
                      rate=40.0, safety=safety)
    log = loop.run(3.0)
    assert "joint-bound" in log.statuses
    q1 = log.column("q1")
    assert np.all(np.abs(q1 - q0[0]) <= 0.01 + 1e-12)
    assert log.summary()["final_error"] < 0.5  # the redundant joints reach the target anyway


def test_targets_beyond_reach_are_clamped_to_the_workspace():
    robot = preset("sm2-planar3")
    tm = TaskMap(robot)
    far = tm.pose(np.array([500.0, 300.0]))
    log = TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot, far),
                     KinematicArm(robot.n), rate=40.0).run(1.0)
    target = np.column_stack([log.column("target_X"), log.column("target_Y")])
    np.testing.assert_allclose(np.linalg.norm(target, axis=1), tm.outer)
    assert log.meta["samples_clamped"] == log.meta["samples_received"]


def test_replaying_a_logged_session_reproduces_it_exactly(tmp_path):
    config = SessionConfig(robot="sm2", method="fikm", scheme=3, rate=40.0, seed=7)
    log = run_session(config, 4.0)
    path = log.save(tmp_path / "session.csv")
    again = run_session(config.with_(input="replay", replay=str(path)), 4.0)
    for name in [c for c in log.columns if c.startswith(("q", "target_", "tip_", "in_"))]:
        np.testing.assert_array_equal(again.column(name), log.column(name), err_msg=name)
    np.testing.assert_array_equal(again.column("error"), log.column("error"))
    npz = SessionLog.load(log.save(tmp_path / "session.npz"))
    np.testing.assert_array_equal(npz.data, log.data)
    assert SessionLog.load(path).meta == log.meta


def test_programmatic_slot_keeps_the_newest_sample_and_the_loop_follows_it():
    robot = preset("sm2-planar3")
    slot = LatestSlot()
    tm = TaskMap(robot)
    goal = robot.fk(robot.q_home) + np.array([5.0, 5.0])
    assert slot.put(tm.pose(goal), t=0.0)
    assert not slot.put(tm.pose(goal + 100.0), t=-1.0)  # an older, out-of-order put
    loop = TeleopLoop(robot, make_solver("dls", robot), slot, KinematicArm(robot.n),
                      rate=40.0, safety=SafetyConfig(watchdog_timeout=10.0))
    log = loop.run(2.0)
    assert log.summary()["final_error"] < 1e-3


def test_homing_moves_back_at_the_speed_limit_and_tracking_resumes():
    robot = preset("planar3")
    tm = TaskMap(robot)
    goal = tm.pose(robot.fk(robot.q_home) + np.array([-10.0, 8.0]))
    loop = TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot, goal),
                      KinematicArm(robot.n), rate=40.0)
    calls = []

    def control(snap):
        calls.append(snap["status"])
        if len(calls) == 40:
            loop.home()

    log = loop.run(4.0, on_cycle=control)
    assert "homing" in log.statuses
    first_home = log.statuses.index("homing")
    last_home = len(log.statuses) - 1 - log.statuses[::-1].index("homing")
    q = np.column_stack([log.column(f"q{j}") for j in (1, 2, 3)])
    np.testing.assert_allclose(q[last_home], robot.q_home)
    assert first_home == 40
    assert log.summary()["final_error"] < 1e-3  # back on the target afterwards


def test_bad_configuration_is_a_clear_error():
    robot = preset("planar3")
    with pytest.raises(InputError, match="rate"):
        TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot), KinematicArm(3),
                   rate=0.0)
    with pytest.raises(InputError, match="outside the joint limits"):
        TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot), KinematicArm(3),
                   q0=[0.0, 0.0, 4.0])
    with pytest.raises(InputError, match="feedback"):
        TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot), KinematicArm(3),
                   feedback="guessed")
    with pytest.raises(InputError, match="duration"):
        TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot),
                   KinematicArm(3)).run(-1.0)
    with pytest.raises(InputError, match="teleoperation needs"):
        TaskMap(from_dh(preset("sm2").dh, linear=[[0.0] * 8]))


def test_measured_feedback_and_singularity_slow_down_run():
    config = SessionConfig(robot="sm2-planar3", method="pinv", scheme=None, rate=40.0,
                           feedback="measured",
                           safety=SafetyConfig(singularity=(17.0, 30.0)))
    log = run_session(config, 3.0)
    assert math.isfinite(log.summary()["rms_error"])
    assert np.all((log.column("scale") >= 0.0) & (log.column("scale") <= 1.0))


def test_rate_and_arm_change_mid_session():
    robot = preset("sm2-planar3")
    loop = TeleopLoop(robot, make_solver("dls", robot), fixed_target(robot),
                      KinematicArm(robot.n), rate=40.0)
    cycles = []

    def control(snap):
        cycles.append(snap["t"])
        if len(cycles) == 10:
            loop.set_rate(100.0)
        if len(cycles) == 30:
            loop.set_arm(KinematicArm(robot.n))

    log = loop.run(1.0, on_cycle=control)
    dt = np.diff(log.column("t"))
    np.testing.assert_allclose(dt[:9], 0.025)
    np.testing.assert_allclose(dt[10:], 0.01)
    assert log.cycles == 10 + round((1.0 - 0.25) * 100)
    with pytest.raises(InputError, match="loop: `rate` must be"):
        loop.set_rate(-1.0)


def test_a_held_browser_target_is_fresh_while_its_client_is_connected():
    from fuzzyarm.teleop.browser import BrowserTarget

    robot = preset("sm2-planar3")
    tm = TaskMap(robot)
    target = BrowserTarget(tm.pose(robot.fk(robot.q_home)))
    target.connected(True)
    loop = TeleopLoop(robot, make_solver("dls", robot), target, KinematicArm(robot.n),
                      rate=50.0, safety=SafetyConfig(watchdog_timeout=0.1))

    def control(snap):
        if abs(snap["t"] - 0.5) < 1e-9:
            assert target.set(tm.pose(robot.fk(robot.q_home) + np.array([3.0, 0.0])), 2.0)
            assert not target.set(tm.pose(robot.fk(robot.q_home)), 1.0)  # older stamp
        if abs(snap["t"] - 1.0) < 1e-9:
            target.connected(False)  # the last client leaves
        if abs(snap["t"] - 1.5) < 1e-9:
            target.connected(True)

    log = loop.run(2.0, on_cycle=control)
    t, hold = log.column("t"), log.column("watchdog") > 0
    assert not hold[(t > 0.0) & (t < 1.09)].any()  # a still target is not stale
    assert hold[(t > 1.12) & (t <= 1.5)].all() and not hold[t > 1.52].any()
    assert log.meta["watchdog_trips"] == 1
    assert log.meta["samples_received"] == 2
