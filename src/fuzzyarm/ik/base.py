"""The per-cycle IK solver interface used by the simulation runner and teleoperation.

A solver is built with its robot, keeps its own state between cycles, and maps the current
joint angles q (n,) [rad] and the desired task displacement dx (m,) for this cycle (robot
units: inches, radians; SPEC §4.6.5/§5.4, dx = x_ref(t_{k+1}) − f(q_k)) to a joint increment
dq (n,) [rad] that is always finite.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class IKSolver(Protocol):
    """Per-cycle inverse kinematics ``(q, dx) -> dq``."""

    name: str
    diagnostics: dict[str, float]
    """This step's values (e.g. damping, condition number, rho, n_flags)."""

    def reset(self, q0: np.ndarray) -> None:
        """Forget the state of previous cycles; the next step starts at joint angles q0."""

    def step(self, q: np.ndarray, dx: np.ndarray) -> np.ndarray:
        """Joint increment dq (n,) [rad] for the desired task displacement dx (m,)."""
