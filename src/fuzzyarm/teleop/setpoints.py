"""Jerk-limited joint setpoints between the IK and the arm.

The loop's setpoints change once per cycle (a staircase at 15–40 Hz); an arm that follows
them linearly sees a velocity step, an acceleration impulse, at every cycle. A *profile*
turns the stream of setpoints into a trajectory sampled at its own rate (``rate``, default
1 kHz) whose velocity, acceleration and jerk never exceed :class:`SmoothingLimits`, per joint:

- ``"fir"`` (always available): a velocity clamp followed by two moving averages, the
  FIR construction of S-curves (Biagiotti & Melchiorri, *Trajectory Planning for Automatic
  Machines and Robots*, Springer 2008, §4.4 — written here from that description). A
  signal whose speed is at most V, averaged over T₁ = 2V/A, has speed ≤ V and acceleration
  ≤ 2V/T₁ = A (two speeds in [−V, V] differ by at most 2V); averaged again over
  T₂ = 2A/J its jerk is ≤ J. The bounds hold exactly for the discrete differences of the
  samples, for any input; the step response does not overshoot (an average of values stays
  within their range). The price is a constant delay of (T₁ + T₂)/2.
- ``"ruckig"`` (``pip install ruckig``): Ruckig's time-optimal jerk-limited
  trajectory to the current setpoint and its velocity, re-planned every sample (the way
  MoveIt Servo uses it); less delay than the FIR profile.
- ``"auto"``: Ruckig where it is installed, else FIR.

Measured on the study's Example 1 (sm2, FIKM with 4 IK substeps at 40 Hz, default limits),
RMS tip acceleration resampled at 100 Hz: kinematic arm 345 in/s² unsmoothed, 53 with FIR,
385 with Ruckig; MuJoCo arm 46, 36 and 66. Re-planned every sample towards the interpolated
setpoint, Ruckig follows the per-cycle ramps within its limits — it bounds, but does not
low-pass — while the FIR averages span two loop cycles; the FIR costs +2 % of the largest
move in max error (50 ms delay).

:class:`SmoothedArm` puts a profile in front of any :class:`~fuzzyarm.plants.arms.Arm`: it
takes the loop's setpoints, interpolates them linearly over one loop period (as the MuJoCo arm
does), passes that reference through the profile and commands the inner arm at the
profile's rate. The limits apply inside every sample, so nothing that reaches the arm
violates them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import available, require

BACKENDS = ("auto", "fir", "ruckig")


@dataclass(frozen=True)
class SmoothingLimits:
    """Per-joint bounds of the smoothed setpoints (one value or one per joint).

    PROPOSED defaults (the report gives none): ``velocity`` 1 rad/s (the safety layer's
    default joint speed limit), ``acceleration`` 40 rad/s² and ``jerk`` 1600 rad/s³, which
    give the FIR profile T₁ = T₂ = 50 ms (two cycles at 40 Hz) and a delay of 50 ms.
    """

    velocity: float | tuple = 1.0
    acceleration: float | tuple = 40.0
    jerk: float | tuple = 1600.0

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.ndim > 1 or value.size == 0 or not np.all(np.isfinite(value)) \
                    or np.any(value <= 0):
                raise InputError(f"setpoint smoothing: {name} limit must be > 0 (one value "
                                 f"or one per joint), got {getattr(self, name)!r}")

    def arrays(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(V, A, J) as (n,) arrays [rad/s, rad/s², rad/s³]."""
        out = []
        for name in ("velocity", "acceleration", "jerk"):
            value = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if value.size not in (1, n):
                raise InputError(f"setpoint smoothing: {name} needs 1 or {n} values, got "
                                 f"{value.size}")
            out.append(np.array(np.broadcast_to(value, (n,)), dtype=float))
        return out[0], out[1], out[2]


def resolve_backend(backend: str) -> str:
    """The profile that ``backend`` stands for here ("auto": ruckig if importable)."""
    if backend not in BACKENDS:
        raise InputError(f"setpoint smoothing {backend!r}; valid: {', '.join(BACKENDS)}")
    if backend == "auto":
        return "ruckig" if available("ruckig") else "fir"
    return backend


class FirProfile:
    """Velocity clamp and two moving averages (see the module docstring), sampled every
    ``dt`` s. One averaging length for all joints: the longest any joint needs (a longer
    average only lowers the bounds)."""

    name = "fir"

    def __init__(self, n: int, limits: SmoothingLimits, dt: float) -> None:
        V, A, J = limits.arrays(n)
        self.n, self.dt = int(n), float(dt)
        self.max_step = V * self.dt
        self.n1 = max(1, math.ceil(float(np.max(2.0 * V / A)) / self.dt - 1e-9))
        self.n2 = max(1, math.ceil(float(np.max(2.0 * A / J)) / self.dt - 1e-9))
        self.reset(np.zeros(self.n))

    @property
    def delay(self) -> float:
        """Group delay [s] of the two averages."""
        return 0.5 * (self.n1 - 1 + self.n2 - 1) * self.dt

    def reset(self, q: np.ndarray) -> np.ndarray:
        """At rest at ``q`` [rad]; returns it."""
        q = np.array(q, dtype=float).reshape(self.n)
        self._clamped = q.copy()
        self._b1 = np.tile(q, (self.n1, 1))
        self._b2 = np.tile(q, (self.n2, 1))
        self._i1 = self._i2 = 0
        self._out = q.copy()
        return q.copy()

    def step(self, ref: np.ndarray, ref_velocity: np.ndarray | None = None) -> np.ndarray:
        """The next sample [rad] towards the reference ``ref`` [rad] (its velocity is not
        needed: the averages shape the motion)."""
        self._clamped = self._clamped + np.clip(ref - self._clamped, -self.max_step,
                                                self.max_step)
        self._b1[self._i1] = self._clamped
        self._i1 = (self._i1 + 1) % self.n1
        self._b2[self._i2] = self._b1.mean(axis=0)
        self._i2 = (self._i2 + 1) % self.n2
        self._out = self._b2.mean(axis=0)
        return self._out.copy()


class RuckigProfile:
    """Ruckig's jerk-limited trajectory to (reference, reference velocity), one sample per
    ``dt`` s, each joint on its own (no synchronisation)."""

    name = "ruckig"

    def __init__(self, n: int, limits: SmoothingLimits, dt: float) -> None:
        ruckig = require("ruckig", "devices", "Ruckig setpoint smoothing")
        self._ruckig = ruckig
        V, A, J = limits.arrays(n)
        self.n, self.dt, self._V = int(n), float(dt), V
        self._otg = ruckig.Ruckig(self.n, self.dt)
        self._in = ruckig.InputParameter(self.n)
        self._out = ruckig.OutputParameter(self.n)
        self._in.max_velocity, self._in.max_acceleration = V.tolist(), A.tolist()
        self._in.max_jerk = J.tolist()
        self._in.synchronization = ruckig.Synchronization.No
        self.reset(np.zeros(self.n))

    @property
    def delay(self) -> float:
        return 0.0

    def reset(self, q: np.ndarray) -> np.ndarray:
        q = np.array(q, dtype=float).reshape(self.n)
        zeros = [0.0] * self.n
        self._in.current_position = q.tolist()
        self._in.current_velocity, self._in.current_acceleration = zeros, zeros
        self._position = q.copy()
        return q.copy()

    def step(self, ref: np.ndarray, ref_velocity: np.ndarray | None = None) -> np.ndarray:
        speed = np.zeros(self.n) if ref_velocity is None else np.clip(ref_velocity, -self._V,
                                                                      self._V)
        self._in.target_position = np.asarray(ref, dtype=float).tolist()
        self._in.target_velocity = speed.tolist()
        result = self._otg.update(self._in, self._out)
        if result not in (self._ruckig.Result.Working, self._ruckig.Result.Finished):
            raise InputError(f"Ruckig setpoint smoothing failed ({result})")
        self._out.pass_to_input(self._in)
        self._position = np.array(self._out.new_position)
        return self._position.copy()


def make_profile(n: int, limits: SmoothingLimits | None = None, dt: float = 1e-3,
                 backend: str = "auto") -> FirProfile | RuckigProfile:
    """A profile for n joints sampled every ``dt`` s (``backend`` in ``BACKENDS``)."""
    if not (math.isfinite(dt) and dt > 0):
        raise InputError(f"setpoint smoothing: sample time must be > 0 s, got {dt!r}")
    limits = SmoothingLimits() if limits is None else limits
    kind = resolve_backend(backend)
    return FirProfile(n, limits, dt) if kind == "fir" else RuckigProfile(n, limits, dt)


class SmoothedArm:
    """An arm behind a jerk-limited profile (see the module docstring).

    ``arm``: the inner arm; ``limits``; ``rate`` [Hz] of the profile's samples (the inner
    arm is commanded at this rate, its ``period`` set to one sample); ``backend``. The
    loop's ``period`` is the time over which a setpoint is interpolated.
    """

    def __init__(self, arm, limits: SmoothingLimits | None = None, rate: float = 1000.0,
                 backend: str = "auto") -> None:
        if not (math.isfinite(rate) and 10.0 <= rate <= 100000.0):
            raise InputError(f"setpoint smoothing rate must be 10 … 100000 Hz, got {rate!r}")
        self.inner, self.n = arm, arm.n
        self.dt = 1.0 / float(rate)
        self.profile = make_profile(self.n, limits, self.dt, backend)
        self.period = getattr(arm, "period", 0.025)
        self.time = 0.0
        self._next = 0.0  # time of the next profile sample [s]
        self._ramp = (0.0, np.zeros(self.n), np.zeros(self.n))  # start time, start, goal
        self.setpoint = np.zeros(self.n)
        """The latest smoothed setpoint sent to the inner arm [rad]."""

    @property
    def backend(self) -> str:
        return self.profile.name

    def reset(self, q0: np.ndarray, period: float) -> np.ndarray:
        q0 = np.array(q0, dtype=float)
        self.period, self.time, self._next = float(period), 0.0, 0.0
        self._ramp = (0.0, q0, q0)
        self.setpoint = self.profile.reset(q0)
        self.profile.step(q0, np.zeros(self.n))  # load or compile what a sample needs
        self.profile.reset(q0)
        q = self.inner.reset(q0, self.dt)
        self.inner.period = self.dt
        return q

    def _reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        t0, start, goal = self._ramp
        u = (t - t0) / self.period
        if u >= 1.0:
            return goal, np.zeros(self.n)
        return start + max(u, 0.0) * (goal - start), (goal - start) / self.period

    def command(self, q: np.ndarray) -> None:
        start, _ = self._reference(self.time)
        self._ramp = (self.time, start, np.array(q, dtype=float))

    def advance(self, dt: float) -> np.ndarray:
        """Simulate ``dt`` s: a profile sample every ``1/rate`` s, each commanding the inner
        arm towards the reference one sample later."""
        end = self.time + dt
        while self._next < end - 1e-9 * self.dt:
            if self._next > self.time:
                self.inner.advance(self._next - self.time)
                self.time = self._next
            ref, velocity = self._reference(self._next + self.dt)
            self.setpoint = self.profile.step(ref, velocity)
            self.inner.command(self.setpoint)
            self._next += self.dt
        q = self.inner.advance(end - self.time)
        self.time = end
        return np.asarray(q, dtype=float)

    def tip(self):
        return self.inner.tip()

    def warm_up(self) -> None:
        """The inner arm's warm-up, where it has one (the loop calls this before its clock)."""
        warm_up = getattr(self.inner, "warm_up", None)
        if warm_up is not None:
            warm_up()
