"""The operator parts inside a session (SessionConfig/build_loop), on the simulated clock:
clutch and deadman hold the arm, device frames, glitch rejection, IK substeps, setpoint
smoothing, Parquet logs and the recorder factory; the defaults stay today's session."""

import math

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.teleop import SessionConfig, build_loop, run_session
from fuzzyarm.teleop.devices import Gamepad, RecordedTransport
from fuzzyarm.teleop.devices import gamepad as gp
from fuzzyarm.teleop.operator import STATES, OperatorConfig, OperatorSource
from fuzzyarm.teleop.setpoints import SmoothedArm, SmoothingLimits
from fuzzyarm.teleop.substeps import SubstepSolver

STICK_RIGHT = (gp.EV_ABS, gp.ABS_X, 32767)


def lb(t, down):
    return (t, (gp.EV_KEY, 0x136, int(down)))


@pytest.fixture
def gamepad(monkeypatch):
    """``gamepad(events)``: the session's ``--input gamepad`` plays these evdev events."""
    def install(events, fail_at=None):
        pad = Gamepad(RecordedTransport(events, fail_at=fail_at))
        monkeypatch.setattr("fuzzyarm.teleop.devices.open_device", lambda kind, path: pad)
        return pad
    return install


def test_the_default_session_has_none_of_the_operator_parts_and_eight_ik_steps():
    loop = build_loop(SessionConfig())
    assert loop.solver.substeps == 8  # RECOMMENDED_IK_RATE at 40 Hz: responsive 6-D tracking
    assert not isinstance(loop.arm, SmoothedArm)
    assert not isinstance(loop.source, OperatorSource)
    log = loop.run(1.0)
    assert "operator" not in log.columns and "sp1" not in log.columns
    assert log.columns[-1] == "oscillating"
    s = log.summary()
    assert (s["ik_substeps"], s["smoothing"], s["operator"], s["device"]) == (8, "off", None,
                                                                              None)
    assert s["samples_glitched"] == s["operator_holds"] == s["clutch_engagements"] == 0


def test_clutch_holds_the_arm_and_release_captures_a_new_reference_without_a_jump():
    loop = build_loop(SessionConfig(operator=OperatorConfig(clutch="c")))
    buttons = loop.source.buttons

    def press(snap):  # held from 1 s to 2 s of session time
        (buttons.press if 1.0 <= snap["t"] + loop.period < 2.0 else buttons.release)("c")

    log = loop.run(4.0, on_cycle=press)
    t, status = log.column("t"), np.array(log.statuses)
    q = np.column_stack([log.column(f"q{j + 1}") for j in range(7)])
    held = status == "clutch"
    assert held.sum() == 40 and np.all((t[held] >= 1.0) & (t[held] < 2.0))
    assert np.all(q[held] == q[np.argmax(held) - 1])  # the arm holds still
    assert set(log.column("operator")[held]) == {STATES.index("clutch")}
    target = np.column_stack([log.column(c) for c in log.columns_like("target_")])
    steps = np.linalg.norm(np.diff(target[:, :3], axis=0), axis=1)
    assert np.nanmax(steps) < 1.0  # the bird moves < 1 in per cycle: nothing jumped at release
    s = log.summary()
    assert s["clutch_engagements"] == 1 and s["operator_holds"] == 40
    assert s["operator"] == "absolute" and s["status_counts"]["clutch"] == 40


def test_absolute_operator_without_events_is_the_plain_session():
    plain = run_session(SessionConfig(), 2.0)
    op = run_session(SessionConfig(operator=OperatorConfig(max_jump=None)), 2.0)
    for name in ("target_x", "target_alpha", "q3", "error"):
        np.testing.assert_allclose(op.column(name), plain.column(name), atol=1e-9,
                                   equal_nan=True)


def test_gamepad_deadman_no_motion_unless_held(gamepad):
    gamepad([(0.25, STICK_RIGHT), lb(1.0, True), lb(2.0, False)])
    config = SessionConfig(input="gamepad", rate=40.0, method="dls", scheme=None,
                           operator=OperatorConfig(mode="velocity", deadman="lb",
                                                   speed=(5.0, 0.5)))
    log = run_session(config, 3.0)
    t, status = log.column("t"), np.array(log.statuses)
    q = np.column_stack([log.column(f"q{j + 1}") for j in range(7)])
    moving = np.any(np.abs(np.diff(q, axis=0)) > 0, axis=1)
    assert not moving[t[1:] < 1.0].any()  # stick deflected, deadman released: still
    assert moving[(t[1:] > 1.05) & (t[1:] < 2.0)].all()
    assert not moving[t[1:] >= 2.0].any()  # released: holds at once, not converging on
    assert set(status[(t > 0.1) & (t < 1.0)]) == {"deadman"}
    s = log.summary()
    assert s["device"] == "gamepad" and s["operator"] == "velocity"
    assert s["operator_holds"] == int(np.sum(status == "deadman"))
    dx = log.column("target_x")[-1] - log.column("target_x")[0]
    assert dx == pytest.approx(5.0, abs=0.15)  # 5 in/s while held (1 s)


def test_device_frame_turns_the_device_axes_into_the_robot_frame(gamepad):
    gamepad([(0.0, STICK_RIGHT)])
    frame = OperatorConfig(mode="velocity", clutch=None, frame=(0.0, 0.0, math.pi / 2),
                           speed=(4.0, 0.5))
    log = run_session(SessionConfig(input="gamepad", operator=frame), 1.0)
    x, y = (log.column(c)[-1] - log.column(c)[0] for c in ("target_x", "target_y"))
    assert abs(x) < 1e-9 and y == pytest.approx(4.0 * 0.975, abs=0.1)  # device x → robot y


def test_unplugged_device_trips_the_watchdog(gamepad):
    gamepad([(0.0, STICK_RIGHT)], fail_at=0.5)
    log = run_session(SessionConfig(input="gamepad"), 1.0)
    assert log.summary()["watchdog_trips"] == 1
    assert log.statuses[-1] == "watchdog"


def test_glitches_are_dropped_counted_and_never_reach_the_target(tmp_path):
    base = run_session(SessionConfig(), 3.0)
    t, x = base.column("in_t"), base.column("in_x")
    keep = np.isfinite(t)
    keep[1:] &= t[1:] != t[:-1]
    poses = np.column_stack([base.column(f"in_{f}") for f in ("x", "y", "z", "alpha",
                                                                "gamma")])[keep]
    poses[20, 0] += 25.0  # a 25-in spike of the tracker
    lines = ["t,x,y,z,alpha,gamma"] + [",".join(repr(float(v)) for v in (tt, *p))
                                       for tt, p in zip(t[keep], poses, strict=True)]
    stream = tmp_path / "spike.csv"
    stream.write_text("\n".join(lines) + "\n")
    raw = run_session(SessionConfig(input="replay", replay=str(stream)), 3.0)
    op = run_session(SessionConfig(input="replay", replay=str(stream),
                                   operator=OperatorConfig()), 3.0)
    assert np.nanmax(np.abs(np.diff(raw.column("target_x")))) > 20.0
    assert np.nanmax(np.abs(np.diff(op.column("target_x")))) < 1.0
    s = op.summary()
    assert s["samples_glitched"] == 1 and s["samples_rejected"] == 1
    assert op.column("glitches")[-1] == 1
    del x


def test_ik_substeps_from_the_count_or_the_ik_rate():
    assert build_loop(SessionConfig(ik_rate=320.0)).solver.substeps == 8
    assert build_loop(SessionConfig(rate=15.0, ik_rate=320.0)).solver.substeps == 22
    assert build_loop(SessionConfig(ik_substeps=4)).solver.substeps == 4
    assert not isinstance(build_loop(SessionConfig(ik_rate=40.0)).solver, SubstepSolver)
    assert not isinstance(build_loop(SessionConfig(ik_rate=None)).solver, SubstepSolver)
    assert build_loop(SessionConfig(ik_substeps=2)).solver.substeps == 2  # wins over the rate
    with pytest.raises(InputError, match="`ik_substeps` must be a whole number"):
        build_loop(SessionConfig(ik_substeps=0))
    one = run_session(SessionConfig(ik_rate=None), 3.0).summary()
    eight = run_session(SessionConfig(), 3.0).summary()
    assert eight["ik_substeps"] == 8 and eight["max_error"] < one["max_error"]


def test_fir_smoothing_bounds_the_setpoints_the_arm_receives():
    limits = SmoothingLimits(1.0, 40.0, 1600.0)
    loop = build_loop(SessionConfig(smoothing="fir", smoothing_limits=limits, ik_rate=160.0))
    assert isinstance(loop.arm, SmoothedArm) and loop.arm.backend == "fir"
    log = loop.run(3.0)
    sp = np.column_stack([log.column(f"sp{j + 1}") for j in range(7)])
    assert np.isfinite(sp).all()
    assert np.abs(np.diff(sp, axis=0)).max() <= 1.0 * log.meta["rate"] ** -1 + 1e-9
    s = log.summary()
    assert s["smoothing"] == "fir" and s["ik_substeps"] == 4
    # the default limits follow the session's joint speed limit
    arm = build_loop(SessionConfig(smoothing="fir")).arm
    assert arm.profile.max_step == pytest.approx(1.0 * arm.dt)


def test_auto_smoothing_is_ruckig_where_installed_else_fir():
    from fuzzyarm.infra.optional import available

    arm = build_loop(SessionConfig(smoothing="auto")).arm
    assert arm.backend == ("ruckig" if available("ruckig") else "fir")


def test_parquet_log_saves_loads_and_replays_like_the_csv(tmp_path):
    pytest.importorskip("pyarrow")
    from fuzzyarm.teleop import SessionLog

    log = run_session(SessionConfig(operator=OperatorConfig(clutch="c"), smoothing="fir"), 2.0)
    path = log.save(tmp_path / "s.parquet")
    back = SessionLog.load(path)
    assert back.columns == log.columns and back.meta["operator"] == "absolute"
    np.testing.assert_array_equal(back.data, log.data)
    replay = run_session(SessionConfig(input="replay", replay=str(path)), 2.0)
    csv = log.save(tmp_path / "s.csv")
    again = run_session(SessionConfig(input="replay", replay=str(csv)), 2.0)
    np.testing.assert_array_equal(replay.column("target_x"), again.column("target_x"))


def test_a_streaming_recorder_writes_every_row(tmp_path):
    pytest.importorskip("pyarrow")
    from fuzzyarm.teleop.recording import StreamingRecorder, load_parquet

    path = tmp_path / "long.parquet"
    log = build_loop(SessionConfig(rate=1000.0)).run(
        5.0, recorder=lambda columns: StreamingRecorder(columns, path, keep=100))
    assert log.cycles == 100 and log.meta["rows_on_disk"] == 5000
    assert load_parquet(path).cycles == 5000


def test_the_page_binds_clutch_and_deadman_and_keeps_the_ik_rate():
    pytest.importorskip("viser")
    from fuzzyarm.teleop.browser import TeleopPage

    page = TeleopPage(SessionConfig(input="browser", ik_rate=320.0,
                                    operator=OperatorConfig(clutch="c", deadman="d")))
    try:
        assert set(page.operator_buttons) == {"clutch", "deadman"}
        held = page.loop.source.buttons.held
        page.operator_buttons["clutch"].value = True  # (server-side, like a click)
        page.operator_buttons["deadman"].value = True
        assert held() == {"c", "d"}
        page.operator_buttons["clutch"].value = False
        assert held() == {"d"}
        assert page.loop.solver.substeps == 8
        page.rate.value = 80.0  # 320 IK steps per second: 4 per cycle at 80 Hz
        assert page.loop._pending["solver"].substeps == 4
    finally:
        page.server.stop()
    plain = TeleopPage(SessionConfig(input="browser"))
    try:
        assert plain.operator_buttons == {}
    finally:
        plain.server.stop()
