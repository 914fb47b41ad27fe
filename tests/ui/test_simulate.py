"""The workbench's Simulate logic without a browser: a run is `ik simulate`'s run."""

from __future__ import annotations

import contextlib
import io
import json
import threading

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.infra.errors import DefinitionError, FuzzyarmError, InputError
from fuzzyarm.sim import SimResult
from fuzzyarm.ui import simulate as sim


def cli_json(argv: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return json.loads(out.getvalue())


def same_metrics(a: dict, b: dict) -> None:
    """Equal but for the solver's measured step time."""
    assert {k: v for k, v in a.items() if k != "step_us"} == \
        {k: v for k, v in b.items() if k != "step_us"}


@pytest.mark.parametrize(("form", "argv"), [
    (sim.SimForm(), []),
    (sim.SimForm(robot="planar3", method="fikm", scheme=2, params="report-fit", rate=50.0,
                 t_set=3.0, t_end=4.0),
     ["--robot", "planar3", "--method", "fikm", "--scheme", "2", "--params", "report-fit",
      "--rate", "50", "--t-set", "3", "--t-end", "4"]),
    (sim.SimForm(trajectory="linear", target="50, 20", q0="-1.2, 1.9",
                 options="damping=0.5"),
     ["--trajectory", "linear", "--target", "50,20", "--q0=-1.2,1.9", "--option",
      "damping=0.5"]),
    (sim.SimForm(trajectory="linear-profile", target="50, 20", t_ramp=2.0),
     ["--trajectory", "linear-profile", "--target", "50,20", "--t-ramp", "2"]),
    (sim.SimForm(method="fikm", steps=40), ["--method", "fikm", "--steps", "40"]),
])
def test_a_run_has_the_metrics_of_ik_simulate_json(form, argv):
    run = sim.run(form)
    same_metrics(run.summary, cli_json(["ik", "simulate", "--json", *argv]))
    assert run.robot is not None and run.result.cycles == run.summary["cycles"]


def test_params_and_scheme_apply_to_the_fikm_only():
    args = sim.namespace(sim.SimForm(method="dls", scheme=3, params="report-fit"),
                         sim.robot_of(sim.SimForm(), None))
    assert args.scheme is None and args.params is None


def test_open_loop_and_typed_link_lengths():
    closed = sim.run(sim.SimForm(robot=sim.LINKS, lengths="30, 30, 10", q0="0.3, 0.6, 0.6"))
    opened = sim.run(sim.SimForm(robot=sim.LINKS, lengths="30, 30, 10", q0="0.3, 0.6, 0.6",
                                 closed_loop=False))
    assert closed.result.config["closed_loop"] and not opened.result.config["closed_loop"]
    assert closed.robot.n == 3 and closed.summary["status"] == "ok"
    assert not np.array_equal(closed.result.q, opened.result.q)


@pytest.mark.parametrize(("form", "error"), [
    (sim.SimForm(robot=sim.LINKS, lengths="30, -1"), DefinitionError),
    (sim.SimForm(robot=sim.LINKS, lengths="a, b"), InputError),
    (sim.SimForm(robot=sim.FILE), InputError),
    (sim.SimForm(target="1e308, 0"), InputError),
    (sim.SimForm(q0="1, 2, 3"), InputError),
    (sim.SimForm(rate=0.0), InputError),
    (sim.SimForm(t_end=2.0), InputError),
    (sim.SimForm(options="nonsense"), InputError),
])
def test_bad_input_is_a_fuzzyarm_error(form, error):
    with pytest.raises(error):
        sim.run(form)


def test_progress_and_cancel():
    seen: list[int] = []
    sim.run(sim.SimForm(), progress=seen.append)
    assert seen and seen == sorted(seen) and seen[-1] <= sim.cycles(sim.SimForm())
    cancel = threading.Event()

    def stop_soon(k: int) -> None:
        if k >= 64:
            cancel.set()

    with pytest.raises(sim.Cancelled):
        sim.run(sim.SimForm(t_end=50.0), progress=stop_soon, cancel=cancel)


def test_uploaded_robot_description():
    text = b"name: two\ntype: planar\nlengths: [30, 25]\nq_home: [0.4, 0.8]\n"
    robot = sim.robot_from_upload("two.yaml", text)
    run = sim.run(sim.SimForm(robot=sim.FILE), uploaded=robot)
    assert run.robot.name == "two" and run.summary["status"] == "ok"
    assert sim.robot_from_upload("two.json", json.dumps(
        {"type": "planar", "lengths": [1, 2]}).encode()).n == 2
    for name, content in [("a.yaml", b"lengths: [1, 2"), ("a.json", b"{"),
                          ("a.yaml", b"lengths: " + b"[" * 3000 + b"]" * 3000),
                          ("a.yaml", b"\xff\xfe\x00"), ("a.urdf", b"<robot/>"),
                          ("a.yaml", b""), ("a.yaml", b"x" * (sim.MAX_TEXT_UPLOAD + 1)),
                          ("a.yaml", b"type: planar\nlengths: [1, 2]\nwheels: 3\n")]:
        with pytest.raises(FuzzyarmError):
            sim.robot_from_upload(name, content)


def test_mode_1_steps_and_refused_step_counts():
    assert sim.cycles(sim.SimForm(steps=40)) == 40 and sim.cycles(sim.SimForm()) == 280
    for bad in (-1, 2.5, float("nan"), "x"):
        with pytest.raises((FuzzyarmError, ValueError)):
            sim.cycles(sim.SimForm(steps=bad))


TWO_LINK_URDF = b"""<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/><link name="upper"/><link name="fore"/><link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="40 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/><child link="tool"/><origin xyz="40 0 0" rpy="0 0 0"/>
  </joint>
</robot>
"""


def test_an_uploaded_urdf_runs_like_the_planar_arm_it_describes():
    pytest.importorskip("yourdfpy")
    robot = sim.robot_from_upload("two.urdf", TWO_LINK_URDF)
    assert robot.name == "two_link" and robot.n == 2
    run = sim.run(sim.SimForm(robot=sim.FILE, q0="-2.0, 2.2", target="30, 30, 0",
                              trajectory="linear"), uploaded=robot)
    assert run.summary["status"] == "ok"
    np.testing.assert_allclose(run.result.x[-1][:2], [30.0, 30.0], atol=1e-3)
    with pytest.raises(FuzzyarmError, match=r"broken\.urdf"):
        sim.robot_from_upload("broken.urdf", b"<robot name='x'><joint></robot>")


def test_an_uploaded_fikm_parameter_set_runs_as_the_same_file_does(tmp_path):
    content = json.dumps({"name": "mine", "params": {"c_rho": 0.5, "s": 1.5}}).encode()
    params = sim.params_from_upload("mine.json", content)
    assert params == {"c_rho": 0.5, "s": 1.5}
    path = tmp_path / "mine.json"
    path.write_bytes(content)
    form = sim.SimForm(robot="planar3", method="fikm", params=sim.FILE)
    run = sim.run(form, uploaded_params=params)
    same_metrics(run.summary, cli_json(["ik", "simulate", "--json", "--robot", "planar3",
                                        "--method", "fikm", "--params", str(path)]))
    with pytest.raises(FuzzyarmError, match="upload a FIKM parameter set"):
        sim.run(form)
    for name, content in [("a.json", b"{"), ("a.json", b'{"params": {"c_small": 0.5}}'),
                          ("a.json", b'{"params": {"nope": 1}}'), ("a.yaml", b"params: {}"),
                          ("a.json", b'[1]')]:
        with pytest.raises(FuzzyarmError):
            sim.params_from_upload(name, content)


def test_recording_keeps_every_kth_cycle_and_chosen_diagnostics(tmp_path):
    result = sim.run(sim.SimForm()).result
    rec = sim.recorded(result, 7, ("step_us",))
    assert list(rec.diagnostics) == ["step_us"]
    assert len(rec.t) == len(rec.dq) + 1 and rec.t[-1] == result.t[-1]
    np.testing.assert_array_equal(rec.q[1], result.q[7])
    np.testing.assert_array_equal(rec.dq[1], result.dq[7])
    back = SimResult.load(rec.save(tmp_path / "r.npz"))
    np.testing.assert_array_equal(back.q, rec.q)
    assert back.config["decimation"] == 7
    assert sim.recorded(result).cycles == result.cycles
    with pytest.raises(InputError):
        sim.recorded(result, 0)


@pytest.mark.parametrize("suffix", sim.RUN_SUFFIXES)
def test_saved_runs_are_the_files_of_ik_simulate(tmp_path, suffix):
    path = tmp_path / f"cli{suffix}"
    cli_json(["ik", "simulate", "--json", "--save", str(path)])
    loaded = sim.load_run(path)
    same_metrics(loaded.summary, cli_json(["ik", "simulate", "--load", str(path), "--json"]))
    upload = sim.load_run_upload(f"up{suffix}", sim.run_bytes(loaded.result, suffix))
    same_metrics(upload.summary, loaded.summary)
    np.testing.assert_array_equal(upload.result.q, loaded.result.q)
    assert loaded.robot is not None and loaded.robot.name == "planar2"
    with pytest.raises(InputError):
        sim.load_run_upload("x.txt", b"1")


def test_malformed_run_upload_is_refused():
    for name, content in [("a.csv", b"t,x\n1,2\n"), ("a.json", b"{}"), ("a.npz", b"PK")]:
        with pytest.raises(FuzzyarmError):
            sim.load_run_upload(name, content)


def test_playback_seek_tick_and_end():
    pb = sim.Playback(t=np.arange(11) / 10.0)
    pb.seek(4)
    assert pb.frame == 4 and not pb.tick(1.0)
    pb.playing, pb.speed = True, 2.0
    assert pb.tick(0.1) and pb.frame == 6
    pb.tick(10.0)
    assert pb.frame == 10 and not pb.playing
    pb.seek(99)
    assert pb.frame == 10
    pb.seek(-3)
    assert pb.frame == 0


def test_dragging_finds_joint_angles_for_a_point():
    robot = sim.robot_of(sim.SimForm(), None)
    q = sim.q_reaching(robot, robot.q_home, np.array([30.0, 40.0, 0.0]))
    np.testing.assert_allclose(robot.fk(q), [30.0, 40.0], atol=1e-4)
    far = sim.q_reaching(robot, robot.q_home, np.array([500.0, 0.0]))
    assert np.isfinite(far).all() and np.linalg.norm(robot.fk(far)) > 50.0  # stretched out
    sm2 = sim.robot_of(sim.SimForm(robot="sm2"), None)
    goal = sm2.fk(sm2.q_home)[:3] + np.array([3.0, -2.0, 1.0])
    q = sim.q_reaching(sm2, sm2.q_home, goal)
    np.testing.assert_allclose(sm2.fk(q)[:3], goal, atol=1e-4)
    np.testing.assert_allclose(sm2.fk(q)[3:], sm2.fk(sm2.q_home)[3:], atol=1e-4)
