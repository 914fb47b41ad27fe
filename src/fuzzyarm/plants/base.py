"""The one protocol of what is driven: a plant takes joint setpoints and reports its joints.

Units: joint angles in rad, time in s, tip positions in inches in the robot's base frame (the
kinematic models' unit, :mod:`fuzzyarm.kinematics`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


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
