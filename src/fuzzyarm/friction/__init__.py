"""Joint friction and its compensation: the report's friction study (SPEC §3).

- :mod:`~fuzzyarm.friction.models`: Coulomb/viscous, Stribeck, Karnopp and LuGre friction,
  SM² defaults (static friction 30 % of peak torque), variation and GC residual.
- :mod:`~fuzzyarm.friction.controllers`: PD/PID + constant compensation and the fuzzy schemes
  (the control laws of the joint servos).
- :mod:`~fuzzyarm.friction.experiment`: the standard N1→N2→N1 experiment and its metrics.
- :mod:`~fuzzyarm.friction.tuning`: the same automatic tuning for every controller.
- :mod:`~fuzzyarm.friction.run`: one tuned controller on either plant.

Layers: the models and controllers import nothing of the plants; the plants they act in (the
joint plant, the MuJoCo arm, the shipped servo gains) are :mod:`fuzzyarm.plants`, above them;
the experiment, tuning and run sit above the plants.
"""

from fuzzyarm.friction.controllers import CONTROLLERS, ControllerConfig, JointController
from fuzzyarm.friction.models import FrictionParams, JointFriction, sm2_friction

__all__ = [
    "CONTROLLERS",
    "ControllerConfig",
    "FrictionParams",
    "JointController",
    "JointFriction",
    "sm2_friction",
]
