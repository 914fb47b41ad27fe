"""The joint plant's fidelity effects: two-mass flexibility, control delay, encoder jitter."""

import numpy as np
import pytest

from fuzzyarm.friction.controllers import ControllerConfig, JointController
from fuzzyarm.friction.models import JointFriction, sm2_gravity_residual, sm2_variation
from fuzzyarm.infra.errors import InputError
from fuzzyarm.plants.joint import JointPlant, open_loop, simulate_joint


def frictionless(**changes) -> JointPlant:
    fr = JointFriction(variation=sm2_variation(on=False), gravity=sm2_gravity_residual(on=False))
    return JointPlant(friction=fr, **changes).with_(friction_scale=0.0)


def oscillation_frequency(x: np.ndarray, rate: float) -> float:
    """Mean frequency [Hz] from the zero crossings of a zero-mean signal."""
    crossings = np.nonzero(np.diff(np.sign(x - np.mean(x))) != 0)[0]
    return rate / (2 * np.mean(np.diff(crossings)))


@pytest.mark.parametrize("joint", [0, 2])
def test_locked_drive_link_mode_matches_the_flex_frequency_parameter(joint):
    plant = frictionless(flex_frequency=3.0, flex_damping=0.0)
    assert plant.natural_frequency(joint, locked=True) == pytest.approx(3.0)
    # a drive far heavier than the link is a locked drive: the link rings at flex_frequency
    heavy = plant.with_(rotor_inertia=tuple(1e5 for _ in plant.inertia),
                        inertia=tuple(1e5 + i for i in plant.inertia))
    heavy = heavy.with_(flex_frequency=3.0 * np.sqrt(plant.link_inertia(joint)
                                                     / heavy.link_inertia(joint)))
    out = open_loop(heavy, joint, np.zeros(10000), deflection=1e-3)
    measured = oscillation_frequency(out["q_link"] - out["q"], heavy.physics_rate)
    assert measured == pytest.approx(heavy.natural_frequency(joint, locked=True), rel=0.01)


def test_free_two_mass_mode_and_rigid_switch():
    plant = frictionless(flex_damping=0.0)
    out = open_loop(plant, 0, np.zeros(5000), deflection=1e-3)
    measured = oscillation_frequency(out["q_link"] - out["q"], plant.physics_rate)
    assert measured == pytest.approx(plant.natural_frequency(0), rel=0.01)
    assert plant.natural_frequency(0) > 3 * plant.natural_frequency(0, locked=True)
    rigid = open_loop(plant.with_(flexible=False), 0, np.full(500, 1.0))
    np.testing.assert_array_equal(rigid["q"], rigid["q_link"])
    # rigid: one inertia, the whole joint's
    assert rigid["v"][-1] == pytest.approx(500 / plant.physics_rate / plant.joint_inertia(0))


def test_heavier_payload_lowers_the_mode_with_the_structure_unchanged():
    light, heavy = JointPlant(payload=2.0), JointPlant(payload=4.0)
    assert heavy.stiffness(0) == light.stiffness(0)
    assert heavy.natural_frequency(0, locked=True) < light.natural_frequency(0, locked=True)


def feedforward_response(plant: JointPlant) -> tuple[np.ndarray, np.ndarray]:
    """Motor angle and commanded torque under a pure feed-forward command J·a_ref."""
    n = 200
    cfg = ControllerConfig("pd", {}, inertia=plant.joint_inertia(0))  # kp = kd = τ0 = 0
    a_ref = np.where(np.arange(n) < 50, 0.2, 0.0)
    log = simulate_joint(plant, 0, JointController(cfg), np.zeros(n), np.zeros(n), a_ref)
    return log["q"], log["tau"]


@pytest.mark.parametrize("flexible", [False, True])
def test_one_cycle_delay_shifts_the_response_by_one_cycle(flexible):
    base = frictionless(encoder_noise=0.0, flexible=flexible)
    prompt, tau0 = feedforward_response(base.with_(delay_cycles=0))
    late, tau1 = feedforward_response(base.with_(delay_cycles=1))
    np.testing.assert_array_equal(tau0, tau1)  # same commands ...
    assert late[0] == 0.0 and prompt[0] > 0.0   # ... applied one cycle later
    np.testing.assert_allclose(late[1:], prompt[:-1], rtol=1e-9, atol=1e-15)


def test_encoder_jitter_is_seeded_and_at_the_stated_level():
    plant = frictionless(encoder_noise=1.0, flexible=False)
    n = 5000
    cfg = ControllerConfig("pd", {"kp": 0.0}, inertia=1.0)  # no torque: the joint stays put
    runs = [simulate_joint(p, 0, JointController(cfg), np.zeros(n), np.zeros(n), np.zeros(n))
            for p in (plant, plant, plant.with_(noise_seed=1))]
    np.testing.assert_array_equal(runs[0]["q_meas"], runs[1]["q_meas"])
    assert not np.array_equal(runs[0]["q_meas"], runs[2]["q_meas"])
    count = 2 * np.pi / plant.encoder_counts
    assert np.all(runs[0]["q"] == 0.0)
    assert np.std(runs[0]["q_meas"]) / count == pytest.approx(np.sqrt(1 + 1 / 12), rel=0.1)
    assert np.std(runs[0]["v_meas"]) > 0.0  # the velocity estimate is noisy too


def test_plant_rejects_bad_fidelity_parameters():
    with pytest.raises(InputError, match="delay_cycles"):
        JointPlant(delay_cycles=-1)
    with pytest.raises(InputError, match="flex_frequency"):
        JointPlant(flex_frequency=0.0)
    with pytest.raises(InputError, match="physics_rate too low"):
        JointPlant(physics_rate=250.0, control_rate=250.0)
    with pytest.raises(InputError, match="encoder_noise"):
        JointPlant(encoder_noise=float("nan"))
    with pytest.raises(InputError, match="NaN"):
        open_loop(JointPlant(), 0, np.array([np.inf]))
