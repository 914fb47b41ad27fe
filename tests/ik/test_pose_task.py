"""The 6-D pose task on the arms: `ik fk`, `ik simulate` with pose targets, every solver."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.ik import SOLVERS, make_solver
from fuzzyarm.kinematics import ARMS, preset
from fuzzyarm.kinematics.rotations import (
    matrix_from_quaternion,
    matrix_from_rpy,
    quaternion_from_matrix,
)
from fuzzyarm.sim import linear_profile, simulate

READY = "0,-0.7853981633974483,0,-2.356194490192345,0,1.5707963267948966,0.7853981633974483"


def _json(capsys, argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_fk_prints_the_flange_pose(capsys):
    doc = _json(capsys, ["ik", "fk", "--robot", "panda", "--q", READY])
    robot = preset("panda")
    T = robot.pose(robot.q_home)
    np.testing.assert_allclose(doc["position"], T[:3, 3], atol=1e-12)
    np.testing.assert_allclose(matrix_from_quaternion(doc["quaternion"]), T[:3, :3], atol=1e-12)
    np.testing.assert_allclose(matrix_from_rpy(doc["rpy"]), T[:3, :3], atol=1e-12)
    assert (doc["unit"], doc["tip"], doc["within_limits"]) == ("m", "flange", True)
    hand = _json(capsys, ["ik", "fk", "--robot", "panda", "--tip", "hand_tcp", "--q", READY])
    assert hand["position"][2] == pytest.approx(T[2, 3] - 0.1034)


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "panda", "--q", "0,0,0"], "has 7 joints, got 3"),
    (["--robot", "panda", "--q", "0,nan,0,0,0,0,0"], "finite"),
    (["--robot", "ur5", "--q", "0"], "neither a preset"),
    (["--robot", "panda", "--tip", "nope", "--q", READY], "unknown tip"),
])
def test_fk_bad_input_is_one_line(capsys, argv, message):
    assert main(["ik", "fk", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize("name", ARMS)
def test_simulate_pose_target_on_every_arm(capsys, name):
    robot = preset(name)
    T = robot.pose(robot.q_home + 0.2)
    quat = ",".join(str(v) for v in quaternion_from_matrix(T[:3, :3]))
    doc = _json(capsys, ["ik", "simulate", "--robot", name, "--method", "dls", "--target",
                         ",".join(map(str, T[:3, 3])), "--quat", quat])
    assert doc["status"] == "ok"
    assert doc["final_error"] < 1e-9 and doc["final_orientation_error"] < 1e-9


def test_pose_options_need_a_pose_task(capsys):
    assert main(["ik", "simulate", "--robot", "planar2", "--target", "30,30", "--rpy",
                 "0,0,1"]) == 2
    assert "no pose task" in capsys.readouterr().err
    assert main(["ik", "simulate", "--robot", "panda", "--rpy", "0,0,1"]) == 2
    assert "give --target too" in capsys.readouterr().err


@pytest.mark.parametrize("method", [m for m in SOLVERS if m != "analytic"])  # 2-link only
def test_every_solver_tracks_a_pose_path_on_the_panda(method):
    """Position and orientation reach the target (a 0.15-m move with a 0.3-rad turn)."""
    robot = preset("panda")
    start = robot.fk(robot.q_home)
    T = robot.pose(robot.q_home + np.array([0.3, 0.2, -0.2, 0.3, 0.2, -0.2, 0.3]))
    goal = robot.task_from_pose(T[:3, 3], T[:3, :3], near=start)
    solver = make_solver(method, robot)
    result = simulate(robot, solver, linear_profile(start, goal, 3.0), robot.q_home, rate=50,
                      t_end=6.0)
    metrics = result.metrics()
    assert metrics["status"] in ("ok", "joint-limit")
    tol = 5e-3 if method in ("fikm", "transpose") else 1e-6
    assert metrics["final_error"] < tol and metrics["final_orientation_error"] < 5 * tol


def test_sweep_fikm_runs_on_an_arm(tmp_path, capsys):
    assert main(["sweep", "fikm", "--robot", "iiwa14", "--trajectories", "2", "--method",
                 "dls", "--executor", "serial", "--out", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "2 rows" in out and " m\n" in out
