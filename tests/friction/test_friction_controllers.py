"""Controllers: SPEC §3.3.1 vectors through the FCL file, bookkeeping, closed-loop identity."""

import numpy as np
import pytest

from fuzzyarm.friction.controllers import ControllerConfig, JointController
from fuzzyarm.friction.models import COMMAND_UNIT
from fuzzyarm.infra.errors import InputError
from fuzzyarm.plants.joint import JointPlant, simulate_joint


@pytest.mark.parametrize(("e", "tau_units"), [(0.0026, 1498.5), (0.001, 576.35),
                                              (0.01, 2244.96), (-0.05, -3699.23),
                                              (0.2, 4500.0)])
def test_error_only_compensator_matches_spec_vectors(e, tau_units):
    # kp = kd = 0 and no reference acceleration: the torque is K_1·u with K_1 = 4500 units
    ctl = JointController(ControllerConfig("fuzzy-e", {"kp": 0.0, "kd": 0.0},
                                           k_fuzzy=4500 * COMMAND_UNIT))
    tau = ctl.step(e, 0.0, 0.0, 0.0, 0.002)
    assert tau / COMMAND_UNIT == pytest.approx(tau_units, rel=2e-5)


def test_pd_law_and_constant_compensation_band():
    cfg = ControllerConfig("pd", {"kp": 100.0, "kd": 10.0, "tau0": 5.0, "eps": 0.01},
                           inertia=2.0)
    ctl = JointController(cfg)
    # outside the band: kp·e + kd·(v_ref − v) + J·a_ref + tau0·sgn(e)
    assert ctl.step(0.02, 0.1, 0.3, 1.5, 0.002) == pytest.approx(2.0 + 2.0 + 3.0 + 5.0)
    # inside the band the compensation is linear: tau0·e/eps
    assert ctl.step(-0.005, 0.0, 0.0, 0.0, 0.002) == pytest.approx(-0.5 - 2.5)
    reference = JointController(ControllerConfig("pd", {"kp": 0.0, "tau0": 5.0},
                                                 compensation="reference"))
    assert reference.step(0.3, 0.0, 0.0, 0.0, 0.002) == 0.0  # vanishes at rest
    assert reference.step(0.0, 0.0, -0.1, 0.0, 0.002) == pytest.approx(-5.0)


def test_pid_integral_state_and_reset():
    ctl = JointController(ControllerConfig("pid", {"kp": 0.0, "kd": 0.0, "ki": 50.0}))
    for _ in range(10):
        tau = ctl.step(0.01, 0.0, 0.0, 0.0, 0.002)
    assert ctl.state[0] == pytest.approx(10 * 0.01 * 0.002)
    assert tau == pytest.approx(50.0 * 2e-4)
    ctl.reset()
    assert np.all(ctl.state == 0.0)


def test_error_velocity_scheme_raises_output_at_low_velocity():
    cfg = ControllerConfig("fuzzy-evd", {"kp": 0.0, "kd": 0.0, "k_scale": 1.0}, k_fuzzy=1.0,
                           v_max=0.2)
    ctl = JointController(cfg)
    assert ctl.step(0.0026, 0.0, 0.0, 0.0, 0.002) == pytest.approx(0.667)  # Z column: PS→PM
    assert ctl.step(0.0026, 0.0, 0.2, 0.0, 0.002) == pytest.approx(0.333)  # P column: Table 1


def test_fuzzy_tuning_pd_follows_eq_2_4():
    cfg = ControllerConfig("fuzzy-tune", {"kp": 100.0, "kv": 20.0, "tau0": 2.0}, v_max=0.2)
    ctl = JointController(cfg)
    # large error, at rest: r = 0.1, kp = max(kp0, tau_min/e1·1) = 400, ė = 0 → no kv term
    assert ctl.step(0.01, 0.0, 0.0, 0.0, 0.002) == pytest.approx(0.9 * 400 * 0.01)
    # mid-trajectory (|v_ref| = v_max → r = 0.8), ė = 0.05 rad/s
    tau = ctl.step(0.01, 0.15, 0.2, 0.0, 0.002)
    assert tau == pytest.approx(0.2 * 400 * 0.01 + 0.8 * 20 * (np.deg2rad(2.0) + 0.05))


def test_bad_configuration_and_inputs_are_rejected():
    with pytest.raises(InputError, match="unknown gain 'ki'"):
        ControllerConfig("pd", {"ki": 1.0})
    with pytest.raises(InputError, match="valid"):
        ControllerConfig("lqr")
    ctl = JointController(ControllerConfig("pd", {"kp": 1.0}))
    with pytest.raises(InputError, match="non-finite"):
        ctl.step(float("nan"), 0.0, 0.0, 0.0, 0.002)


def test_compiled_loop_runs_the_same_law_as_the_python_object():
    plant = JointPlant()
    t = np.arange(1500) / plant.control_rate
    q_ref = 0.05 * np.clip(t, 0, 1)
    v_ref = np.where(t < 1, 0.05, 0.0)
    a_ref = np.zeros_like(t)
    cfg = ControllerConfig("pid", {"kp": 800.0, "kd": 60.0, "tau0": 5.0, "eps": 1e-3,
                                   "ki": 400.0}, inertia=plant.joint_inertia(0))
    log = simulate_joint(plant, 0, JointController(cfg), q_ref, v_ref, a_ref)
    replay = JointController(cfg)
    tau = [replay.step(q_ref[k] - log["q_meas"][k], log["v_meas"][k], v_ref[k], a_ref[k],
                       1 / plant.control_rate) for k in range(len(t))]
    peak = plant.peak_torque[0]
    np.testing.assert_allclose(np.clip(tau, -peak, peak), log["tau"], rtol=1e-12, atol=1e-12)
