"""Other projects' IK solvers in ``ik bench`` (where installed): ikpy.

A peer gets the robot as a URDF written from the model (``urdf_text``: links and joints only,
no meshes), solves each bench pose once from the same start, and is judged by the project's
FK and tolerance, like the project's solvers.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import available, require
from fuzzyarm.kinematics import Robot
from fuzzyarm.kinematics.kernels import chain_pose_error
from fuzzyarm.kinematics.rotations import rpy_from_matrix

PEERS = ("ikpy",)
"""Peer method names ``ik bench`` accepts."""


def _origin(T: np.ndarray) -> str:
    xyz = " ".join(f"{v:.17g}" for v in T[:3, 3])
    rpy = " ".join(f"{v:.17g}" for v in rpy_from_matrix(T[:3, :3]))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def urdf_text(robot: Robot) -> str:
    """A kinematic URDF of a serial chain (lengths in the robot's unit): links base, link1 …
    linkN, tip; revolute joints with the model's limits (±1e4 rad where unlimited)."""
    parts = [f'<robot name="{robot.name}">', '  <link name="base"/>']
    parent = "base"
    for j in range(robot.n):
        lo = robot.q_min[j] if np.isfinite(robot.q_min[j]) else -1e4
        hi = robot.q_max[j] if np.isfinite(robot.q_max[j]) else 1e4
        axis = " ".join(f"{v:.17g}" for v in robot.axes[j])
        parts += [f'  <link name="link{j + 1}"/>',
                  f'  <joint name="joint{j + 1}" type="revolute">',
                  f'    <parent link="{parent}"/><child link="link{j + 1}"/>',
                  f"    {_origin(robot.frames[j])}", f'    <axis xyz="{axis}"/>',
                  f'    <limit lower="{lo:.17g}" upper="{hi:.17g}" effort="1" velocity="1"/>',
                  "  </joint>"]
        parent = f"link{j + 1}"
    parts += ['  <link name="tip"/>', '  <joint name="tip_joint" type="fixed">',
              f'    <parent link="{parent}"/><child link="tip"/>',
              f"    {_origin(robot.frames[robot.n])}", "  </joint>", "</robot>"]
    return "\n".join(parts) + "\n"


class IkpyPeer:
    """ikpy's ``inverse_kinematics_frame`` (scipy least squares) on the model's URDF."""

    name = "ikpy"

    def __init__(self, robot: Robot, tol: float) -> None:
        require("ikpy", "bench", "the ikpy peer of ik bench")
        from ikpy.chain import Chain

        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / f"{robot.name}.urdf"
            path.write_text(urdf_text(robot), encoding="utf-8")
            mask = [False] + [True] * robot.n + [False]
            self.chain = Chain.from_urdf_file(str(path), base_elements=["base"],
                                              active_links_mask=mask)
        self.robot, self.tol = robot, tol

    def attempt(self, target: np.ndarray, q0: np.ndarray):
        """(converged, seconds, final q) of one solve from q0."""
        start = time.perf_counter()
        full = self.chain.inverse_kinematics_frame(
            target, initial_position=np.r_[0.0, q0, 0.0], orientation_mode="all",
            tol=self.tol * 1e-3)
        seconds = time.perf_counter() - start
        q = np.asarray(full[1:-1], dtype=float)
        e = np.empty(6)
        chain_pose_error(self.robot.frames, self.robot.axes, q, target, e)
        ok = bool(np.linalg.norm(e[:3]) <= self.tol and np.linalg.norm(e[3:]) <= self.tol
                  and self.robot.within_limits(q))
        return ok, seconds, q


def make_peer(name: str, robot: Robot, tol: float):
    """The peer ``name`` (``PEERS``) for ``robot``; InputError when it is not installed."""
    if name != "ikpy":
        raise InputError(f"unknown peer {name!r}; valid: {', '.join(PEERS)}")
    if not available("ikpy"):
        raise InputError("peer 'ikpy' is not installed (pip install ikpy)")
    return IkpyPeer(robot, tol)
