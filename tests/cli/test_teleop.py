"""`fuzzyarm teleop`: headless sessions, JSON fields, replay with a gap, logs, plots, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.cli.teleop import ROBOTS
from fuzzyarm.teleop import SessionLog, SimulatedClock, TaskMap
from fuzzyarm.teleop.session import ROBOTS as SESSION_ROBOTS

FIELDS = ("rate_hz", "cycles", "missed_deadlines", "compute_us_p50", "compute_us_p99",
          "jitter_us_p99", "max_error", "rms_error", "final_error", "watchdog_trips",
          "limit_hits", "status")


def test_robot_names_mirror_the_session_module():
    assert ROBOTS == SESSION_ROBOTS


def run_json(capsys, *argv):
    assert main(["teleop", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_headless_bird_session_reports_every_field(capsys):
    out = run_json(capsys, "--robot", "sm2", "--headless", "--input", "bird", "--rate", "40",
                   "--duration", "2", "--no-realtime")
    for name in FIELDS:
        assert name in out, name
    assert out["cycles"] == 80 and out["missed_deadlines"] == 0 and out["status"] == "ok"
    assert out["rms_error"] < 2.0 and out["watchdog_trips"] == 0


class ExactWallClock(SimulatedClock):
    """The wall clock's place in a real-time session, without its time: ``wait_until`` reaches
    each deadline at once, so the loop's real-time bookkeeping runs on exact numbers."""

    realtime = True

    def __init__(self, spin: float = 2e-3, priority: int | None = None) -> None:
        super().__init__()


def test_real_time_session_reports_its_rate_and_deadlines(capsys, monkeypatch):
    monkeypatch.setattr("fuzzyarm.teleop.clock.WallClock", ExactWallClock)
    out = run_json(capsys, "--robot", "sm2", "--headless", "--rate", "40", "--duration", "1")
    assert out["realtime"] is True and out["missed_deadlines"] == 0
    assert out["cycles"] == 40 and out["rate_hz"] == pytest.approx(40.0)


@pytest.mark.realtime
def test_real_time_session_at_40_hz_keeps_its_deadlines(capsys):
    out = run_json(capsys, "--robot", "sm2", "--headless", "--rate", "40", "--duration", "1")
    # generous (this step runs alone in .ci/run, but the machine may be shared): at most
    # 10 % of the deadlines missed, and the rate achieved within 10 % of 40 Hz
    assert out["realtime"] is True and out["missed_deadlines"] <= 4
    assert out["cycles"] >= 36 and 36.0 <= out["rate_hz"] <= 41.0


def write_stream(path, robot_name="sm2-planar3", gap=(1.0, 2.0), t_end=3.0):
    from fuzzyarm.kinematics import preset

    robot = preset(robot_name)
    tm = TaskMap(robot)
    x0 = robot.fk(robot.q_home)
    lines = ["t,x,y,z,alpha,gamma"]
    for t in np.arange(0.0, t_end, 0.05):
        if gap[0] <= t < gap[1]:
            continue
        pose = tm.pose(x0 + np.array([2.0, 1.0]) * t / t_end)
        lines.append(",".join(repr(float(v)) for v in (t, *pose)))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_replayed_gap_trips_the_watchdog_and_holds_the_arm_still(tmp_path, capsys):
    stream = write_stream(tmp_path / "gap.csv")
    log_path = tmp_path / "session.csv"
    out = run_json(capsys, "--robot", "sm2-planar3", "--headless", "--input", "replay",
                   str(stream), "--no-realtime", "--rate", "40", "--log", str(log_path))
    assert out["watchdog_trips"] == 2  # the gap, and the end of the file 1 s before the end
    log = SessionLog.load(log_path)
    t, hold = log.column("t"), log.column("watchdog") > 0
    gap = hold & (t > 1.2) & (t < 1.95)
    assert gap.sum() >= 25
    q = np.column_stack([log.column(f"q{j}") for j in (1, 2, 3)])[gap]
    assert np.ptp(q, axis=0).max() == 0.0
    assert log.cycles == 158  # the file's 2.95 s + 1 s = 3.95 s at 40 Hz


def test_log_replays_as_input_and_plots(tmp_path, capsys):
    log_path = tmp_path / "bird.csv"
    first = run_json(capsys, "--robot", "sm2", "--headless", "--no-realtime", "--duration",
                     "3", "--log", str(log_path))
    again = run_json(capsys, "--robot", "sm2", "--headless", "--no-realtime", "--duration",
                     "3", "--input", "replay", str(log_path))
    assert again["max_error"] == first["max_error"]
    assert again["final_error"] == first["final_error"]
    figure = tmp_path / "fig.png"
    assert main(["teleop", "plot", str(log_path), "-o", str(figure)]) == 0
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_text_summary_and_other_methods(capsys):
    assert main(["teleop", "--robot", "sm2-planar3", "--headless", "--no-realtime",
                 "--duration", "1", "--method", "dls", "--singularity", "17,30",
                 "--bird-noise", "noisy", "--feedback", "measured"]) == 0
    out = capsys.readouterr().out
    assert "sm2-planar3 / dls / bird -> kinematic at 40 Hz (simulated time)" in out
    assert "tracking error max" in out


@pytest.mark.parametrize("argv,message", [
    (["--input", "replay"], "exactly one FILE"),
    (["--input", "bird", "x.csv"], "takes no file"),
    (["--input", "joystick"], "use bird, replay FILE or browser"),
    (["--input", "browser", "--headless"], "drop --headless"),
    (["--method", "dls", "--scheme", "2"], "--scheme applies"),
    (["--rate", "nan"], "--rate must be a positive"),
    (["--rate", "-5"], "--rate must be a positive"),
    (["--rate", "1e9"], "loop: --rate must be in"),
    (["--singularity", "30,17"], "singularity thresholds"),
    (["--singularity", "17"], "two condition numbers"),
    (["--scale", "0"], "non-zero"),
    (["--offset", "1,2"], "--offset 5 values"),
    (["--q0", "0,0"], "q0 must be 7"),
    (["--q0", "0,0,9,0,0,0,0"], "outside the joint limits"),
    (["--watchdog", "0"], "watchdog timeout"),
    (["--log", "out.txt"], ".csv or .npz"),
    (["--option", "c_dx=7"], "`c_dx` must be in"),
])
def test_user_mistakes_are_one_line_errors(capsys, argv, message):
    code = main(["teleop", "--headless", "--no-realtime", "--duration", "1", *argv])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_no_realtime_without_a_duration_is_refused(capsys):
    assert main(["teleop", "--headless", "--no-realtime"]) == 2
    assert "--duration" in capsys.readouterr().err


def test_bad_replay_and_log_files_name_the_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z,alpha,gamma\n0,1,2,3,4,5\n0.1,1,2,oops,4,5\n")
    assert main(["teleop", "--headless", "--input", "replay", str(bad)]) == 2
    assert f"{bad}:3:" in capsys.readouterr().err
    assert main(["teleop", "plot", str(bad)]) == 2
    assert "not a teleoperation log" in capsys.readouterr().err
    assert main(["teleop", "plot", str(tmp_path / "none.csv")]) == 2
    assert "no such log" in capsys.readouterr().err


def test_unwritable_log_is_a_clear_error(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["teleop", "--headless", "--no-realtime", "--duration", "1", "--log",
                 str(blocker / "log.csv")]) == 2
    assert "--log" in capsys.readouterr().err


def test_study_quick_writes_claims_and_figures(tmp_path, capsys):
    assert main(["teleop", "study", "--quick", "--out", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "3-link teleoperation" in out and "7-DOF teleoperation" in out
    claims = json.loads((tmp_path / "claims.json").read_text())  # keyed by id
    assert len(claims) == 8 and all(k.startswith("teleop.") for k in claims)
    assert "teleop.spatial.works_15hz.seeded" in claims
    assert (tmp_path / "teleop_planar_kinematic.png").is_file()
    assert (tmp_path / "teleop_study.md").read_text().startswith("# Teleoperation study")


# ---- operator devices and features (issue #23) ----------------------------------------------
@pytest.fixture
def fake_module(monkeypatch):
    """``fake_module(name, **attrs)``: an importable stand-in for hid or evdev."""
    import sys
    import types

    def install(name, **attrs):
        module = types.ModuleType(name)
        module.__dict__.update(attrs)
        monkeypatch.setitem(sys.modules, name, module)
        return module
    return install


def one_line_error(capsys, *argv):
    code = main(["teleop", "--headless", "--no-realtime", "--duration", "1", *argv])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err, err
    assert len(err.strip().splitlines()) == 1, err
    return err


def test_no_device_or_no_permission_is_one_line_with_the_fix(capsys, fake_module,
                                                              monkeypatch):
    import sys

    from fuzzyarm.teleop.devices import gamepad, spacemouse

    monkeypatch.setitem(sys.modules, "hid", None)  # hidapi not installed
    assert "pip install 'fuzzyarm[devices]'" in one_line_error(capsys, "--input", "spacemouse")
    fake_module("hid", enumerate=lambda: [], device=object)
    assert "lsusb" in one_line_error(capsys, "--input", "spacemouse")

    class Denied:
        def open_path(self, path):
            raise OSError("open failed")

    info = {"vendor_id": 0x256F, "product_id": 0xC635, "path": b"/dev/hidraw7",
            "usage_page": 1, "usage": 8}
    fake_module("hid", enumerate=lambda: [info], device=Denied)
    monkeypatch.setattr(spacemouse.os, "access", lambda path, mode: False)
    err = one_line_error(capsys, "--input", "spacemouse")
    assert "permission denied" in err and "udev" in err

    def denied(path):
        raise PermissionError(13, "Permission denied")

    fake_module("evdev", InputDevice=denied)
    monkeypatch.setattr(gamepad.glob, "glob", lambda pattern: ["/dev/input/event3"])
    err = one_line_error(capsys, "--input", "gamepad")
    assert "permission denied on /dev/input/event3" in err and "udev rule" in err
    monkeypatch.setattr(gamepad.glob, "glob", lambda pattern: [])
    assert "no gamepad found" in one_line_error(capsys, "--input", "gamepad")


def test_gamepad_session_from_a_recorded_sequence(capsys, monkeypatch):
    from fuzzyarm.teleop.devices import Gamepad, RecordedTransport
    from fuzzyarm.teleop.devices import gamepad as gp

    events = [(0.2, (gp.EV_ABS, gp.ABS_X, 32767)), (1.0, (gp.EV_KEY, 0x137, 1)),  # rb: clutch
              (1.5, (gp.EV_KEY, 0x137, 0)), (2.0, (gp.EV_ABS, gp.ABS_X, 0))]
    paths = []

    def open_device(kind, path):
        paths.append((kind, path))
        return Gamepad(RecordedTransport(events))

    monkeypatch.setattr("fuzzyarm.teleop.devices.open_device", open_device)
    out = run_json(capsys, "--headless", "--no-realtime", "--duration", "3", "--input",
                   "gamepad", "/dev/input/event5", "--speed", "4,0.5", "--ik-substeps", "4")
    assert paths == [("gamepad", "/dev/input/event5")]
    assert out["input"] == "gamepad" and out["device"] == "gamepad"
    assert out["operator"] == "velocity" and out["ik_substeps"] == 4
    assert out["clutch_engagements"] == 1 and out["operator_holds"] == 20
    assert out["status"] == "ok" and out["watchdog_trips"] == 0


def test_operator_flags_on_the_bird_and_a_parquet_log_replays(tmp_path, capsys):
    pytest.importorskip("pyarrow")
    log_path = tmp_path / "bird.parquet"
    first = run_json(capsys, "--headless", "--no-realtime", "--duration", "3", "--max-jump",
                     "2,0.4", "--device-frame", "0,0,0", "--scale", "1,1,1,1,1,1",
                     "--ik-rate", "320", "--smoothing", "fir", "--log", str(log_path))
    assert first["operator"] == "absolute" and first["ik_substeps"] == 8
    assert first["smoothing"] == "fir" and first["samples_glitched"] == 0
    log = SessionLog.load(log_path)
    assert log.meta["smoothing"] == "fir" and "sp7" in log.columns
    again = run_json(capsys, "--headless", "--no-realtime", "--duration", "3", "--input",
                     "replay", str(log_path), "--ik-rate", "320", "--smoothing", "fir")
    assert again["max_error"] == pytest.approx(first["max_error"], abs=1e-9)
    text = tmp_path / "bird.csv"
    assert main(["teleop", "--headless", "--no-realtime", "--duration", "3", "--input",
                 "replay", str(log_path), "--log", str(text)]) == 0
    assert "operator" not in SessionLog.load(text).columns


@pytest.mark.parametrize("argv,message", [
    (["--speed", "1,1"], "--speed applies to --input spacemouse or gamepad only"),
    (["--axes", "x"], "--axes applies to"),
    (["--scale", "1,1,1,1"], "--scale takes 1, 3 or 6 factors"),
    (["--scale", "1,1,1,1,0,1"], "non-zero"),
    (["--device-frame", "1,2"], "--device-frame takes three angles"),
    (["--max-jump", "3"], "--max-jump takes two bounds"),
    (["--smoothing-limits", "1,40,1600"], "--smoothing-limits needs --smoothing"),
    (["--smoothing", "fir", "--smoothing-limits", "1,40"], "three bounds"),
    (["--ik-substeps", "0"], "--ik-substeps must be a whole number"),
    (["--ik-rate", "-1"], "--ik-rate must be a positive"),
    (["--input", "gamepad", "a", "b"], "at most one device PATH"),
    (["--input", "gamepad", "--offset", "0,0,0,0,0"], "--offset applies to bird"),
])
def test_operator_mistakes_are_one_line_errors(capsys, argv, message):
    assert message in one_line_error(capsys, *argv)


def test_ik_substeps_and_ik_rate_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["teleop", "--headless", "--ik-substeps", "2", "--ik-rate", "320"])
    assert exit_.value.code == 2 and "not allowed with" in capsys.readouterr().err
