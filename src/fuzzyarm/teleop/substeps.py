"""Several IK steps per loop cycle on the commanded model (``--ik-substeps N``, ``--ik-rate``).

A per-cycle solver such as the FIKM moves a fraction of the way to the target in one step, so
at 15–40 Hz it lags a moving operator. :class:`SubstepSolver` wraps any solver and, inside one
cycle, steps it N times towards the same target, each step from the joint angles the previous
one reached (the commanded model: f(θ) is the kinematics, nothing is measured in between), and
returns the sum. The safety layer then limits the whole step as before, so N only changes how
far the IK gets per cycle, never the joint speed limits.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzyarm.infra.errors import InputError

MAX_SUBSTEPS = 64


def substeps_for(rate: float, ik_rate: float) -> int:
    """Substeps per cycle for IK steps at ``ik_rate`` [Hz] or faster in a ``rate`` [Hz] loop
    (at least 1)."""
    if not (math.isfinite(ik_rate) and ik_rate > 0):
        raise InputError(f"`ik_rate` must be > 0 Hz, got {ik_rate!r}")
    return max(1, math.ceil(ik_rate / rate - 1e-9))


class SubstepSolver:
    """``solver`` stepped ``substeps`` times per call on ``robot``'s kinematics."""

    def __init__(self, solver, robot, substeps: int) -> None:
        if not (isinstance(substeps, int) and 1 <= substeps <= MAX_SUBSTEPS):
            raise InputError(f"`ik_substeps` must be a whole number 1 … {MAX_SUBSTEPS}, got "
                             f"{substeps!r}")
        self.solver, self.robot, self.substeps = solver, robot, substeps
        self.name = getattr(solver, "name", "solver")
        self._kernel, self._args = robot.kernel, robot.kernel_args()
        self._x, self._J = np.empty(robot.m), np.empty((robot.m, robot.n))

    @property
    def diagnostics(self) -> dict:
        """The inner solver's values of its last substep."""
        return getattr(self.solver, "diagnostics", {})

    def reset(self, q0: np.ndarray) -> None:
        self.solver.reset(q0)

    def step(self, q: np.ndarray, dx: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if self.substeps == 1:
            return self.solver.step(q, dx)
        kernel, x = self._kernel, self._x
        kernel(*self._args, q, x, self._J)
        target = x + np.asarray(dx, dtype=float)
        q_k = q.copy()
        for k in range(self.substeps):
            if k:
                kernel(*self._args, q_k, x, self._J)
            dq = np.asarray(self.solver.step(q_k.copy(), target - x), dtype=float)
            if dq.shape != q.shape or not np.isfinite(dq).all():
                return dq  # the loop holds and resets the solver
            q_k += dq
        return q_k - q
