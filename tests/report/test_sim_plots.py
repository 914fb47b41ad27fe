"""Simulation figures: drawn from fresh or reloaded results, PNG and SVG, 2-D and 3-D."""

import numpy as np
import pytest

from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import planar, preset
from fuzzyarm.report.sim_plots import plot_errors, plot_joints, plot_path, plot_result
from fuzzyarm.sim import SimResult, ellipse3, linear_profile, simulate


@pytest.fixture(scope="module")
def planar_run():
    robot = preset("planar2")
    q0 = np.array([-2.0, 2.2])
    traj = ellipse3(robot.fk(q0), [60, 0], [30, 30], 5.0)
    return simulate(robot, make_solver("dls", robot), traj, q0, t_end=6)


def test_every_figure_from_a_reloaded_result(tmp_path, planar_run):
    saved = SimResult.load(planar_run.save(tmp_path / "run.npz"))
    for fn, name in ((plot_path, "path.png"), (plot_errors, "errors.svg"),
                     (plot_joints, "joints.png"), (plot_result, "all.svg")):
        out = fn(saved, tmp_path / name)
        data = out.read_bytes()
        assert data.startswith(b"\x89PNG") if name.endswith(".png") else b"<svg" in data[:500]
    assert not list(tmp_path.glob(".*"))


def test_sm2_path_is_drawn_in_3d(tmp_path):
    robot = preset("sm2")
    x0 = robot.fk(robot.q_home)
    traj = linear_profile(x0, x0 + np.array([8.0, 6.0, -4.0, 0, 0, 0]), 2.0)
    res = simulate(robot, make_solver("dls", robot), traj, robot.q_home, t_end=2.5)
    svg = plot_path(res, tmp_path / "sm2.svg").read_text()
    assert "z [in]" in svg


def test_custom_robot_with_and_without_arm(tmp_path):
    robot = planar([30, 20], name="custom", q_home=[0.3, 0.9])
    traj = linear_profile(robot.fk(robot.q_home), [20, 30], 2.0)
    res = simulate(robot, make_solver("sdls", robot), traj, robot.q_home, t_end=2.5)
    with_arm = plot_path(res, tmp_path / "arm.svg", robot=robot).read_text()
    without = plot_path(res, tmp_path / "noarm.svg").read_text()  # not a preset: no arm
    assert "arm" in with_arm and len(without) < len(with_arm)


def test_unknown_figure_format(tmp_path, planar_run):
    with pytest.raises(InputError, match=r"\.png, \.svg or \.pdf"):
        plot_errors(planar_run, tmp_path / "errors.jpg")
    assert not list(tmp_path.iterdir())
