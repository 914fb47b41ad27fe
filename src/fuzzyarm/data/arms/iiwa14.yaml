# KUKA LBR iiwa 14 R820, 7 DOF: kinematics, joint limits and link inertias (no meshes).
# Lengths in metres, angles in radians, masses in kg, inertias in kg·m² about the centre of mass.
#
# Sources:
# - Joint origins (xyz/rpy), axes and inertials: Drake's iiwa14_no_collision.urdf
#   (RobotLocomotion/drake, manipulation/models/iiwa_description; BSD-3-Clause). Its segment
#   lengths add up to KUKA's published dimensions, the standard DH table that
#   tests/kinematics/test_arms.py evaluates independently: d = (0.36, 0, 0.42, 0, 0.4, 0,
#   0.126), a = 0, alpha = (-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0) (0.1575 + 0.2025,
#   0.2045 + 0.2155, 0.1845 + 0.2155, 0.081 + 0.045 in the URDF).
# - Joint limits: KUKA LBR iiwa 14 R820 data sheet, +-170, +-120, +-170, +-120, +-170, +-120,
#   +-175 degrees (the URDF's 2.96706, 2.09440, 3.05433 rad).
# - Home pose: a bent, non-singular pose chosen here (the straight-up zero pose is singular).
# - Tips: flange 0.045 m past the iiwa_link_7 frame, 0.126 m past the wrist centre where the
#   axes of joints 6 and 7 cross (KUKA's d7; the media flange is not included); "link7" is the
#   iiwa_link_7 frame itself.
name: iiwa14
type: chain
unit: m
task: pose
joints:
  - {name: iiwa_joint_1, xyz: [0, 0, 0.1575], rpy: [0, 0, 0], lower: -170deg, upper: 170deg,
     mass: 5.76, com: [0, -0.03, 0.12], inertia: [0.033, 0, 0, 0.0333, 0, 0.0123]}
  - {name: iiwa_joint_2, xyz: [0, 0, 0.2025], rpy: [pi/2, 0, pi], lower: -120deg,
     upper: 120deg, mass: 6.35, com: [0.0003, 0.059, 0.042],
     inertia: [0.0305, 0, 0, 0.0304, 0, 0.011]}
  - {name: iiwa_joint_3, xyz: [0, 0.2045, 0], rpy: [pi/2, 0, pi], lower: -170deg,
     upper: 170deg, mass: 3.5, com: [0, 0.03, 0.13], inertia: [0.025, 0, 0, 0.0238, 0, 0.0076]}
  - {name: iiwa_joint_4, xyz: [0, 0, 0.2155], rpy: [pi/2, 0, 0], lower: -120deg, upper: 120deg,
     mass: 3.5, com: [0, 0.067, 0.034], inertia: [0.017, 0, 0, 0.0164, 0, 0.006]}
  - {name: iiwa_joint_5, xyz: [0, 0.1845, 0], rpy: [-pi/2, pi, 0], lower: -170deg,
     upper: 170deg, mass: 3.5, com: [0.0001, 0.021, 0.076],
     inertia: [0.01, 0, 0, 0.0087, 0, 0.00449]}
  - {name: iiwa_joint_6, xyz: [0, 0, 0.2155], rpy: [pi/2, 0, 0], lower: -120deg, upper: 120deg,
     mass: 1.8, com: [0, 0.0006, 0.0004], inertia: [0.0049, 0, 0, 0.0047, 0, 0.0036]}
  - {name: iiwa_joint_7, xyz: [0, 0.081, 0], rpy: [-pi/2, pi, 0], lower: -175deg,
     upper: 175deg, mass: 1.2, com: [0, 0, 0.02], inertia: [0.001, 0, 0, 0.001, 0, 0.001]}
tips:
  flange: {xyz: [0, 0, 0.045]}
  link7: {xyz: [0, 0, 0]}
tip: flange
q_home: [0, 30deg, 0, -60deg, 0, 90deg, 0]
# normalisation length: the upper arm, joint 2 to joint 4 (KUKA's d3; the URDF splits it)
l_max: 0.42
