# Franka Emika Panda, 7 DOF: kinematics, joint limits and link inertias (no meshes).
# Lengths in metres, angles in radians, masses in kg, inertias in kg·m² about the centre of mass.
#
# Sources:
# - Joint origins (xyz/rpy), axes, limits and inertials: franka_ros franka_description
#   panda.urdf (Apache-2.0), as shipped by example-robot-data 6.0.0 (PyPI),
#   robots/panda_description/urdf/panda.urdf. Its link frames are the frames of Franka's
#   published Craig (modified DH) table, which tests/kinematics/test_arms.py evaluates
#   independently: a = (0, 0, 0, 0.0825, -0.0825, 0, 0.088), d = (0.333, 0, 0.316, 0, 0.384,
#   0, 0), alpha = (0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2), flange F: d = 0.107.
# - Joint limits: Franka's "Robot and interface specifications" (q_min/q_max), the same values.
# - Home pose: Franka's "ready" pose (franka_ros / libfranka examples).
# - Tips: flange F 0.107 m past joint 7 (the URDF's panda_link8); hand_tcp = the Franka Hand's
#   TCP (panda_hand rotated -pi/4 about z, then 0.1034 m along z; franka_ros panda_hand_tcp).
name: panda
type: chain
unit: m
task: pose
joints:
  - {name: panda_joint1, xyz: [0, 0, 0.333], rpy: [0, 0, 0], lower: -2.8973, upper: 2.8973,
     mass: 4.970684, com: [0.003875, 0.002081, -0.04762],
     inertia: [0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117]}
  - {name: panda_joint2, xyz: [0, 0, 0], rpy: [-pi/2, 0, 0], lower: -1.7628, upper: 1.7628,
     mass: 0.646926, com: [-0.003141, -0.02872, 0.003495],
     inertia: [0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995]}
  - {name: panda_joint3, xyz: [0, -0.316, 0], rpy: [pi/2, 0, 0], lower: -2.8973, upper: 2.8973,
     mass: 3.228604, com: [0.027518, 0.039252, -0.066502],
     inertia: [0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083]}
  - {name: panda_joint4, xyz: [0.0825, 0, 0], rpy: [pi/2, 0, 0], lower: -3.0718, upper: -0.0698,
     mass: 3.587895, com: [-0.05317, 0.104419, 0.027454],
     inertia: [0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323]}
  - {name: panda_joint5, xyz: [-0.0825, 0.384, 0], rpy: [-pi/2, 0, 0], lower: -2.8973,
     upper: 2.8973, mass: 1.225946, com: [-0.011953, 0.041065, -0.038437],
     inertia: [0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627]}
  - {name: panda_joint6, xyz: [0, 0, 0], rpy: [pi/2, 0, 0], lower: -0.0175, upper: 3.7525,
     mass: 1.666555, com: [0.060149, -0.014117, -0.010517],
     inertia: [0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433]}
  - {name: panda_joint7, xyz: [0.088, 0, 0], rpy: [pi/2, 0, 0], lower: -2.8973, upper: 2.8973,
     mass: 0.735522, com: [0.010517, -0.004252, 0.061597],
     inertia: [0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815]}
tips:
  flange: {xyz: [0, 0, 0.107]}
  hand_tcp: {xyz: [0, 0, 0.2104], rpy: [0, 0, -pi/4]}
tip: flange
q_home: [0, -pi/4, 0, -3*pi/4, 0, pi/2, pi/4]
