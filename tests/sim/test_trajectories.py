"""Reference trajectories (SPEC §5.3)."""

import numpy as np
import pytest

from fuzzyarm.infra.errors import DefinitionError
from fuzzyarm.kinematics import preset
from fuzzyarm.sim import ellipse3, joint_linear, linear, linear_profile, profile_s


def test_profile_test_values():
    """SPEC §5.3 item 2, normalised, t_set = 5 s, 1-s ramps."""
    t = [0.5, 1.0, 2.5, 4.0, 4.5]
    np.testing.assert_allclose(profile_s(t, 5.0), [0.03125, 0.125, 0.5, 0.875, 0.96875])
    assert profile_s(0.0, 5.0) == 0.0 and profile_s(5.0, 5.0) == 1.0 and profile_s(9, 5.0) == 1


def test_profile_velocity_is_trapezoidal():
    t = np.linspace(0, 5, 5001)
    v = np.gradient(profile_s(t, 5.0), t)
    np.testing.assert_allclose(v[(t > 1.05) & (t < 3.95)], 0.25, atol=1e-9)
    assert v[np.searchsorted(t, 0.5)] == pytest.approx(0.125, abs=1e-3)


def test_linear_constant_velocity_and_hold():
    traj = linear([0, 0], [10, -20], 5.0)
    np.testing.assert_allclose(traj(2.5), [5, -10])
    np.testing.assert_allclose(traj(np.array([5.0, 6.0, 7.0])), [[10, -20]] * 3)
    assert traj(np.array([0.0, 1.0])).shape == (2, 2)


def test_linear_profile_positions():
    traj = linear_profile([1, 1], [9, 1], 5.0)
    np.testing.assert_allclose(traj(1.0), [2.0, 1.0])
    np.testing.assert_allclose(traj(6.5), [9.0, 1.0])


def test_ellipse3_passes_via_radially_and_reaches_target():
    """Example 3 of the report: start (22.557, −28.425), via (60, 0), target (30, 30)."""
    start = preset("planar2").fk(np.array([-2.0, 2.2]))
    traj = ellipse3(start, [60, 0], [30, 30], 5.0)
    t = np.linspace(0, 5, 20001)
    path = traj(t)
    np.testing.assert_allclose(path[0], start, atol=1e-9)
    np.testing.assert_allclose(traj(5.0), [30, 30], atol=1e-9)
    np.testing.assert_allclose(traj(7.0), [30, 30], atol=1e-9)
    k = np.argmin(np.linalg.norm(path - [60, 0], axis=1))
    assert np.linalg.norm(path[k] - [60, 0]) < 1e-2
    tangent = path[k + 5] - path[k - 5]
    assert abs(tangent[0]) / np.linalg.norm(tangent) < 1e-2  # ⟂ radius (the x-axis)
    assert path[:, 0].max() <= 60 + 1e-9  # never beyond the via's radial coordinate


def test_ellipse3_axis_aligned_quarter_matches_spec_construction():
    """First quarter: centre (p0_x, pm_y), semi-axes (pm_x − p0_x, pm_y − p0_y)."""
    traj = ellipse3([20, -30], [60, 0], [30, 30], 5.0)
    path = traj(np.linspace(0, 5, 4001))
    first = path[path[:, 1] < 0]
    u = (first[:, 0] - 20) / 40
    w = (first[:, 1] - 0) / 30
    np.testing.assert_allclose(u**2 + w**2, 1.0, atol=1e-5)


def test_ellipse3_rotated_case_is_rotation_equivariant():
    angle = 0.7
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    a = ellipse3([20, -30], [60, 0], [30, 30], 5.0)
    b = ellipse3(R @ [20, -30], R @ [60, 0], R @ [30, 30], 5.0)
    t = np.linspace(0, 5, 101)
    np.testing.assert_allclose(b(t), a(t) @ R.T, atol=1e-9)


def test_ellipse3_position_rows_with_orientation():
    start = np.array([50.0, 0.0, 10.0, 1.0, 0.0, 0.0])
    target = np.array([40.0, 20.0, 10.0, 2.0, 0.0, 0.0])
    traj = ellipse3(start, [60.0, 0.0, 0.0], target, 5.0, position_rows=(0, 1, 2))
    assert traj(2.5)[3] == pytest.approx(1.5)
    np.testing.assert_allclose(traj(5.0), target, atol=1e-9)


def test_joint_linear_follows_forward_kinematics():
    robot = preset("planar2")
    traj = joint_linear(robot, [-2.0, 2.2], [0.0, 1.0], 5.0)
    np.testing.assert_allclose(traj(2.5), robot.fk(np.array([-1.0, 1.6])))
    np.testing.assert_allclose(traj(6.0), robot.fk(np.array([0.0, 1.0])))


def test_bad_trajectory_definitions():
    with pytest.raises(DefinitionError, match="t_set"):
        linear([0, 0], [1, 1], 0.0)
    with pytest.raises(DefinitionError, match="t_ramp"):
        linear_profile([0, 0], [1, 1], 1.5, t_ramp=1.0)
    with pytest.raises(DefinitionError, match="finite"):
        linear([0, np.nan], [1, 1], 5.0)
    with pytest.raises(DefinitionError, match="origin"):
        ellipse3([1, 1], [0, 0], [2, 2], 5.0)
    with pytest.raises(DefinitionError, match="start has 2"):
        linear([0, 0], [1, 1, 1], 5.0)
