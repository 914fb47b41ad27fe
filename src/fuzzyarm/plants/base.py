"""The one protocol of what is driven: a plant takes joint setpoints and reports its joints.

Units: joint angles in rad, time in s, tip positions in inches in the robot's base frame (the
kinematic models' unit, :mod:`fuzzyarm.kinematics`).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Plant(Protocol):
    """A plant of ``n`` joints driven by setpoints that arrive every ``period`` seconds.

    ``reset`` puts it at rest, ``command`` gives a new setpoint at the plant's current time,
    ``advance`` simulates on and returns the measured joint angles. ``period`` may change
    between cycles (the teleoperation loop updates it when its rate changes); a plant that
    interpolates its setpoints does so over one period.

    A plant with compiled parts may also define ``warm_up()``: run them once, so that a
    real-time session compiles (or loads) nothing inside its timed loop; it is called before
    :meth:`reset`.
    """

    n: int
    period: float

    def reset(self, q0: np.ndarray, period: float) -> np.ndarray:
        """At rest at q0 [rad]; setpoints will arrive every ``period`` s. Returns measured q."""

    def command(self, q: np.ndarray) -> None:
        """New joint setpoint [rad] at the plant's current time."""

    def advance(self, dt: float) -> np.ndarray:
        """Simulate ``dt`` seconds; returns the measured joint angles [rad]."""

    def tip(self) -> np.ndarray | None:
        """True tip position (3,) [in] in the base frame, or None (use the kinematics)."""


class SetpointRamp:
    """The reference a servo follows between setpoints: from where the reference is when a
    setpoint arrives, linearly to it over one period, then held. Angles [rad], times [s]."""

    def __init__(self, q: np.ndarray) -> None:
        self._ramp = (0.0, q, q)  # start time, start reference, setpoint

    def command(self, t: float, goal: np.ndarray, period: float) -> None:
        """A new setpoint ``goal`` at time t, reached at t + period."""
        start, _ = self.at(t, period)
        self._ramp = (t, start, goal)

    def at(self, t: float, period: float) -> tuple[np.ndarray, np.ndarray]:
        """The reference [rad] and its velocity [rad/s] at time t."""
        t0, start, goal = self._ramp
        u = (t - t0) / period
        if u >= 1.0:
            return goal, np.zeros(len(goal))
        return start + max(u, 0.0) * (goal - start), (goal - start) / period
