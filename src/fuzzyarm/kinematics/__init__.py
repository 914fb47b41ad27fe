"""Robot models: planar n-link, DH, chain-file and URDF serial chains, FK and Jacobians (the
robot's length unit: inches for the report's robots, metres for the arms; radians).

``preset("planar2" | "planar3" | "sm2-planar3" | "sm2" | "panda" | "iiwa14" | "gen3")``,
``arm(name, tip)``, ``planar(lengths)``,
``from_dh(table, convention)``, ``load_robot(path)``; every model is a ``Robot``.
"""

from fuzzyarm.kinematics.description import load_robot, robot_from_mapping
from fuzzyarm.kinematics.presets import ARMS, PRESETS, arm, preset, sm2_arm
from fuzzyarm.kinematics.robot import DH_COLUMNS, Robot, chain, from_dh, planar

__all__ = [
    "ARMS",
    "DH_COLUMNS",
    "PRESETS",
    "Robot",
    "arm",
    "chain",
    "from_dh",
    "load_robot",
    "planar",
    "preset",
    "robot_from_mapping",
    "sm2_arm",
]
