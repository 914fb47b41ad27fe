"""The arms: ideal execution, and the MuJoCo SM² stepped incrementally by the loop."""

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop import KinematicArm, SessionConfig, run_session

mujoco = pytest.importorskip("mujoco")

from fuzzyarm.experiments.friction.runs import stick_band  # noqa: E402
from fuzzyarm.friction.controllers import JointController  # noqa: E402
from fuzzyarm.plants.arms import MujocoTeleopArm  # noqa: E402
from fuzzyarm.plants.gains import tuned_configs  # noqa: E402
from fuzzyarm.plants.joint import JointPlant  # noqa: E402
from fuzzyarm.plants.mujoco_arm import ArmConfig, ArmServo, MujocoArm  # noqa: E402


def test_kinematic_arm_executes_setpoints_ideally():
    arm = KinematicArm(3)
    np.testing.assert_array_equal(arm.reset(np.array([0.1, 0.2, 0.3]), 0.025), [0.1, 0.2, 0.3])
    arm.command(np.array([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(arm.advance(0.025), [1.0, 2.0, 3.0])
    assert arm.period == 0.025 and arm.tip() is None


def test_incremental_servo_cycles_equal_the_batch_run():
    config = ArmConfig(driven=7, flexible=True)
    q0 = np.array([-0.35, 0.6, -1.4, 0.5, 0.0, 0.0, 0.0])
    n = 400
    t = np.arange(n) / 500.0
    q_ref = q0 + 0.05 * np.sin(2 * np.pi * 0.5 * t)[:, None] * np.ones(7)
    v_ref = 0.05 * 2 * np.pi * 0.5 * np.cos(2 * np.pi * 0.5 * t)[:, None] * np.ones(7)
    a_ref = np.zeros_like(q_ref)

    def controllers():
        return [JointController(c) for c in tuned_configs("fuzzy-e")]

    batch = MujocoArm(config, q_start=q0).run(controllers(), q_ref, v_ref, a_ref)
    servo = ArmServo(MujocoArm(config, q_start=q0), controllers(), q_ref[0])
    for k in range(n):
        servo.cycle(q_ref[k], v_ref[k], a_ref[k])
        np.testing.assert_array_equal(servo.q, batch["q"][k])
        np.testing.assert_array_equal(servo.tau, batch["tau"][k])
        np.testing.assert_array_equal(servo.tip, batch["tip"][k])
    assert servo.time == pytest.approx(n / 500.0)


@pytest.mark.parametrize("robot", ["sm2", "sm2-planar3"])
def test_mujoco_arm_holds_then_follows_a_setpoint(robot):
    r = preset(robot)
    arm = MujocoTeleopArm(r, servo="fuzzy-e")
    q0 = r.q_home
    q = arm.reset(q0, 0.025)
    np.testing.assert_allclose(q, q0, atol=1e-4)
    np.testing.assert_allclose(arm.tip(), _point(r, q0), atol=1e-6)
    for _ in range(20):  # 0.5 s at rest: friction and the servos hold the arm
        q = arm.advance(0.025)
    assert np.max(np.abs(q - q0)) < 2e-3
    goal = q0 + 0.05
    for _ in range(5):
        arm.command(goal)
    for _ in range(200):  # 5 s to settle on the new setpoint
        q = arm.advance(0.025)
    # joints 1-3 stop inside their tuned servo's stick band (where it commands breakaway),
    # the friction-free wrist PD servos within 5 mrad
    bands = [stick_band(c, JointPlant(), j) for j, c in enumerate(tuned_configs("fuzzy-e"))]
    bound = np.array([bands[k] if k < 3 else 5e-3 for k in _sm2_joints(r)])
    assert np.all(np.abs(q - goal) <= bound)
    assert arm.time == pytest.approx(5.5)


def _sm2_joints(robot) -> np.ndarray:
    """SM² joint index (0-based) of each of the robot's joints (sm2-planar3: joints 2-4)."""
    return np.arange(7) if robot.n == 7 else np.array([1, 2, 3])


def _point(robot, q):
    """TCP [in] of the full SM² for robot angles q (sm2-planar3: joints 2-4)."""
    full = preset("sm2")
    q7 = np.zeros(7)
    q7[_sm2_joints(robot)] = q
    return full.fk(q7)[:3]


def test_mujoco_arm_refuses_other_robots_and_servos():
    with pytest.raises(InputError, match="sm2"):
        MujocoTeleopArm(preset("planar2"))
    with pytest.raises(InputError, match="servo"):
        MujocoTeleopArm(preset("sm2"), servo="fuzzy-tune")
    with pytest.raises(InputError, match="servo_rate"):
        MujocoTeleopArm(preset("sm2"), servo_rate=1e6)


def test_teleoperation_on_the_mujoco_arm_tracks_the_bird():
    config = SessionConfig(robot="sm2-planar3", rate=30.0, arm="mujoco", servo="fuzzy-e")
    log = run_session(config, 6.0)
    summary = log.summary()
    target = np.column_stack([log.column("target_X"), log.column("target_Y")])
    target = target[np.all(np.isfinite(target), axis=1)]  # (no target before the first input)
    largest_move = np.max(np.linalg.norm(target - target[0], axis=1))
    # the study's "works": the error stays within a quarter of the operator's largest move
    assert summary["status"] == "ok" and summary["max_error"] <= 0.25 * largest_move
    # the tip is MuJoCo's (flexible booms), not the kinematics of the measured angles
    tip = np.column_stack([log.column("tip_X"), log.column("tip_Y")])
    assert np.all(np.isfinite(tip)) and np.ptp(tip[:, 0]) > 0.1
