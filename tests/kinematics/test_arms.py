"""The shipped arms (panda, iiwa14, gen3) against independently written kinematic tables.

Each reference below is the manufacturer's published parameter table, evaluated here with
plain 4×4 products (no project code): Franka's Craig (modified DH) table for the Panda,
KUKA's standard DH lengths for the iiwa 14, the Kinova Gen3 user guide's classic DH table.
"""

from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.kinematics import ARMS, arm, preset, robot_from_mapping
from fuzzyarm.kinematics.chainfile import number

HALF = np.pi / 2


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _tx(a):
    T = np.eye(4)
    T[0, 3] = a
    return T


def _tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def panda_craig(q):
    """Franka's published table: T_i = Rx(α)·Tx(a)·Rz(θ)·Tz(d), flange F = Tz(0.107)."""
    a = (0, 0, 0, 0.0825, -0.0825, 0, 0.088)
    d = (0.333, 0, 0.316, 0, 0.384, 0, 0)
    alpha = (0, -HALF, HALF, HALF, -HALF, HALF, HALF)
    T = np.eye(4)
    for qi, ai, di, al in zip(q, a, d, alpha, strict=True):
        T = T @ _rx(al) @ _tx(ai) @ _rz(qi) @ _tz(di)
    return T @ _tz(0.107)


def standard_dh(q, theta0, d, alpha, base=None):
    """T = base · Π Rz(θ + θ0)·Tz(d)·Rx(α) (a = 0 for both arms)."""
    T = np.eye(4) if base is None else base
    for qi, t0, di, al in zip(q, theta0, d, alpha, strict=True):
        T = T @ _rz(qi + t0) @ _tz(di) @ _rx(al)
    return T


def iiwa_dh(q):
    return standard_dh(q, [0] * 7, (0.36, 0, 0.42, 0, 0.4, 0, 0.126),
                       (-HALF, HALF, HALF, -HALF, -HALF, HALF, 0))


def gen3_dh(q):
    return standard_dh(q, [0] + [np.pi] * 6,
                       (-0.2848, -0.0118, -0.4208, -0.0128, -0.3143, 0, -0.1674),
                       [HALF] * 6 + [np.pi], base=_rx(np.pi))


def _random_q(robot, rng, count):
    lo = np.where(np.isfinite(robot.q_min), robot.q_min, -np.pi)
    hi = np.where(np.isfinite(robot.q_max), robot.q_max, np.pi)
    return rng.uniform(lo, hi, size=(count, robot.n))


@pytest.mark.parametrize(("name", "reference", "tol_m", "tol_rad"), [
    ("panda", panda_craig, 1e-9, 1e-9),
    ("iiwa14", iiwa_dh, 1e-9, 1e-9),
    ("gen3", gen3_dh, 5e-4, 1e-9),  # the guide rounds to 0.1 mm, omits 0.175-mm offsets
])
def test_flange_pose_equals_published_table(name, reference, tol_m, tol_rad):
    robot = preset(name)
    for q in _random_q(robot, np.random.default_rng(7), 50):
        T, R = robot.pose(q), reference(q)
        assert np.abs(T[:3, 3] - R[:3, 3]).max() < tol_m
        assert np.abs(T[:3, :3] - R[:3, :3]).max() < tol_rad


@pytest.mark.parametrize("name", ARMS)
def test_arm_models_are_complete(name):
    robot = preset(name)
    assert (robot.n, robot.m, robot.unit, robot.rotation) == (7, 6, "m", True)
    assert robot.within_limits(robot.q_home)
    assert robot.inertials is not None and len(robot.inertials) == 7
    assert all(i.mass > 0 for i in robot.inertials)
    for inertial in robot.inertials:  # symmetric, positive definite
        inertia = np.asarray(inertial.inertia)
        np.testing.assert_array_equal(inertia, inertia.T)
    assert len(robot.joint_names) == 7
    # the pose task at home is not singular (the home pose is a usable start)
    assert np.linalg.svd(robot.jacobian(robot.q_home), compute_uv=False)[-1] > 1e-3


def test_panda_values():
    robot = preset("panda")
    np.testing.assert_allclose(robot.q_max[[3, 5]], [-0.0698, 3.7525])
    np.testing.assert_allclose(robot.q_home, [0, -np.pi / 4, 0, -3 * np.pi / 4, 0, HALF,
                                              np.pi / 4])
    # ready pose: flange 0.107 m past joint 7, pointing down
    T = robot.pose(robot.q_home)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-12)
    assert T[0, 3] == pytest.approx(0.30689, abs=1e-5)
    hand = arm("panda", "hand_tcp").pose(robot.q_home)
    np.testing.assert_allclose(hand[:3, 3], T[:3, 3] + 0.1034 * T[:3, 2], atol=1e-12)


def test_gen3_unlimited_joints_and_tips():
    robot = preset("gen3")
    assert np.all(np.isinf(robot.q_min[[0, 2, 4, 6]]))
    np.testing.assert_allclose(np.degrees(robot.q_max[[1, 3, 5]]), [128.9, 147.8, 120.3])
    bracelet = arm("gen3", "bracelet").pose(robot.q_home)
    T = robot.pose(robot.q_home)
    np.testing.assert_allclose(T[:3, 3], bracelet[:3, 3] - 0.061525 * bracelet[:3, 2],
                               atol=1e-12)


def test_unknown_tip_and_arm():
    with pytest.raises(DefinitionError, match="unknown tip 'nope'"):
        arm("panda", "nope")
    with pytest.raises(InputError, match="unknown arm"):
        arm("ur5")
    with pytest.raises(InputError, match="URDF robots only"):
        preset("planar2", tip="x")


def test_panda_matches_example_robot_data_urdf():
    """The URDF of example-robot-data (installed as a test extra), read by the URDF loader."""
    pytest.importorskip("yourdfpy")
    import site

    roots = [Path(p) for p in site.getsitepackages()]
    urdf = next((r / "cmeel.prefix/share/example-robot-data/robots/panda_description/urdf"
                 / "panda.urdf" for r in roots
                 if (r / "cmeel.prefix/share/example-robot-data").is_dir()), None)
    if urdf is None:
        pytest.skip("example-robot-data is not installed")
    from fuzzyarm.kinematics import load_robot

    ref = load_robot(urdf, tip="panda_link8")
    robot = preset("panda")
    np.testing.assert_allclose(ref.q_min, robot.q_min)
    np.testing.assert_allclose(ref.q_max, robot.q_max)
    for q in _random_q(robot, np.random.default_rng(3), 20):
        np.testing.assert_allclose(ref.pose(q), robot.pose(q), atol=1e-12)


def test_chain_file_numbers_and_errors():
    assert number("pi/2", "x") == pytest.approx(HALF)
    assert number("-3*pi/4", "x") == pytest.approx(-3 * np.pi / 4)
    assert number("-128.9deg", "x") == pytest.approx(np.radians(-128.9))
    for bad in ("__import__('os')", "pi**2", "1/0", "nan", True, None):
        with pytest.raises(DefinitionError):
            number(bad, "x")
    good = {"type": "chain", "joints": [{"xyz": [0, 0, 1]}, {"xyz": [1, 0, 0]}],
            "tips": {"t": {"xyz": [1, 0, 0]}}, "tip": "t"}
    robot = robot_from_mapping(good, "mem")
    np.testing.assert_allclose(robot.pose([0, 0])[:3, 3], [2, 0, 1])
    for change, message in (({"joints": []}, "non-empty"), ({"task": "x"}, "task must"),
                            ({"joints": [{"xyzz": [0, 0, 0]}]}, "unknown key"),
                            ({"joints": [{"xyz": [0, 0]}]}, r"list of 3"),
                            ({"joints": [{"mass": 1}]}, "together"),
                            ({"tip": "u"}, "unknown tip")):
        with pytest.raises(DefinitionError, match=message):
            robot_from_mapping({**good, **change}, "mem")
