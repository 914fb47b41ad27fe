"""Generic chains: Jacobians vs finite differences, batching, DH conventions, kernels, limits."""

import math

import numpy as np
import pytest

from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.kinematics import from_dh, planar, preset

# A generic 7-DOF standard-DH arm (shape loosely like a light-weight anthropomorphic arm, m).
ARM7 = [
    (0.0, 0.34, 0.0, -math.pi / 2),
    (0.0, 0.0, 0.0, math.pi / 2),
    (0.0, 0.40, 0.0, math.pi / 2),
    (0.0, 0.0, 0.0, -math.pi / 2),
    (0.0, 0.40, 0.0, -math.pi / 2),
    (0.0, 0.0, 0.0, math.pi / 2),
    (0.0, 0.126, 0.0, 0.0),
]


def finite_difference(f, q, h=1e-6):
    return np.stack([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(q.size)], axis=-1)


ROBOTS = {
    "planar2": lambda: preset("planar2"),
    "planar3": lambda: preset("planar3"),
    "sm2-planar3": lambda: preset("sm2-planar3"),
    "sm2": lambda: preset("sm2"),
    "arm7-standard": lambda: from_dh(ARM7, "standard"),
    "arm7-modified": lambda: from_dh(ARM7, "modified"),
}


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobian_matches_finite_differences(name):
    robot = ROBOTS[name]()
    rng = np.random.default_rng(3)
    for q in rng.uniform(-2.5, 2.5, size=(4, robot.n)):
        Jfd = finite_difference(robot.fk, q)
        np.testing.assert_allclose(robot.jacobian(q), Jfd, atol=1e-6 * robot.reach)
        x, J = robot.fk_jacobian(q)
        np.testing.assert_allclose(J, Jfd, atol=1e-6 * robot.reach)
        np.testing.assert_allclose(x, robot.fk(q), atol=1e-12 * robot.reach)


@pytest.mark.parametrize("name", ["planar3", "sm2", "arm7-modified"])
def test_batched_evaluation_matches_single(name):
    robot = ROBOTS[name]()
    q = np.random.default_rng(5).uniform(-2, 2, size=(3, 2, robot.n))
    X, J = robot.fk(q), robot.jacobian(q)
    assert X.shape == (3, 2, robot.m) and J.shape == (3, 2, robot.m, robot.n)
    assert robot.pose(q).shape == (3, 2, 4, 4)
    assert robot.joint_positions(q).shape == (3, 2, robot.n + 1, 3)
    assert robot.geometric_jacobian(q).shape == (3, 2, 6, robot.n)
    for idx in np.ndindex(3, 2):
        x1, J1 = robot.fk_jacobian(q[idx])
        np.testing.assert_allclose(X[idx], x1, atol=1e-10)
        np.testing.assert_allclose(J[idx], J1, atol=1e-10)


def test_geometric_jacobian_angular_rows_match_pose_derivative():
    robot = from_dh(ARM7, "modified")
    q = np.random.default_rng(7).uniform(-2, 2, robot.n)
    h = 1e-6
    R = robot.pose(q)[:3, :3]
    Jw = robot.geometric_jacobian(q)[3:]
    for j in range(robot.n):
        dq = np.zeros(robot.n)
        dq[j] = h
        dR = (robot.pose(q + dq)[:3, :3] - robot.pose(q - dq)[:3, :3]) / (2 * h)
        W = dR @ R.T  # skew(ω)
        np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], Jw[:, j], atol=1e-6)


def test_standard_and_modified_dh_of_a_planar_chain():
    """A planar 2-link arm as modified DH: link lengths shift to the next row."""
    std = from_dh([(0, 0, 40, 0), (0, 0, 40, 0)], "standard")
    mod = from_dh([(0, 0, 0, 0), (0, 0, 40, 0)], "modified", tool=np.array(
        [[1, 0, 0, 40], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))
    q = np.array([0.3, -1.2])
    np.testing.assert_allclose(std.fk(q), mod.fk(q), atol=1e-12)
    np.testing.assert_allclose(std.fk(q)[:2], preset("planar2").fk(q), atol=1e-12)


def test_planar_singular_stretched_pose():
    robot = preset("planar2")
    J = robot.jacobian(np.zeros(2))
    np.testing.assert_allclose(robot.fk(np.zeros(2)), [80.0, 0.0])
    assert abs(np.linalg.det(J)) < 1e-9


def test_joint_limits_and_home():
    robot = planar([1.0, 1.0], q_min=[-1, -2], q_max=[1, 2], name="lim")
    assert robot.within_limits(np.array([0.5, -1.5]))
    assert not robot.within_limits(np.array([1.5, 0.0]))
    np.testing.assert_array_equal(robot.within_limits(np.array([[0, 0], [0, 3.0]])),
                                  [True, False])
    with pytest.raises(DefinitionError, match="q_min > q_max"):
        planar([1.0], q_min=[1.0], q_max=[0.0])


def test_bad_definitions_and_inputs_raise_clear_errors():
    with pytest.raises(DefinitionError, match="positive"):
        planar([1.0, -2.0])
    with pytest.raises(DefinitionError, match="DH row 2"):
        from_dh([(0, 0, 1, 0), (0, 0, 1)], "standard")
    with pytest.raises(DefinitionError, match="convention"):
        from_dh([(0, 0, 1, 0)], "craig")
    with pytest.raises(InputError, match="joint angles"):
        preset("planar2").fk([1.0, 2.0, 3.0])


def test_kernel_interface_writes_caller_arrays():
    for robot in (preset("planar3"), preset("sm2")):
        q = np.linspace(-0.5, 0.5, robot.n)
        x, J = np.empty(robot.m), np.empty((robot.m, robot.n))
        robot.kernel(*robot.kernel_args(), q, x, J)
        np.testing.assert_allclose(x, robot.fk(q), atol=1e-10)
        np.testing.assert_allclose(J, robot.jacobian(q), atol=1e-10)


@pytest.mark.parametrize("seed", range(12))
def test_random_dh_arms_kernel_numpy_and_finite_differences_agree(seed):
    """Random DH tables of 1–7 joints, both conventions, with base/tool transforms."""
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(1, 8))
    table = np.column_stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1, 1, n),
                             rng.uniform(-1, 1, n), rng.uniform(-np.pi, np.pi, n)])
    tool = np.eye(4)
    tool[:3, 3] = rng.uniform(-0.5, 0.5, 3)
    robot = from_dh(table, ("standard", "modified")[seed % 2], tool=tool,
                    linear=rng.normal(size=(2, n + 1)))
    q = rng.uniform(-np.pi, np.pi, robot.n)
    x, J = robot.fk_jacobian(q)
    np.testing.assert_allclose(x, robot.fk(q[None])[0], atol=1e-12)
    np.testing.assert_allclose(J, robot.jacobian(q[None])[0], atol=1e-12)
    np.testing.assert_allclose(J, finite_difference(robot.fk, q), atol=1e-7)
    np.testing.assert_allclose(robot.pose(q)[:3, 3], x[:3], atol=1e-12)
