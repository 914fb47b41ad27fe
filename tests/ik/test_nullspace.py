"""Null-space secondary objectives of pinv / DLS / adaptive DLS (EQ 3-7), and limit counts."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.sim import linear_profile, simulate


def _limit_cost(robot, q):
    mid, half = (robot.q_min + robot.q_max) / 2, (robot.q_max - robot.q_min) / 2
    return 0.5 * float(np.sum(((q - mid) / half) ** 2))


@pytest.mark.parametrize("method", ["pinv", "dls", "dls-adaptive"])
@pytest.mark.parametrize("kind", ["limits", "posture"])
def test_self_motion_lowers_the_cost_and_holds_the_pose(method, kind):
    """Holding the tip still from a pose near joint 1's limit: only the null space moves."""
    robot = preset("panda")
    q0 = robot.q_home.copy()
    q0[[0, 2]] = 2.6
    x0 = robot.fk(q0)
    result = simulate(robot, make_solver(method, robot, nullspace=kind, nullspace_gain=0.1),
                      linear_profile(x0, x0, 2.0), q0, rate=50, t_end=6.0)
    metrics = result.metrics()
    assert metrics["max_error"] < 3e-4 and metrics["max_orientation_error"] < 1e-3  # DLS leaks
    q = result.q[-1]
    if kind == "limits":
        assert _limit_cost(robot, q) < _limit_cost(robot, q0) - 0.01
    else:
        assert np.linalg.norm(q - robot.q_home) < np.linalg.norm(q0 - robot.q_home) - 0.01
    plain = simulate(robot, make_solver(method, robot), linear_profile(x0, x0, 2.0), q0,
                     rate=50, t_end=6.0)
    np.testing.assert_allclose(plain.q[-1], q0, atol=1e-9)  # no objective: no self-motion


def test_no_objective_is_bitwise_the_plain_solver():
    robot = preset("sm2")
    q = robot.q_home + 0.1
    dx = np.array([0.3, -0.2, 0.1, 0.01, 0.0, -0.02])
    a = make_solver("dls", robot).step(q, dx)
    b = make_solver("dls", robot, nullspace="none", nullspace_gain=0.7).step(q, dx)
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(("options", "message"), [
    ({"nullspace": "elbow"}, "nullspace must be one of"),
    ({"nullspace": "posture", "posture": (0, 0)}, "posture needs 7"),
    ({"posture": (0,) * 7}, "needs nullspace=posture"),
    ({"nullspace": "limits", "nullspace_gain": -1}, "nullspace_gain"),
])
def test_bad_options(options, message):
    with pytest.raises(InputError, match=message):
        make_solver("pinv", preset("panda"), **options)


def test_limit_clamps_are_counted():
    robot = preset("panda")
    q0 = robot.q_home.copy()
    q0[3] = -0.1  # 0.03 rad from joint 4's upper limit, then straighten the elbow further
    T = robot.pose(np.r_[q0[:3], 0.2, q0[4:]])
    goal = robot.task_from_pose(T[:3, 3], T[:3, :3], near=robot.fk(q0))
    result = simulate(robot, make_solver("dls", robot), linear_profile(robot.fk(q0), goal, 2.0),
                      q0, rate=50, t_end=3.0)
    metrics = result.metrics()
    assert metrics["status"] in ("joint-limit", "unreachable")
    assert metrics["limit_clamps"] > 0
    assert np.all(result.q <= robot.q_max + 1e-12) and np.all(result.q >= robot.q_min - 1e-12)


@pytest.mark.parametrize("method", ["pinv", "dls", "dls-adaptive"])
def test_limits_option_keeps_every_step_inside(method):
    """The clamping loop: a joint stops at its limit, the others take the task."""
    robot = preset("panda")
    rng = np.random.default_rng(5)
    solver = make_solver(method, robot, limits=True)
    for _ in range(50):
        q = np.clip(robot.q_home + rng.uniform(-1.5, 1.5, 7), robot.q_min, robot.q_max)
        dx = rng.normal(scale=[0.1, 0.1, 0.1, 0.5, 0.5, 0.5])
        dq = solver.step(q, dx)
        assert robot.within_limits(q + dq)
    q = robot.q_home.copy()
    q[3] = robot.q_max[3]  # joint 4 at its limit: a step that needs it goes round it
    J = robot.jacobian(q)
    dx = J[:, 3] * 0.01
    dq = solver.step(q, dx)
    assert dq[3] == 0.0 and np.linalg.norm(J @ dq - dx) < 0.6 * np.linalg.norm(dx)
