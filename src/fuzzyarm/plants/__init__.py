"""What is driven: the simulated SM² and its joints, with the servos that drive them.

- :mod:`~fuzzyarm.plants.base`: :class:`Plant`, the one protocol of a setpoint-driven plant
  (``reset(q0, period)``, ``command(q)``, ``advance(dt)`` → measured joint angles, ``tip()``);
- :mod:`~fuzzyarm.plants.arms`: the setpoint-driven plants — :class:`KinematicArm` (ideal),
  :class:`JointServoArm` (SM²'s joints 1–3 as joint plants under their servos) and
  :class:`MujocoTeleopArm` (the 7-DOF SM² in MuJoCo with its joint servos);
- :mod:`~fuzzyarm.plants.joint`: :class:`JointPlant`, SM²'s joints 1–3 as fast single-joint
  plants (flexible drive, delay, encoder), their compiled closed loop
  (:func:`simulate_joint` along a whole reference, :class:`~fuzzyarm.plants.joint.JointServo`
  a block of cycles at a time) and :func:`open_loop`;
- :mod:`~fuzzyarm.plants.mujoco_arm`: the SM² arm as a MuJoCo model (optional dependency,
  extra ``sim``) and :class:`~fuzzyarm.plants.mujoco_arm.ArmServo`, its joint servos run one
  control cycle at a time;
- :mod:`~fuzzyarm.plants.gains`: the shipped tuned servo gains (``data/tuned.json``).

Units: joint angles rad, time s, torques N·m; tip positions in inches in the base frame (the
kinematic models' unit; MuJoCo works in metres inside).

Layers: the plants use the friction models and the servos' control laws
(:mod:`fuzzyarm.friction.models`, :mod:`fuzzyarm.friction.controllers`, which import nothing
of the plants); the friction study's experiment and tuning and the teleoperation loop use the
plants.
"""

from fuzzyarm.plants.arms import JointServoArm, KinematicArm, MujocoTeleopArm, have_mujoco
from fuzzyarm.plants.base import Plant
from fuzzyarm.plants.gains import load_tuned, tuned_configs
from fuzzyarm.plants.joint import JointPlant, open_loop, simulate_joint

__all__ = [
    "JointPlant",
    "JointServoArm",
    "KinematicArm",
    "MujocoTeleopArm",
    "Plant",
    "have_mujoco",
    "load_tuned",
    "open_loop",
    "simulate_joint",
    "tuned_configs",
]
