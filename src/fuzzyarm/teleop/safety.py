"""Safety of the teleoperation loop: watchdog, joint limits, singularity slow-down, status codes.

Everything here acts on the joint step dθ [rad] of one cycle before it reaches the arm:

- :class:`Watchdog`: the arm holds when the newest input is older than a timeout;
- :func:`singularity_scale`: MoveIt Servo's rule for any solver — no scaling below a
  condition number ``low``, a linear slow-down to zero at ``high``, applied only while the
  step moves towards the singularity (so the operator can always back out);
- :func:`limit_step`: the whole setpoint step scaled to the joint speed limits (its
  direction kept), then each joint stopped at its bound less a margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import Robot

STATUSES = ("ok", "decelerating", "singularity", "joint-bound", "watchdog", "e-stop",
            "non-finite", "homing", "clutch", "deadman")
"""Status codes of a cycle: tracking normally; slowing for an approaching singularity; halted
at one; a joint at its position bound; holding for stale input; holding after an emergency
stop (latched until reset); holding after a non-finite solver output; moving to the home pose;
holding while the operator's clutch is held; holding while the operator's deadman is released
(appended: the codes of older logs stay valid)."""
STATUS_CODE = {name: k for k, name in enumerate(STATUSES)}

DEFAULT_JOINT_RANGE = math.pi
"""Bound [rad] for joints the robot model leaves unlimited (PROPOSED: a revolute joint with a
cable harness turns at most half a turn each way)."""


@dataclass(frozen=True)
class SafetyConfig:
    """Safety settings (PROPOSED defaults; the report gives none).

    ``watchdog_timeout`` [s]: None → three periods of the input source (0.15 s for the
    20-Hz bird). ``joint_margin`` [rad] inside every position bound. ``max_joint_speed``
    [rad/s], one value or one per joint (1 rad/s ≈ 38 in/s at the tip of a boom).
    ``singularity``: (slow-down, halt) condition numbers of the normalised Jacobian (MoveIt
    Servo uses 17 and 30), None = off. ``workspace_margin`` [in]: clamped targets stay this
    far inside the reach.
    """

    watchdog_timeout: float | None = None
    joint_margin: float = 0.05
    max_joint_speed: float | tuple = 1.0
    singularity: tuple[float, float] | None = None
    workspace_margin: float = 0.0

    def __post_init__(self) -> None:
        t = self.watchdog_timeout
        if t is not None and not (math.isfinite(t) and t > 0):
            raise InputError(f"watchdog timeout must be > 0 s, got {t!r}")
        if not (math.isfinite(self.joint_margin) and self.joint_margin >= 0):
            raise InputError(f"joint margin must be >= 0 rad, got {self.joint_margin!r}")
        speed = np.asarray(self.max_joint_speed, dtype=float)
        if speed.ndim > 1 or not np.all(np.isfinite(speed)) or np.any(speed <= 0):
            raise InputError(f"max joint speed must be > 0 rad/s, got {self.max_joint_speed!r}")
        if self.singularity is not None:
            low, high = self.singularity
            if not (math.isfinite(low) and math.isfinite(high) and 1 <= low < high):
                raise InputError(f"singularity thresholds need 1 <= slow-down < halt, got "
                                 f"{self.singularity!r}")
        if not (math.isfinite(self.workspace_margin) and self.workspace_margin >= 0):
            raise InputError(f"workspace margin must be >= 0 in, got {self.workspace_margin!r}")


def joint_limits(robot: Robot, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Position bounds (q_lo, q_hi) [rad] the loop keeps: the robot's (±DEFAULT_JOINT_RANGE
    where unlimited) less ``margin``."""
    lo = np.where(np.isfinite(robot.q_min), robot.q_min, -DEFAULT_JOINT_RANGE) + margin
    hi = np.where(np.isfinite(robot.q_max), robot.q_max, DEFAULT_JOINT_RANGE) - margin
    if np.any(lo > hi):
        raise InputError(f"joint margin {margin} rad leaves no range for some joint of "
                         f"{robot.name!r}")
    return lo, hi


def condition_number(J: np.ndarray, robot: Robot) -> float:
    """σ_max/σ_min of the task Jacobian with position rows divided by l_max (dimensionless;
    min(m, n) singular values, so 2×3 planar arms work); inf at a singularity (and for a
    non-finite J, which is treated as one)."""
    rows = np.array(robot.position_rows, dtype=np.int64)
    return _condition(np.asarray(J, dtype=float), rows, float(robot.l_max))


@njit(cache=True)
def _condition(J, rows, l_max):
    if not np.isfinite(J).all():
        return math.inf
    Js = J.copy()
    for r in rows:
        Js[r, :] /= l_max
    sigma = np.linalg.svd(Js)[1]  # LAPACK's gesdd, as NumPy's, without its call overhead
    return math.inf if sigma[-1] <= 1e-12 * sigma[0] else sigma[0] / sigma[-1]


def singularity_scale(robot: Robot, q: np.ndarray, J: np.ndarray, dq: np.ndarray,
                      low: float, high: float) -> tuple[float, str]:
    """Velocity scale ∈ [0, 1] for the step ``dq`` from ``q`` (task Jacobian ``J`` at q) and
    its status ("ok", "decelerating" or "singularity")."""
    cond = condition_number(J, robot)
    if cond < low:
        return 1.0, "ok"
    ahead = condition_number(robot.fk_jacobian(q + dq)[1], robot)
    if ahead <= cond:  # leaving the singularity: let the operator back out
        return 1.0, "ok"
    if cond >= high:
        return 0.0, "singularity"
    return (high - cond) / (high - low), "decelerating"


@njit(cache=True)
def limit_step(q_base, dq, q_cmd, max_step, lo, hi, out):
    """The next setpoint ``out`` (n,) [rad] from the held setpoint ``q_cmd``: the step
    q_base + dq − q_cmd is scaled as a whole so that every |step_j| ≤ max_step_j (direction
    kept), then each joint is clipped into [lo_j, hi_j]. Returns (speed limited, at a bound)."""
    n = q_cmd.shape[0]
    ratio = 0.0
    for j in range(n):
        out[j] = q_base[j] + dq[j] - q_cmd[j]
        ratio = max(ratio, abs(out[j]) / max_step[j])
    scaled = ratio > 1.0
    bound = False
    for j in range(n):
        value = q_cmd[j] + (out[j] / ratio if scaled else out[j])
        if value < lo[j]:
            value, bound = lo[j], True
        elif value > hi[j]:
            value, bound = hi[j], True
        out[j] = value
    return scaled, bound


class Watchdog:
    """Stale-input detector: ``check(now, t_input)`` → True while the arm must hold.

    Holds before the first input and whenever the newest input is older than ``timeout``
    [s]; a *trip* is counted each time tracking turns into holding. ``resumed`` is True in
    the cycle in which tracking returns.
    """

    def __init__(self, timeout: float) -> None:
        if not (math.isfinite(timeout) and timeout > 0):
            raise InputError(f"watchdog timeout must be > 0 s, got {timeout!r}")
        self.timeout = float(timeout)
        self.trips = 0
        self.holding = True
        self.resumed = False
        self._tracked = False

    def check(self, now: float, t_input: float | None) -> bool:
        stale = t_input is None or now - t_input > self.timeout
        self.resumed = self.holding and not stale and self._tracked
        if stale and not self.holding and self._tracked:
            self.trips += 1
        if not stale:
            self._tracked = True
        self.holding = stale
        return stale
