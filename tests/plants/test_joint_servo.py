"""The joint plant behind the plant protocol: run in blocks, and stepped by setpoints."""

import itertools

import numpy as np
import pytest

from fuzzyarm.friction.controllers import JointController
from fuzzyarm.ik import make_solver
from fuzzyarm.kinematics import preset
from fuzzyarm.plants import JointPlant, JointServoArm, Plant, simulate_joint, tuned_configs
from fuzzyarm.plants.base import SetpointRamp
from fuzzyarm.plants.joint import LOG_FIELDS, JointServo
from fuzzyarm.teleop import CallbackSource, TaskMap, TeleopLoop


def sine(n: int, joint: int, rate: float = 500.0):
    t = np.arange(n) / rate
    q = 0.3 * joint + 0.02 * np.sin(2 * np.pi * 0.7 * t)
    v = 0.02 * 2 * np.pi * 0.7 * np.cos(2 * np.pi * 0.7 * t)
    return q, v, np.zeros(n)


@pytest.mark.parametrize(("name", "sensor"), [("fuzzy-e", "motor"), ("pid", "link")])
def test_a_run_in_blocks_is_the_run_in_one_piece(name, sensor):
    plant = JointPlant(sensor=sensor, delay_cycles=2)
    config = tuned_configs(name)[1]
    q, v, a = sine(700, 1)
    whole = simulate_joint(plant, 1, JointController(config), q, v, a, hyst0=0.5)
    servo = JointServo(plant, 1, JointController(config), q[0], hyst0=0.5)
    cuts = [0, 1, 2, 13, 300, 700]
    blocks = np.concatenate([servo.run(q[i:j], v[i:j], a[i:j])
                             for i, j in itertools.pairwise(cuts)])
    for k, field in enumerate(LOG_FIELDS):
        np.testing.assert_array_equal(blocks[:, k], whole[field], err_msg=field)
    assert servo.cycles == 700


def test_the_joint_servo_arm_follows_its_setpoints_as_the_batch_run_does():
    arm = JointServoArm()
    assert isinstance(arm, Plant)
    q0 = np.array([-0.35, 0.60, -1.40])
    period, rate = 0.025, arm.plant.control_rate
    measured = arm.reset(q0, period)
    np.testing.assert_allclose(measured, q0, atol=2 * np.pi / arm.plant.encoder_counts)
    goals = [q0 + 0.01, q0 + 0.01, q0 - 0.005] + [q0] * 20
    ramp, refs, t, k = SetpointRamp(q0), [], 0.0, 0  # the servo's references, cycle by cycle
    for goal in goals:
        arm.command(goal)
        measured = arm.advance(period)
        ramp.command(t, goal, period)
        t += period
        while k / rate < t - 1e-9 / rate:
            refs.append(ramp.at(k / rate, period))
            k += 1
    q_ref, v_ref = np.array([r[0] for r in refs]), np.array([r[1] for r in refs])
    for j, config in enumerate(tuned_configs("fuzzy-e")):
        batch = simulate_joint(JointPlant(), j, JointController(config), q_ref[:, j],
                               v_ref[:, j], np.zeros(len(refs)), q0=q0[j])
        assert measured[j] == batch["q_meas"][-1]


def test_the_teleoperation_loop_drives_the_joint_servo_arm():
    robot = preset("planar3")
    goal = TaskMap(robot).pose(robot.fk(robot.q_home + 0.05))
    source = CallbackSource(lambda t: goal)
    loop = TeleopLoop(robot, make_solver("dls", robot), source, JointServoArm(), rate=40.0)
    log = loop.run(2.0)
    assert log.summary()["cycles"] == 80
    assert np.max(np.abs(loop.q_meas - loop.q_cmd)) < 0.01
