"""`ik bench`: TRAC-IK's protocol on the arms (small runs; the measured table is in docs)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.ik import make_solver
from fuzzyarm.ik.bench import BenchSpec, run_bench, solve, targets
from fuzzyarm.kinematics import preset
from fuzzyarm.kinematics.kernels import chain_pose_error


def test_targets_are_seeded_and_within_limits():
    robot = preset("panda")
    q, poses, starts = targets(robot, 20, 4)
    assert robot.within_limits(q).all() and robot.within_limits(starts).all()
    np.testing.assert_array_equal(q, targets(robot, 20, 4)[0])
    np.testing.assert_allclose(poses[3], robot.pose(q[3]), atol=1e-15)


def test_pose_error_kernel_is_the_task_error():
    robot = preset("gen3")
    q = robot.q_home + 0.3
    T = robot.pose(robot.q_home - 0.2)
    e = np.empty(6)
    chain_pose_error(robot.frames, robot.axes, q, T, e)
    target = robot.task_from_pose(T[:3, 3], T[:3, :3])
    np.testing.assert_allclose(e, robot.task_error(target, robot.fk(q)), atol=1e-12)


def test_a_solve_meets_the_tolerance():
    robot = preset("iiwa14")
    q_goal = robot.q_home + np.array([0.2, -0.1, 0.3, 0.2, -0.2, 0.1, 0.4])
    attempt = solve(robot, make_solver("dls", robot), robot.pose(q_goal), robot.q_home.copy(),
                    1e-5, 1.0, 200)
    assert attempt.converged and attempt.iterations < 50


def test_bench_json_fields(capsys):
    assert main(["ik", "bench", "--robot", "panda", "--poses", "4", "--method", "dls,dls+rr",
                 "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for column in ("methods", "random_start"):
        assert set(doc[column]) == {"dls", "dls+rr"}
        for row in doc[column].values():
            assert {"solve_rate", "median_ms", "p99_ms", "solve_rate_iterations"} <= set(row)
            assert 0.0 <= row["solve_rate"] <= 1.0
    assert doc["trac_ik"]["solve_rate"] == pytest.approx(0.997)


def test_restarts_solve_every_pose_in_the_iteration_view():
    doc = run_bench(preset("panda"), BenchSpec(poses=10, seed=1, methods=("dls+rr",),
                                               time_limit=1e-4, iterations=1000))
    assert doc["methods"]["dls+rr"]["solve_rate_iterations"] == 1.0


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "sm2"], "no 6-D pose task"),
    (["--robot", "panda", "--poses", "0"], "--poses"),
    (["--robot", "panda", "--method", "nope"], "unknown IK method"),
    (["--robot", "panda", "--tol", "0"], "tol must be positive"),
])
def test_bench_bad_input(capsys, argv, message):
    assert main(["ik", "bench", *argv]) == 2
    assert message in capsys.readouterr().err


def test_urdf_of_the_model_loads_back_with_the_same_kinematics(tmp_path):
    pytest.importorskip("yourdfpy")
    from fuzzyarm.ik.peers import urdf_text
    from fuzzyarm.kinematics import load_robot

    robot = preset("gen3")
    path = tmp_path / "gen3.urdf"
    path.write_text(urdf_text(robot))
    back = load_robot(path, tip="tip")
    q = robot.q_home + 0.4
    np.testing.assert_allclose(back.pose(q), robot.pose(q), atol=1e-12)


def test_ikpy_peer_when_installed():
    pytest.importorskip("ikpy")
    doc = run_bench(preset("iiwa14"), BenchSpec(poses=2, seed=0, methods=("dls", "ikpy")))
    assert set(doc["methods"]) == {"dls", "ikpy"} and doc["best"] == "dls"
    assert doc["time_ratios"]["dls"] == 1.0
