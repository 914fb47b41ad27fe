"""Real-time teleoperation of the simulated SM² (SPEC §6): inputs, the loop, safety, arms, log.

``run_session(SessionConfig(robot="sm2", method="fikm", scheme=3, rate=40), duration=10)``
drives the arm from the emulated bird and returns a :class:`SessionLog`; ``build_loop`` gives
the :class:`TeleopLoop` itself (for other input sources, clocks and live control).
"""

from fuzzyarm.plants.arms import KinematicArm, MujocoTeleopArm
from fuzzyarm.teleop.clock import SimulatedClock, WallClock
from fuzzyarm.teleop.inputs import (
    BIRD_PRESETS,
    BirdConfig,
    BirdEmulator,
    CallbackSource,
    LatestSlot,
    QueueSource,
    ReplaySource,
    Sample,
    load_stream,
)
from fuzzyarm.teleop.log import SessionLog
from fuzzyarm.teleop.loop import TeleopLoop
from fuzzyarm.teleop.safety import STATUSES, SafetyConfig
from fuzzyarm.teleop.session import SessionConfig, build_loop, run_session
from fuzzyarm.teleop.workspace import POSE_FIELDS, InputMap, TaskMap

__all__ = [
    "BIRD_PRESETS",
    "POSE_FIELDS",
    "STATUSES",
    "BirdConfig",
    "BirdEmulator",
    "CallbackSource",
    "InputMap",
    "KinematicArm",
    "LatestSlot",
    "MujocoTeleopArm",
    "QueueSource",
    "ReplaySource",
    "SafetyConfig",
    "Sample",
    "SessionConfig",
    "SessionLog",
    "SimulatedClock",
    "TaskMap",
    "TeleopLoop",
    "WallClock",
    "build_loop",
    "load_stream",
    "run_session",
]
