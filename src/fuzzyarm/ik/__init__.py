"""Inverse kinematics: per-cycle solvers ``(q, dx) -> dq`` (baselines and the FIKM).

``make_solver(method, robot, **options)`` with method in ``SOLVERS``.
"""

from fuzzyarm.ik.base import IKSolver
from fuzzyarm.ik.registry import SOLVERS, make_solver, solver_class, solver_options

__all__ = ["SOLVERS", "IKSolver", "make_solver", "solver_class", "solver_options"]
