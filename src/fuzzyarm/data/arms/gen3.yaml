# Kinova Gen3, 7 DOF (no vision module): kinematics, joint limits and link inertias (no meshes).
# Lengths in metres, angles in radians, masses in kg, inertias in kg·m² about the centre of mass.
#
# Sources:
# - Joint origins (xyz/rpy), axes and inertials: Kinova's ros_kortex kortex_description,
#   arms/gen3/7dof/urdf/GEN3_URDF_V12.urdf (BSD-3-Clause); its rounded angles 1.5708 and
#   3.1416 are written here as pi/2 and pi. tests/kinematics/test_arms.py checks the chain
#   against the classic DH table of the Kinova Gen3 user guide (d = -0.2848, -0.0118,
#   -0.4208, -0.0128, -0.3143, 0, -0.1674; all alpha = pi/2 but the last, pi; theta offsets
#   0, pi, ..., pi after a base flip alpha_0 = pi): the guide rounds the lengths to 0.1 mm and
#   leaves out the URDF's 0.175 mm wrist offsets, so the two agree to about 1 mm.
# - Joint limits: Kinova Gen3 user guide, joints 2, 4, 6: +-128.9, +-147.8, +-120.3 degrees;
#   joints 1, 3, 5, 7 turn without limit (the URDF's wider +-2.41, +-2.66, +-2.23 rad are
#   not used).
# - Home pose: Kinova's factory "Home" position (0, 15, 180, 230 = -130, 0, 55, 90 degrees).
# - Tips: end_effector = the URDF's EndEffector_Link (the tool flange, 0.061525 m past the
#   bracelet frame, z out of the flange); bracelet = the Bracelet_Link frame.
name: gen3
type: chain
unit: m
task: pose
joints:
  - {name: joint_1, xyz: [0, 0, 0.15643], rpy: [pi, 0, 0],
     mass: 1.3773, com: [-2.3e-05, -0.010364, -0.07336],
     inertia: [0.00457, 1e-06, 2e-06, 0.004831, 0.000448, 0.001409]}
  - {name: joint_2, xyz: [0, 0.005375, -0.12838], rpy: [pi/2, 0, 0], lower: -128.9deg,
     upper: 128.9deg, mass: 1.1636, com: [-4.4e-05, -0.09958, -0.013278],
     inertia: [0.011088, 5e-06, 0, 0.001072, -0.000691, 0.011255]}
  - {name: joint_3, xyz: [0, -0.21038, -0.006375], rpy: [-pi/2, 0, 0],
     mass: 1.1636, com: [-4.4e-05, -0.006641, -0.117892],
     inertia: [0.010932, 0, -7e-06, 0.011127, 0.000606, 0.001043]}
  - {name: joint_4, xyz: [0, 0.006375, -0.21038], rpy: [pi/2, 0, 0], lower: -147.8deg,
     upper: 147.8deg, mass: 0.9302, com: [-1.8e-05, -0.075478, -0.015006],
     inertia: [0.008147, -1e-06, 0, 0.000631, -0.0005, 0.008316]}
  - {name: joint_5, xyz: [0, -0.20843, -0.006375], rpy: [-pi/2, 0, 0],
     mass: 0.6781, com: [1e-06, -0.009432, -0.063883],
     inertia: [0.001596, 0, 0, 0.001607, 0.000256, 0.000399]}
  - {name: joint_6, xyz: [0, 0.00017505, -0.10593], rpy: [pi/2, 0, 0], lower: -120.3deg,
     upper: 120.3deg, mass: 0.6781, com: [1e-06, -0.045483, -0.00965],
     inertia: [0.001641, 0, 0, 0.00041, -0.000278, 0.001641]}
  - {name: joint_7, xyz: [0, -0.10593, -0.00017505], rpy: [-pi/2, 0, 0],
     mass: 0.5006, com: [-0.000281, -0.011402, -0.029798],
     inertia: [0.000587, 3e-06, 3e-06, 0.000369, 0.000118, 0.000609]}
tips:
  end_effector: {xyz: [0, 0, -0.061525], rpy: [pi, 0, 0]}
  bracelet: {xyz: [0, 0, 0]}
tip: end_effector
q_home: [0, 15deg, 180deg, -130deg, 0, 55deg, 90deg]
# normalisation length: the upper arm, joint 2 to joint 4 (2 x 0.21038)
l_max: 0.42076
