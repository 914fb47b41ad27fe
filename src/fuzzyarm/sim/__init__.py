"""Closed-loop kinematic simulation: reference trajectories, the runner, results, metrics.

``simulate(robot, solver, trajectory, q0, rate=40.0, t_set=None, t_end=7.0, mode=2)``
returns a ``SimResult``; trajectories: ``linear``, ``linear_profile``, ``ellipse3``,
``joint_linear``.
"""

from fuzzyarm.sim.metrics import tracking_metrics
from fuzzyarm.sim.result import STATUSES, SimResult
from fuzzyarm.sim.runner import simulate
from fuzzyarm.sim.trajectories import (
    Ellipse3,
    JointLinear,
    Linear,
    LinearProfile,
    ellipse3,
    joint_linear,
    linear,
    linear_profile,
    profile_s,
)

__all__ = [
    "STATUSES",
    "Ellipse3",
    "JointLinear",
    "Linear",
    "LinearProfile",
    "SimResult",
    "ellipse3",
    "joint_linear",
    "linear",
    "linear_profile",
    "profile_s",
    "simulate",
    "tracking_metrics",
]
