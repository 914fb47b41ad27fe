"""Rotation maps of the 6-D pose task and the chain kernel's rotation rows."""

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import kernels, preset
from fuzzyarm.kinematics import rotations as rot


def _random_rotvecs(rng, count, near_pi=False):
    axis = rng.normal(size=(count, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    if near_pi:
        angle = np.pi - 10.0 ** rng.uniform(-12, -2, count)
    else:
        angle = rng.uniform(0, np.pi, count)
    return axis * angle[:, None]


@pytest.mark.parametrize("near_pi", [False, True])
def test_log_inverts_exp_everywhere(near_pi):
    rng = np.random.default_rng(0)
    R = rot.exp_map(_random_rotvecs(rng, 500, near_pi))
    for back in (rot.log_map(R), np.array([_kernel_log(M) for M in R])):
        np.testing.assert_allclose(rot.exp_map(back), R, atol=1e-12)
        assert np.all(np.linalg.norm(back, axis=1) <= np.pi + 1e-12)


def _kernel_log(R):
    T = np.eye(4)
    T[:3, :3] = R
    out = np.zeros(3)
    kernels.log_rotation(T, out)
    return out


def test_small_angles_and_identity():
    np.testing.assert_array_equal(rot.log_map(np.eye(3)), np.zeros(3))
    r = np.array([1e-9, -2e-9, 3e-9])
    np.testing.assert_allclose(rot.log_map(rot.exp_map(r)), r, rtol=1e-6)


def test_quaternion_and_rpy_round_trips():
    rng = np.random.default_rng(1)
    for r in _random_rotvecs(rng, 50):
        R = rot.exp_map(r)
        q = rot.quaternion_from_matrix(R)
        assert q[0] >= 0 and np.linalg.norm(q) == pytest.approx(1.0)
        np.testing.assert_allclose(rot.matrix_from_quaternion(q), R, atol=1e-12)
        np.testing.assert_allclose(rot.matrix_from_rpy(rot.rpy_from_matrix(R)), R, atol=1e-12)
    # URDF convention: rpy (0, 0, yaw) turns x toward y
    np.testing.assert_allclose(rot.matrix_from_rpy([0, 0, np.pi / 2]) @ [1, 0, 0], [0, 1, 0],
                               atol=1e-15)
    with pytest.raises(InputError, match="quaternion"):
        rot.matrix_from_quaternion([0, 0, 0, 0])
    with pytest.raises(InputError, match="quaternion"):
        rot.matrix_from_quaternion([1, 0, 0])


def test_unwrap_picks_the_nearer_representative():
    r = np.array([0, 0, np.pi - 0.1])
    other = rot.unwrap(r, np.array([0, 0, -np.pi]))
    np.testing.assert_allclose(rot.exp_map(other), rot.exp_map(r), atol=1e-12)
    np.testing.assert_allclose(other, [0, 0, -np.pi - 0.1])


@pytest.mark.parametrize("name", ["panda", "iiwa14", "gen3"])
def test_pose_task_jacobian_drives_the_rotation_error(name):
    """Angular rows: task_error(f(q + h e_j), f(q)) / h → J[:, j] (base-frame rotation)."""
    robot = preset(name)
    rng = np.random.default_rng(2)
    q = robot.q_home + rng.uniform(-0.3, 0.3, robot.n)
    x, J = robot.fk_jacobian(q)
    h = 1e-7
    for j in range(robot.n):
        dq = np.zeros(robot.n)
        dq[j] = h
        np.testing.assert_allclose(robot.task_error(robot.fk(q + dq), x) / h, J[:, j],
                                   atol=2e-6)
    np.testing.assert_allclose(robot.fk(q[None])[0], x, atol=1e-13)
    np.testing.assert_allclose(robot.jacobian(q[None])[0], J, atol=1e-13)


def test_task_from_pose():
    robot = preset("panda")
    T = robot.pose(robot.q_home)
    x = robot.task_from_pose(T[:3, 3], T[:3, :3])
    np.testing.assert_allclose(robot.task_error(x, robot.fk(robot.q_home)), 0, atol=1e-12)
    with pytest.raises(InputError, match="orientation"):
        robot.task_from_pose(T[:3, 3])
    with pytest.raises(InputError, match="3 finite"):
        robot.task_from_pose([0, np.nan, 0], T[:3, :3])
    with pytest.raises(InputError, match="joint-defined"):
        preset("sm2").task_from_pose([0, 0, 0])
