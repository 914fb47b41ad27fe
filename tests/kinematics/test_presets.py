"""The report's robots against hand-derived values (SPEC §5.2, §6.3, §6.4, §6.6, §7 item 5)."""

import math

import numpy as np
import pytest

from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.kinematics import planar, preset, sm2_arm

DELTA = 0.19645
L4_EFF = 16.548


def test_planar2_example_pose_and_jacobian():
    """SPEC §5.6.4 tip (22.557, −28.425) and SPEC §7 item 5 Jacobian at θ = [−2.0, 2.2]."""
    robot = preset("planar2")
    q = np.array([-2.0, 2.2])
    np.testing.assert_allclose(robot.fk(q), [22.557, -28.425], atol=5e-4)
    J = [[28.4251, -7.9468], [22.5568, 39.2027]]
    np.testing.assert_allclose(robot.jacobian(q), J, atol=5e-5)
    x, Jk = robot.fk_jacobian(q)
    np.testing.assert_allclose(Jk, J, atol=5e-5)
    np.testing.assert_allclose(x, robot.fk(q), atol=1e-12)
    # the displacement achieved by the §7 item 5 FIKM step dθ, as a pure kinematic fact
    achieved = robot.fk(q + np.array([0.0070772, 0.0027652])) - robot.fk(q)
    np.testing.assert_allclose(achieved, [0.1777, 0.2686], atol=1e-4)


def test_planar_presets_link_lengths_and_l_max():
    assert preset("planar2").dh[:, 2].tolist() == [40.0, 40.0]
    assert preset("planar3").dh[:, 2].tolist() == [38.23, 38.23, 4.55]
    assert preset("planar2").l_max == 40.0
    for name in ("planar3", "sm2-planar3", "sm2"):
        assert preset(name).l_max == 38.23
    assert preset("planar3").reach == pytest.approx(81.01)


def test_planar3_closed_form():
    """x = Σ l_k cos(θ1+…+θk), y = Σ l_k sin(…) (SPEC §5.2)."""
    robot = preset("planar3")
    q = np.array([0.3, -0.7, 1.1])
    phi = np.cumsum(q)
    lengths = np.array([38.23, 38.23, 4.55])
    np.testing.assert_allclose(robot.fk(q), [lengths @ np.cos(phi), lengths @ np.sin(phi)])
    J = robot.jacobian(q)
    for j in range(3):
        np.testing.assert_allclose(J[0, j], -(lengths[j:] @ np.sin(phi[j:])))
        np.testing.assert_allclose(J[1, j], lengths[j:] @ np.cos(phi[j:]))


def test_sm2_planar3_effective_link_and_offset():
    """SPEC §6.3: X = l2 C2 + l3 C23 + l̃4 C23̃4 with θ̃4 = θ4 − δ, and EQ 3-47."""
    robot = preset("sm2-planar3")
    q = np.array([0.4, -1.1, 0.8])
    a2, a3, a4 = q[0], q[0] + q[1], q[0] + q[1] + q[2] - DELTA
    X = 38.23 * math.cos(a2) + 38.23 * math.cos(a3) + L4_EFF * math.cos(a4)
    Y = 38.23 * math.sin(a2) + 38.23 * math.sin(a3) + L4_EFF * math.sin(a4)
    np.testing.assert_allclose(robot.fk(q), [X, Y], atol=1e-9)
    J = robot.jacobian(q)
    np.testing.assert_allclose(J[:, 2], [-L4_EFF * math.sin(a4), L4_EFF * math.cos(a4)])
    np.testing.assert_allclose(J[0, 1], -38.23 * math.sin(a3) - L4_EFF * math.sin(a4))


def test_report_row_order_option():
    """EQ 3-47 printed the cosine row first: row_order="yx" swaps the task rows."""
    xy = planar((38.23, 38.23, L4_EFF), (0.0, 0.0, -DELTA))
    yx = planar((38.23, 38.23, L4_EFF), (0.0, 0.0, -DELTA), row_order="yx")
    q = np.array([0.4, -1.1, 0.8])
    np.testing.assert_allclose(yx.fk(q), xy.fk(q)[::-1], atol=1e-12)
    np.testing.assert_allclose(yx.jacobian(q), xy.jacobian(q)[::-1], atol=1e-12)
    np.testing.assert_allclose(yx.fk_jacobian(q)[1], xy.jacobian(q)[::-1], atol=1e-12)


def test_sm2_zero_configuration_tcp():
    np.testing.assert_allclose(preset("sm2").fk(np.zeros(7))[:3], [92.69, 0.0, -3.23],
                               atol=5e-3)


@pytest.mark.parametrize("q234", [(0.0, 0.0, 0.0), (0.5, -1.2, 0.4), (-0.3, 2.0, -1.5)])
def test_sm2_planar_equivalence(q234):
    """θ1 = θ5 = θ6 = θ7 = 0: sm2 TCP (x0, z0) = sm2-planar3 tip (X, Y), y0 = 0 (SPEC §6.6)."""
    q = np.array([0.0, *q234, 0.0, 0.0, 0.0])
    x = preset("sm2").fk(q)
    np.testing.assert_allclose(x[[0, 2]], preset("sm2-planar3").fk(np.array(q234)), atol=1e-9)
    assert abs(x[1]) < 1e-9


def test_sm2_axis_parallelism():
    """z-axes of joints 2, 3, 4, 6 are parallel when θ5 = 0; joint 5 ∥ +z0 when θ2+θ3+θ4 = 0;
    at θ6 = 0 the roll axis lies along link 4."""
    robot = preset("sm2")
    q = np.array([0.7, 0.4, -0.9, 0.3, 0.0, 0.6, -0.2])
    Jg = robot.geometric_jacobian(q)
    z = Jg[3:, :].T  # world axis of each joint
    for j in (2, 3, 5):
        np.testing.assert_allclose(np.cross(z[1], z[j]), 0.0, atol=1e-12)
    q = np.array([0.7, 0.4, -0.9, 0.5, 0.3, 0.0, 0.0])
    z = robot.geometric_jacobian(q)[3:, :].T
    np.testing.assert_allclose(z[4], [0.0, 0.0, 1.0], atol=1e-12)
    q = np.array([0.0, 0.2, -0.5, 0.1, 0.0, 0.0, 0.0])
    z = robot.geometric_jacobian(q)[3:, :].T
    pts = robot.joint_positions(q)
    link4 = pts[4] - pts[3]
    np.testing.assert_allclose(np.cross(z[6], link4 / np.linalg.norm(link4)), 0.0, atol=1e-12)


def test_sm2_orientation_rows():
    """α = 3π/2 − (θ2+θ3+θ4+θ6), β = θ1 + θ5, γ = θ7 and constant rows (EQ 3-50 … 3-55)."""
    robot = preset("sm2")
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7])
    x = robot.fk(q)
    np.testing.assert_allclose(x[3:], [1.5 * math.pi - 1.5, 0.6, 0.7])
    J = robot.jacobian(q)
    np.testing.assert_array_equal(J[3], [0, -1, -1, -1, 0, -1, 0])
    np.testing.assert_array_equal(J[4], [1, 0, 0, 0, 1, 0, 0])
    np.testing.assert_array_equal(J[5], [0, 0, 0, 0, 0, 0, 1])
    assert robot.m == 6 and robot.n == 7 and robot.position_rows == (0, 1, 2)


def test_sm2_base_height_shifts_tcp():
    q = np.array([0.3, 0.5, -1.0, 0.2, 0.1, 0.3, 0.0])
    np.testing.assert_allclose(sm2_arm(base_height=10.0).fk(q)[:3] - preset("sm2").fk(q)[:3],
                               [0.0, 0.0, 10.0], atol=1e-9)


def test_sm2_reconstructed_constants_are_parameters():
    q = np.array([0.3, 0.5, -1.0, 0.2, 0.1, 0.3, 0.0])
    x = preset("sm2").fk(q)
    assert sm2_arm(alpha_offset=0.0).fk(q)[3] == pytest.approx(x[3] - 3 * np.pi / 2)
    shift = np.array([0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(sm2_arm(joint_offsets=shift).fk(q)[:3],
                               preset("sm2").fk(q + shift)[:3], atol=1e-12)
    with pytest.raises(DefinitionError, match="joint_offsets"):
        sm2_arm(joint_offsets=[0.0] * 6)


def test_unknown_preset_lists_valid_names():
    with pytest.raises(InputError, match="planar2"):
        preset("puma")
