"""Closed-form inverse kinematics of the planar 2-link arm (SPEC §4.1, EQ 3-3/3-4, Figure 16).

For a tip (x, y) at distance r from the base, EQ 3-4 gives
``θ2 = acos((r² − l1² − l2²) / (2·l1·l2))``, ``θ1 = atan2(y, x) − β`` with
``β = asin(l2·sin θ2 / r)`` (computed here as ``atan2(l2·sin θ2, l1 + l2·cos θ2)``, the
same angle without the asin's branch ambiguity when the elbow is bent past 90°), and the
second solution ``(θ1 + 2β, −θ2)``. ``elbow="down"`` is EQ 3-4's first solution (θ2 ≥ 0),
``"up"`` the mirrored one (θ2 ≤ 0; for a target on the +x axis the elbow lies above it).

``AnalyticTwoLink`` is a per-cycle solver (``make_solver("analytic", preset("planar2"),
elbow="up")``): each step solves for the next reference point f(q) + dx exactly and returns
the joint change to that solution, wrapped to (−π, π]. Angles in rad, lengths in the
robot's unit (inches for ``planar2``).
"""

from __future__ import annotations

import math

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import Robot

ELBOWS = ("down", "up")
"""Arm configurations: "down" θ2 ≥ 0 (EQ 3-4), "up" θ2 ≤ 0 (the second solution)."""


def two_link_lengths(robot: Robot) -> tuple[float, float]:
    """(l1, l2) of a planar 2-link arm with zero joint offsets and its base at the origin;
    InputError for any other robot."""
    ok = (robot.planar and robot.n == 2 and robot.m == 2 and robot.dh is not None
          and np.allclose(robot.dh[:, 0], 0.0) and np.allclose(robot.frames[0], np.eye(4)))
    if not ok:
        raise InputError(f"IK method 'analytic' is the closed-form 2-link planar IK (EQ 3-4): "
                         f"it needs a planar 2-link arm such as planar2, not robot "
                         f"{robot.name!r} ({robot.n} joints, {robot.m} task rows)")
    return float(robot.dh[0, 2]), float(robot.dh[1, 2])


def reachable(l1: float, l2: float, x: float, y: float, tol: float = 1e-9) -> bool:
    """True when |l1 − l2| ≤ r ≤ l1 + l2 (within ``tol`` relative to l1 + l2)."""
    r = math.hypot(x, y)
    slack = tol * (l1 + l2)
    return abs(l1 - l2) - slack <= r <= l1 + l2 + slack


def solve(l1: float, l2: float, x: float, y: float, elbow: str = "down") -> np.ndarray:
    """(θ1, θ2) [rad] reaching the tip (x, y) with the ``elbow`` configuration (EQ 3-4).

    Targets outside the annulus |l1 − l2| ≤ r ≤ l1 + l2 are projected radially onto it (the
    nearest reachable tip); :func:`reachable` tells them apart.
    """
    if elbow not in ELBOWS:
        raise InputError(f"`elbow` must be one of {', '.join(ELBOWS)}, got {elbow!r}")
    cos2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    theta2 = math.acos(min(1.0, max(-1.0, cos2)))
    beta = math.atan2(l2 * math.sin(theta2), l1 + l2 * math.cos(theta2))
    theta1 = math.atan2(y, x) - beta
    if elbow == "up":
        theta1, theta2 = theta1 + 2.0 * beta, -theta2
    return np.array([_wrap(theta1), theta2])


def solutions(l1: float, l2: float, x: float, y: float) -> dict[str, np.ndarray]:
    """Both solutions of EQ 3-4 by configuration name."""
    return {elbow: solve(l1, l2, x, y, elbow) for elbow in ELBOWS}


def _wrap(angle: float) -> float:
    """The angle in (−π, π]."""
    out = math.remainder(angle, 2.0 * math.pi)
    return math.pi if out == -math.pi else out


def check_path(robot: Robot, points: np.ndarray) -> None:
    """InputError naming the target (the last of ``points`` (k, 2) [robot unit]) or else the
    first path point outside the 2-link workspace |l1 − l2| ≤ r ≤ l1 + l2."""
    l1, l2 = two_link_lengths(robot)
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    for where, (x, y) in (("the target", points[-1]), *(("the path", p) for p in points)):
        if not reachable(l1, l2, x, y):
            raise InputError(
                f"IK method 'analytic': {where} ({x:g}, {y:g}) is unreachable for robot "
                f"{robot.name!r}: distance {math.hypot(x, y):.4g} {robot.unit} from the base, "
                f"the workspace is {abs(l1 - l2):g} … {l1 + l2:g} {robot.unit}")


class AnalyticTwoLink:
    """Closed-form 2-link IK as a per-cycle solver: dq = IK(f(q) + dx) − q (wrapped)."""

    name = "analytic"

    def __init__(self, robot: Robot, elbow: str = "down") -> None:
        self.l1, self.l2 = two_link_lengths(robot)
        if elbow not in ELBOWS:
            raise InputError(f"`elbow` must be one of {', '.join(ELBOWS)}, got {elbow!r}")
        self.robot, self.elbow = robot, elbow
        self.diagnostics: dict[str, float] = {}

    def reset(self, q0: np.ndarray) -> None:
        """No state between cycles."""
        self.diagnostics = {}

    def step(self, q: np.ndarray, dx: np.ndarray) -> np.ndarray:
        """Joint change [rad] to the exact solution for f(q) + dx (projected onto the
        workspace when outside it: ``diagnostics["unreachable"]`` is then 1)."""
        q = np.asarray(q, dtype=float)
        x, y = self.robot.fk(q) + np.asarray(dx, dtype=float)
        if not (math.isfinite(x) and math.isfinite(y)):
            self.diagnostics = {"unreachable": 1.0}
            return np.zeros(2)
        self.diagnostics = {"unreachable": float(not reachable(self.l1, self.l2, x, y))}
        target = solve(self.l1, self.l2, x, y, self.elbow)
        return np.array([_wrap(v) for v in target - q])
