"""The MuJoCo SM² arm: geometry from the DH table, inertia calibration, friction holding."""

import numpy as np
import pytest

pytest.importorskip("mujoco")

from fuzzyarm.friction.controllers import ControllerConfig, JointController
from fuzzyarm.friction.models import JointFriction, sm2_friction
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.plants.joint import JointPlant
from fuzzyarm.plants.mujoco_arm import INCH, Q_N1, ArmConfig, MujocoArm


def hold(arm, seconds, q=Q_N1, controllers=None):
    n = round(seconds * arm.config.joint.control_rate) + 1
    q_ref = np.tile(np.asarray(q, float), (n, 1))
    zeros = np.zeros_like(q_ref)
    controllers = controllers or [JointController(ControllerConfig("pd", {"kp": 0.0}))
                                  for _ in range(3)]
    return arm.run(controllers, q_ref, zeros, zeros)


def test_tip_matches_the_kinematic_model_and_inertia_is_calibrated():
    arm = MujocoArm()
    for q in (np.array(Q_N1), np.array([0.3, 0.7, -1.2, 0.4, 0.0, 0.0, 0.0])):
        arm_q = MujocoArm(q_start=q)
        arm_q.reset(q)
        np.testing.assert_allclose(arm_q.data.xpos[arm_q.tip] / INCH, preset("sm2").fk(q)[:3],
                                   atol=1e-6)
    arm.reset(np.array(Q_N1))
    plant = JointPlant()
    np.testing.assert_allclose(arm.inertia(), [plant.joint_inertia(j) for j in range(3)],
                               rtol=1e-9)


def test_friction_holds_the_unactuated_arm_against_the_gc_residual():
    out = hold(MujocoArm(), 1.0)
    assert np.max(np.abs(out["q"] - np.asarray(Q_N1)[:3])) < 5e-4  # presliding only


def test_all_seven_joints_and_flexible_links_run():
    arm = MujocoArm(ArmConfig(driven=7, flexible=True))
    assert arm.model.nv == 9  # 7 joints + 2 mid-link springs
    ctl = [JointController(ControllerConfig("fuzzy-e", {"kp": 200.0, "kd": 40.0},
                                            inertia=10.0)) for _ in range(3)]
    out = hold(arm, 0.5, controllers=ctl)
    assert np.all(np.isfinite(out["q"])) and out["q"].shape == (251, 7)
    assert np.max(np.abs(out["q"][-1] - np.asarray(Q_N1))) < 0.01


def test_set_valued_friction_is_refused():
    plant = JointPlant(friction=JointFriction(params=sm2_friction("karnopp")))
    with pytest.raises(InputError, match="lugre"):
        ArmConfig(joint=plant)


def test_arm_applies_the_commanded_torque_one_cycle_late():
    """The joint plant's one-cycle delay holds on the arm too: a feed-forward torque pulse
    commanded in cycle 0 moves the arm only after cycle 0 with the default delay."""
    n = 10
    q_ref = np.tile(np.asarray(Q_N1, float), (n, 1))
    a_ref = np.zeros_like(q_ref)
    a_ref[:, 0] = 5.0  # J·a_ref ≈ 67 N·m → saturates at 45 N·m, far above breakaway
    first_moves = {}
    for delay in (0, 1):
        plant = JointPlant(delay_cycles=delay, encoder_noise=0.0)
        arm = MujocoArm(ArmConfig(joint=plant))
        ctl = [JointController(ControllerConfig("pd", {}, inertia=plant.joint_inertia(j)))
               for j in range(3)]
        out = arm.run(ctl, q_ref, np.zeros_like(q_ref), a_ref)
        moved = np.abs(out["q"][:, 0] - Q_N1[0]) > 1e-4
        first_moves[delay] = int(np.argmax(moved))
    assert first_moves[1] == first_moves[0] + 1
