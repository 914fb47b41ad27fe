"""Joint friction simulation and the report's friction compensation controllers.

- :mod:`~fuzzyarm.friction.models`: Coulomb/viscous, Stribeck, Karnopp and LuGre friction,
  SM² defaults (static friction 30 % of peak torque), variation and GC residual.
- :mod:`~fuzzyarm.friction.plant`: the fast single-joint plant and its compiled closed loop.
- :mod:`~fuzzyarm.friction.mujoco_arm`: the SM² arm in MuJoCo (optional dependency).
- :mod:`~fuzzyarm.friction.controllers`: PD/PID + constant compensation and the fuzzy schemes.
- :mod:`~fuzzyarm.friction.experiment`: the standard N1→N2→N1 experiment and its metrics.
- :mod:`~fuzzyarm.friction.tuning`: the same automatic tuning for every controller.
- :mod:`~fuzzyarm.friction.run`: one tuned controller on either plant.
"""

from fuzzyarm.friction.controllers import CONTROLLERS, ControllerConfig, JointController
from fuzzyarm.friction.models import FrictionParams, JointFriction, sm2_friction
from fuzzyarm.friction.plant import JointPlant, open_loop, simulate_joint

__all__ = [
    "CONTROLLERS",
    "ControllerConfig",
    "FrictionParams",
    "JointController",
    "JointFriction",
    "JointPlant",
    "open_loop",
    "simulate_joint",
    "sm2_friction",
]
