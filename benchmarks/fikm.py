"""Benchmark: one full FIKM cycle against a DLS cycle and a plain-NumPy FIKM, same process.

A cycle is ``solver.step(q, dx)``: Jacobian, the 2×n (or 6×7) element mappings, EQ 3-22
weighting, amplification (ρ FLC + filter), dx filter and oscillation ring. Prints µs per cycle
and ratios (machines are noisy; only the ratios are comparable), then the scaling with the
number of joints n = 2 … 50 of planar arms. Run: ``python benchmarks/fikm.py``.
"""

from __future__ import annotations

import numpy as np

from fuzzyarm.experiments.performance import per_cycle_us
from fuzzyarm.ik import make_solver
from fuzzyarm.ik.fikm import FIKM
from fuzzyarm.ik.fikm_flc import default_tables
from fuzzyarm.ik.fikm_weights import combination_weights
from fuzzyarm.kinematics import planar, preset


class NumpyFIKM:
    """The same cycle written with NumPy array operations only (reference for the speed-up)."""

    def __init__(self, robot, like: FIKM):
        self.robot = robot
        cfg = like.config
        (self.cg, self.dg, self.table), (self.eg, _, self.rt) = default_tables(
            cfg.s, cfg.c_small, cfg.c_medium, cfg.error_breakpoints, cfg.rho_singletons,
            cfg.osc_threshold, cfg.osc_length, cfg.osc_ramp)
        self.l_max, self.c, self.c_rho = like.l_max, cfg.c_dx, cfg.c_rho
        self.pos = list(robot.position_rows)
        self.reset()

    def reset(self, q0=None):
        m, n = self.robot.m, self.robot.n
        self.x_prev, self.dx_prev, self.app = np.zeros(m), np.zeros(m), np.zeros(m)
        self.rho_bar, self.first, self.signs = 1.0, True, np.zeros(n)
        self.ring, self.pos_ring = np.zeros(10, dtype=int), 0

    def _bilinear(self, c, d):
        c = np.clip(c, self.cg[0], self.cg[-1])
        d = np.clip(d, self.dg[0], self.dg[-1])
        i = np.clip(np.searchsorted(self.cg, c, side="right") - 1, 0, len(self.cg) - 2)
        j = np.clip(np.searchsorted(self.dg, d, side="right") - 1, 0, len(self.dg) - 2)
        a = (c - self.cg[i]) / (self.cg[i + 1] - self.cg[i])
        b = (d - self.dg[j]) / (self.dg[j + 1] - self.dg[j])
        t = self.table
        return ((1 - a) * (1 - b) * t[i, j] + a * (1 - b) * t[i + 1, j]
                + (1 - a) * b * t[i, j + 1] + a * b * t[i + 1, j + 1])

    def step(self, q, dx):
        x, J = self.robot.fk_jacobian(q)
        e = 0.0 if self.first else np.linalg.norm((self.x_prev + self.dx_prev - x)[self.pos])
        n_flags = int(self.ring.sum())
        rho_row = self.rt[:, n_flags]
        rho = np.interp(e / self.l_max, self.eg, rho_row)
        self.rho_bar = self.c_rho * rho + (1 - self.c_rho) * self.rho_bar
        self.app = self.c * self.rho_bar * dx + (1 - self.c) * self.app
        fm = self._bilinear(J / self.l_max, (self.app / self.l_max)[:, None])
        dq = np.sum(combination_weights(J) * fm, axis=0)
        s = np.sign(dq)
        flag = bool(np.any((s != 0) & (self.signs != 0) & (s != self.signs)))
        self.signs = np.where(s != 0, s, self.signs)
        self.ring[self.pos_ring] = flag
        self.pos_ring = (self.pos_ring + 1) % 10
        self.x_prev, self.dx_prev, self.first = x, dx.copy(), False
        return dq


def _case(robot, q, dx):
    fikm = FIKM(robot)
    solvers = {"fikm": fikm, "dls": make_solver("dls", robot),
               "numpy-fikm": NumpyFIKM(robot, fikm)}
    return per_cycle_us(solvers, q, dx, fewer=frozenset({"numpy-fikm"}))


def check_numpy_matches(robot, q, dx, steps: int = 50) -> float:
    """Largest |dq| difference between the numba and the NumPy FIKM over a few cycles [rad]."""
    a, b = FIKM(robot), NumpyFIKM(robot, FIKM(robot))
    worst, qa = 0.0, q.copy()
    for _ in range(steps):
        da, db = a.step(qa, dx), b.step(qa, dx)
        worst = max(worst, float(np.abs(da - db).max()))
        qa = qa + da
    return worst


def main() -> None:
    print("FIKM cycle (scheme 3) vs DLS cycle vs plain-NumPy FIKM, µs per cycle (best of 7)")
    print(f"{'robot':<12}{'n×m':>6}{'fikm':>9}{'dls':>9}{'numpy':>9}"
          f"{'fikm/dls':>10}{'numpy/fikm':>12}")
    for name in ("planar3", "sm2"):
        robot = preset(name)
        q = robot.q_home.copy()
        dx = np.zeros(robot.m)
        dx[list(robot.position_rows)] = 0.3
        if name == "planar3":
            diff = check_numpy_matches(robot, q, dx)
            assert diff < 1e-12, f"NumPy and numba FIKM disagree by {diff} rad"
        t = _case(robot, q, dx)
        print(f"{name:<12}{robot.n:>3}×{robot.m:<2}{t['fikm']:>9.2f}{t['dls']:>9.2f}"
              f"{t['numpy-fikm']:>9.2f}{t['fikm'] / t['dls']:>10.2f}"
              f"{t['numpy-fikm'] / t['fikm']:>12.1f}")
    print("\nScaling with the number of joints (planar arms, total length 80 in)")
    print(f"{'n':>4}{'fikm':>9}{'dls':>9}{'numpy':>9}{'fikm/dls':>10}{'numpy/fikm':>12}")
    for n in (2, 3, 5, 7, 10, 20, 30, 50):
        robot = planar(np.full(n, 80.0 / n), name=f"planar{n}",
                       q_home=np.r_[-0.5, np.full(n - 1, 1.6 / n)])
        dx = np.array([0.3, 0.2])
        t = _case(robot, robot.q_home.copy(), dx)
        print(f"{n:>4}{t['fikm']:>9.2f}{t['dls']:>9.2f}{t['numpy-fikm']:>9.2f}"
              f"{t['fikm'] / t['dls']:>10.2f}{t['numpy-fikm'] / t['fikm']:>12.1f}")


if __name__ == "__main__":
    main()
