"""Benchmark: forward kinematics + Jacobian and one DLS step for 7-DOF arms.

Compares, in one process, the numba kernels of ``fuzzyarm.kinematics`` / ``fuzzyarm.ik`` with
plain NumPy (a textbook 4×4-matrix DH chain, and the package's own batched NumPy path) and,
when installed, roboticstoolbox-python and pinocchio. Prints per-call times [µs] (best of
several repeats) and ratios against the fused numba cycle. Run::

    python benchmarks/kinematics.py [--quick]

Target (issue 5): the full FK + Jacobian + DLS cycle for 7 DOF ≤ 10 µs per call.
"""

from __future__ import annotations

import argparse
import math
import timeit

import numpy as np
from numba import njit

from fuzzyarm.ik import make_solver
from fuzzyarm.ik.baselines import DLS, ik_cycle_chain
from fuzzyarm.kinematics import Robot, from_dh, preset

ARM7_DH = [  # a generic 7-DOF anthropomorphic arm, standard DH (θ_off, d, a, α), metres
    (0.0, 0.34, 0.0, -math.pi / 2),
    (0.0, 0.0, 0.0, math.pi / 2),
    (0.0, 0.40, 0.0, math.pi / 2),
    (0.0, 0.0, 0.0, -math.pi / 2),
    (0.0, 0.40, 0.0, -math.pi / 2),
    (0.0, 0.0, 0.0, math.pi / 2),
    (0.0, 0.126, 0.0, 0.0),
]
DAMPING = 0.02


def per_call_us(fn, number: int, repeat: int = 5) -> float:
    """Best-of-``repeat`` time of one call of ``fn`` [µs]."""
    fn()
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


@njit(cache=True)
def repeat_cycle(frames, axes, cartesian, linear, q, dx, w, params, ns, npos, x, J, dq, diag,
                 count):
    """``count`` fused DLS cycles inside numba: the cost without Python's call overhead."""
    for _ in range(count):
        ik_cycle_chain(frames, axes, cartesian, linear, DLS, q, dx, w, params, ns, npos, x, J,
                       dq, diag)


def numpy_dh_fk_jac(dh: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Textbook NumPy: chain standard-DH 4×4 matrices; TCP position and z × (p − o) rows."""
    T = np.eye(4)
    origins, axes = [], []
    for (off, d, a, alpha), theta in zip(dh, q, strict=True):
        origins.append(T[:3, 3].copy())
        axes.append(T[:3, 2].copy())
        ct, st = math.cos(theta + off), math.sin(theta + off)
        ca, sa = math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                          [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])
    p = T[:3, 3]
    J = np.cross(np.array(axes), p - np.array(origins)).T
    return p, J


def numpy_task_fk_jac(robot: Robot, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The robot's full task vector and Jacobian from the textbook chain (+ linear rows)."""
    p, Jv = numpy_dh_fk_jac(robot.dh, q)
    lin = robot.linear
    x = np.concatenate([p[list(robot.cartesian)], lin[:, :-1] @ q + lin[:, -1]])
    return x, np.vstack([Jv[list(robot.cartesian)], lin[:, :-1]])


def numpy_dls_cycle(robot: Robot, q: np.ndarray, dx: np.ndarray, lam: float) -> np.ndarray:
    """Textbook NumPy FK + Jacobian, then dq = Jᵀ (J Jᵀ + λ² I)⁻¹ dx."""
    _, J = numpy_task_fk_jac(robot, q)
    return J.T @ np.linalg.solve(J @ J.T + lam**2 * np.eye(J.shape[0]), dx)


def peers(robot: Robot):
    """(name, fk+jacobian callable) for installed peer libraries, built from robot.dh."""
    out = []
    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("  roboticstoolbox-python not installed: skipped")
    else:
        links = [rtb.RevoluteDH(d=d, a=a, alpha=al, offset=off) for off, d, a, al in robot.dh]
        arm = rtb.DHRobot(links)
        ets = arm.ets()
        out.append(("roboticstoolbox DHRobot fkine+jacob0",
                    lambda q: (arm.fkine(q).A[:3, 3], arm.jacob0(q))))
        out.append(("roboticstoolbox ETS (C) eval+jacob0",
                    lambda q: (ets.eval(q)[:3, 3], ets.jacob0(q))))
    try:
        import pinocchio as pin
    except ImportError:
        print("  pinocchio not installed: skipped")
    else:
        model = pin.Model()
        parent = 0
        for j in range(robot.n):
            placement = pin.SE3(robot.frames[j][:3, :3].copy(), robot.frames[j][:3, 3].copy())
            parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{j + 1}")
        tool = robot.frames[robot.n]
        fid = model.addFrame(pin.Frame("tcp", parent, 0, pin.SE3(tool[:3, :3].copy(),
                                       tool[:3, 3].copy()), pin.FrameType.OP_FRAME))
        data = model.createData()

        def pin_fk_jac(q):
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
            return data.oMf[fid].translation, J

        out.append(("pinocchio computeFrameJacobian", pin_fk_jac))
    return out


def bench_robot(name: str, robot: Robot, number: int) -> dict:
    rng = np.random.default_rng(0)
    q = rng.uniform(-1.5, 1.5, robot.n)
    batch = rng.uniform(-1.5, 1.5, (1000, robot.n))
    dx = np.zeros(robot.m)
    dx[:3] = [1e-3, -2e-3, 1.5e-3]
    args = robot.kernel_args()
    x, J, dq = np.empty(robot.m), np.empty((robot.m, robot.n)), np.empty(robot.n)
    w, diag = np.ones(robot.m), np.zeros(3)
    lam2 = DAMPING**2 * robot.l_max**2
    params, npos = np.array([math.sqrt(lam2), 0.0]), len(robot.position_rows)
    ns = np.zeros((4, robot.n))  # no null-space objective, no limits in the solve
    ns[2], ns[3] = -np.inf, np.inf
    kernel = robot.kernel
    solver = make_solver("dls", robot, damping=math.sqrt(lam2), orientation_scale=1.0)

    # the kernel and the fused cycle must agree with textbook NumPy before anything is timed
    x_ref, J_ref = numpy_task_fk_jac(robot, q)
    kernel(*args, q, x, J)
    assert np.allclose(x, x_ref) and np.allclose(J, J_ref)
    ik_cycle_chain(*args, DLS, q, dx, w, params, ns, npos, x, J, dq, diag)
    assert np.allclose(dq, numpy_dls_cycle(robot, q, dx, math.sqrt(lam2)))

    times = {
        "numba kernel FK+J": per_call_us(lambda: kernel(*args, q, x, J), number),
        "Robot.fk_jacobian (numba, Python wrapper)": per_call_us(
            lambda: robot.fk_jacobian(q), number),
        "Robot.fk + .jacobian, NumPy, per q in a batch": per_call_us(
            lambda: (robot.fk(batch), robot.jacobian(batch)), max(number // 1000, 3)) / len(batch),
    }
    times["textbook NumPy DH FK+J"] = per_call_us(lambda: numpy_task_fk_jac(robot, q),
                                                  number // 10)
    for label, fn in peers(robot):
        p_peer, J_peer = fn(q)  # same arm: position and linear-velocity rows must agree
        assert np.allclose(p_peer, robot.pose(q)[:3, 3]) and np.allclose(
            np.asarray(J_peer)[:3], robot.geometric_jacobian(q)[:3]), label
        times[label] = per_call_us(lambda fn=fn: fn(q), number // 10)
    times["fused numba FK+J+DLS cycle"] = per_call_us(
        lambda: ik_cycle_chain(*args, DLS, q, dx, w, params, ns, npos, x, J, dq, diag), number)
    times["fused FK+J+DLS, looped inside numba"] = per_call_us(
        lambda: repeat_cycle(*args, q, dx, w, params, ns, npos, x, J, dq, diag, 1000), 5) / 1000
    times["DampedLeastSquares.step (Python API)"] = per_call_us(lambda: solver.step(q, dx),
                                                                number)
    times["textbook NumPy FK+J+DLS (np.linalg.solve)"] = per_call_us(
        lambda: numpy_dls_cycle(robot, q, dx, math.sqrt(lam2)), number // 10)
    fused = times["fused numba FK+J+DLS cycle"]
    kernel_t = times["numba kernel FK+J"]
    print(f"\n{name}: {robot.n} joints, task dimension {robot.m}")
    print(f"  {'variant':<46} {'µs/call':>9} {'÷ numba':>9}")
    for label, us in times.items():
        base = fused if "DLS" in label or "step" in label else kernel_t
        print(f"  {label:<46} {us:9.2f} {us / base:9.1f}")
    verdict = "meets" if fused <= 10.0 else "MISSES"
    print(f"  -> fused FK+J+DLS cycle {fused:.2f} µs: {verdict} the ≤ 10 µs target")
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls per repeat")
    args = parser.parse_args()
    number = 2000 if args.quick else 20000
    bench_robot("sm2 (SPEC §6.6, inches, task [x y z α β γ])", preset("sm2"), number)
    bench_robot("generic 7-DOF standard-DH arm (metres, task [x y z])",
                from_dh(ARM7_DH, "standard", name="arm7"), number)


if __name__ == "__main__":
    main()
