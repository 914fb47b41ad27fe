"""Baseline IK solvers: convergence to reachable targets, finiteness at singular and
unreachable ones, options."""

import numpy as np
import pytest

from fuzzyarm.ik import IKSolver, make_solver
from fuzzyarm.ik.baselines import dls_solve
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset

METHODS = ["pinv", "dls", "dls-adaptive", "sdls", "transpose"]


def iterate(robot, solver, q, target, cycles):
    q = np.array(q, dtype=float)
    for _ in range(cycles):
        dq = solver.step(q, target - robot.fk(q))
        assert dq.shape == (robot.n,) and np.all(np.isfinite(dq))
        q = q + dq
    return q


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("robot_name", ["planar2", "planar3", "sm2"])
def test_converges_to_reachable_target(method, robot_name):
    robot = preset(robot_name)
    solver = make_solver(method, robot)
    assert isinstance(solver, IKSolver) and solver.name == method
    q0 = robot.q_home
    target = robot.fk(q0)
    target[:2] += [4.0, -3.0]
    if robot.m == 6:
        target[3] += 0.05
    q = iterate(robot, solver, q0, target, 400)
    np.testing.assert_allclose(robot.fk(q), target, atol=1e-4)


@pytest.mark.parametrize("method", METHODS)
def test_finite_at_exact_singularity(method):
    """Stretched-out planar2 (θ2 = 0): J is rank 1; a radial dx cannot be realised."""
    robot = preset("planar2")
    solver = make_solver(method, robot)
    for dx in ([1.0, 0.0], [0.0, 1.0], [-1.0, 0.5]):
        dq = solver.step(np.array([0.0, 0.0]), np.array(dx))
        assert np.all(np.isfinite(dq))
        assert not np.any(np.isnan(list(solver.diagnostics.values())))


SM2_SINGULAR = np.array([1.0528, -0.3523, -1.4823, -0.5867, 0.0, 0.01218033, 0.6483])
"""An sm2 pose where the 6×7 Jacobian loses rank (found by minimising σ_min)."""


@pytest.mark.parametrize("method", [*METHODS, "fikm"])
def test_finite_at_singular_sm2_and_folded_planar3(method):
    for name, q in (("sm2", SM2_SINGULAR), ("planar3", np.array([0.3, np.pi, 0.0]))):
        robot = preset(name)
        assert np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1] < 1e-6
        solver = make_solver(method, robot)
        for k in range(robot.m):
            dx = np.zeros(robot.m)
            dx[k] = 1.0
            dq = solver.step(q, dx)
            assert np.all(np.isfinite(dq)), (name, k)
            assert not np.any(np.isnan(list(solver.diagnostics.values())))


@pytest.mark.parametrize("method", METHODS)
def test_finite_at_unreachable_target(method):
    robot = preset("sm2")
    solver = make_solver(method, robot)
    target = np.array([300.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    q = iterate(robot, solver, robot.q_home, target, 200)
    assert np.linalg.norm(robot.fk(q)[:3]) <= robot.reach + 1e-9


def test_damped_methods_bounded_near_singularity():
    """Near θ2 = 0 the pseudo-inverse explodes; DLS-type steps stay small."""
    robot = preset("planar2")
    q = np.array([0.3, 1e-4])
    dx = np.array([0.2, 0.0])  # mostly radial: the lost direction
    big = np.linalg.norm(make_solver("pinv", robot).step(q, dx))
    for method in ("dls", "dls-adaptive", "sdls"):
        assert np.linalg.norm(make_solver(method, robot).step(q, dx)) < 0.05 * big


def test_adaptive_damping_only_near_singularity():
    robot = preset("planar2")
    solver = make_solver("dls-adaptive", robot)
    solver.step(np.array([-2.0, 2.2]), np.array([0.1, 0.1]))
    assert solver.diagnostics["damping"] == 0.0
    solver.step(np.array([0.2, 0.01]), np.array([0.1, 0.1]))
    assert solver.diagnostics["damping"] > 0.9 * solver.max_damping


def test_dls_kernel_matches_normal_equations():
    rng = np.random.default_rng(1)
    J, e = rng.normal(size=(6, 7)), rng.normal(size=6)
    out = np.empty(7)
    dls_solve(J, e, 0.25, out)
    np.testing.assert_allclose(out, J.T @ np.linalg.solve(J @ J.T + 0.25 * np.eye(6), e))


def test_orientation_scale_weights_orientation_rows():
    robot = preset("sm2")
    q = robot.q_home
    dx = np.array([1.0, 0.0, 0.0, 0.5, 0.0, 0.0])
    J = robot.jacobian(q)
    w = np.array([1, 1, 1, 10.0, 10.0, 10.0])
    expected = (J * w[:, None]).T @ np.linalg.solve((J * w[:, None]) @ (J * w[:, None]).T
                                                    + 4.0 * np.eye(6), dx * w)
    got = make_solver("dls", robot, damping=2.0, orientation_scale=10.0).step(q, dx)
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_sdls_step_is_clamped():
    robot = preset("planar2")
    dq = make_solver("sdls", robot, max_angle=0.1).step(np.array([-2.0, 2.2]),
                                                        np.array([50.0, 50.0]))
    assert np.max(np.abs(dq)) <= 0.1 + 1e-12


def test_non_finite_inputs_give_zero_step_and_bad_shapes_raise():
    robot = preset("planar2")
    solver = make_solver("dls", robot)
    np.testing.assert_array_equal(solver.step(np.zeros(2), np.array([np.nan, 0.0])), 0.0)
    assert solver.diagnostics["nonfinite_input"] == 1.0
    with pytest.raises(InputError, match="shape"):
        solver.step(np.zeros(3), np.zeros(2))
    with pytest.raises(InputError, match="damping"):
        make_solver("dls", robot, damping=-1.0)
