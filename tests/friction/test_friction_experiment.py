"""The standard experiment: references from the sm2 model, metrics, tuning, ordering."""

import numpy as np
import pytest

from fuzzyarm.friction import experiment as ex
from fuzzyarm.friction.controllers import ControllerConfig
from fuzzyarm.friction.tuning import (
    TuningSetup,
    rest_stiffness,
    stiffness_limit,
    tune_joint,
)
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.plants.gains import servo_config
from fuzzyarm.plants.joint import JointPlant


@pytest.mark.parametrize("direction", ex.DIRECTIONS)
def test_reference_is_a_straight_line_with_constant_orientation(direction):
    ref = ex.reference(direction, 5.0)
    x = preset("sm2").fk(ref.q[::50])
    np.testing.assert_allclose(x, ref.x[::50], atol=1e-6)
    np.testing.assert_allclose(ref.x[:, 3:] - ref.x[:1, 3:], 0.0, atol=1e-12)  # orientation
    chord = ref.x[-1, :3] - ref.x[0, :3]
    offsets = ref.x[:, :3] - ref.x[0, :3]
    np.testing.assert_allclose(np.cross(offsets, chord), 0.0, atol=1e-9)   # on the line
    assert np.all(ref.v[ref.t > 5.0] == 0.0)
    np.testing.assert_allclose(np.gradient(ref.q[:, 0], ref.t)[10:2400], ref.v[10:2400, 0],
                               atol=2e-4)
    assert abs(np.degrees(ref.q[-1, 0] - ref.q[0, 0])) > 30  # joint 1 makes the major move


def test_reference_rejects_bad_arguments():
    with pytest.raises(InputError, match="direction"):
        ex.reference("N3->N1", 5.0)
    with pytest.raises(InputError, match="duration"):
        ex.reference("N1->N2", 20.0)


def test_metrics_and_hunting_detection():
    t = np.arange(7501) / 500.0
    e = np.where(t < 8, 0.0, 1e-3 * np.sin(2 * np.pi * t / 0.8))
    m = ex.joint_metrics(t, e, np.ones_like(t), 5.0)
    assert m["hunting"] and m["hunting_period_s"] == pytest.approx(0.8, rel=0.02)
    assert m["hunting_amplitude_deg"] == pytest.approx(np.degrees(1e-3), rel=0.02)
    assert m["dynamic_error"] == pytest.approx(np.degrees(np.trapezoid(np.abs(e), t)))
    assert m["max_error_deg"] == pytest.approx(np.degrees(1e-3), rel=1e-3)
    assert m["effort"] == pytest.approx(15.0, rel=1e-3) and m["chattering"] == 0.0
    still = ex.joint_metrics(t, np.full_like(t, 2e-3), np.zeros_like(t), 5.0)
    assert not still["hunting"] and still["steady_state_error_deg"] == pytest.approx(
        np.degrees(2e-3))


def test_slip_events_reveal_a_20_s_stick_slip_cycle_that_a_short_window_misses():
    """Rest 10 s at +a, slip to −a, rest 10 s, …: a 20-s cycle, found over a 60-s hold."""
    t = np.arange(65 * 500 + 1) / 500.0
    a = 1e-3
    e = np.where(t < 5, 0.05 * (5 - t), a * np.sign(np.sin(2 * np.pi * (t - 5) / 20 + 1e-9)))
    m = ex.joint_metrics(t, e, np.zeros_like(t), 5.0, threshold=2e-4)
    assert m["hunting"] and m["hunting_period_s"] == pytest.approx(20.0, rel=0.02)
    assert m["hunting_amplitude_deg"] == pytest.approx(np.degrees(a), rel=0.02)
    assert m["slips"] == 5
    short = ex.joint_metrics(t[t <= 15], e[t <= 15], np.zeros(np.sum(t <= 15)), 5.0)
    assert not short["hunting"]  # one rest in the report's 15-s window: nothing to see


def _stick_slip_plant() -> JointPlant:
    from fuzzyarm.friction.models import JointFriction, sm2_friction

    return JointPlant(friction=JointFriction(params=sm2_friction("stick-slip")))


def test_pid_without_compensation_hunts_on_exact_stick_slip_over_a_long_hold():
    """Static > Coulomb level and an integrator: the joint sticks, winds up, slips past the
    target and sticks on the other side, every 10–30 s (Armstrong-Hélouvry & Amin 1996)."""
    plant = _stick_slip_plant()
    cfg = servo_config("pid", 0, plant, {"kp": 1000.0, "kd": 30.0, "ki": 1000.0, "tau0": 0.0,
                                        "eps": 1e-3})
    long = ex.run_joint(plant, 0, cfg, "N1->N2", 5.0, hold=60.0)
    assert long["hunting"] and 10.0 < long["hunting_period_s"] < 30.0
    assert long["hunting_amplitude_deg"] > np.degrees(ex.presliding(plant, 0))
    standard = ex.run_joint(plant, 0, cfg, "N1->N2", 5.0)  # the report's 15-s protocol
    assert not standard["hunting"]
    assert standard["steady_state_error_deg"] == long["steady_state_error_deg"]  # read at 15 s


def test_settled_runs_do_not_hunt():
    plant = _stick_slip_plant()
    cfg = servo_config("pd", 0, plant, {"kp": 800.0, "kd": 60.0, "tau0": 0.0, "eps": 1e-3})
    row = ex.run_joint(plant, 0, cfg, "N1->N2", 5.0, hold=60.0)
    assert not row["hunting"] and row["slips"] <= 1
    t = np.arange(30 * 500 + 1) / 500.0
    still = ex.joint_metrics(t, 1e-3 * np.exp(-t), np.zeros_like(t), 5.0)
    assert not still["hunting"] and still["slips"] == 0


def test_hold_outside_the_protocol_range_is_refused():
    plant = JointPlant()
    cfg = servo_config("pd", 0, plant, {"kp": 800.0, "kd": 60.0, "tau0": 0.0, "eps": 1e-3})
    for hold in (10.0, float("nan"), 4000.0):
        with pytest.raises(InputError, match="hold"):
            ex.run_joint(plant, 0, cfg, "N1->N2", 5.0, hold=hold)


def test_residual_gravity_makes_the_directions_differ():
    plant = JointPlant()
    cfg = servo_config("pd", 1, plant, {"kp": 800.0, "kd": 80.0, "tau0": 0.1, "eps": 0.01})
    rows = [ex.run_joint(plant, 1, cfg, d, 5.0) for d in ex.DIRECTIONS]
    a, b = (r["steady_state_error_deg"] for r in rows)
    assert abs(a - b) > 0.1 * (a + b) / 2


def test_short_tuning_spends_the_same_budget_and_respects_the_stiffness_cap():
    plant = JointPlant()
    setup = TuningSetup(budget=10, sobol=8)
    results = {
        "fuzzy-e": tune_joint("fuzzy-e", 0, plant, setup),
        "pd": tune_joint("pd", 0, plant, setup),
        "pd-vref": tune_joint("pd", 0, plant, setup, compensation="reference"),
    }
    assert all(r["evaluations"] == 10 for r in results.values())
    for name, result in results.items():
        base = name.split("-vref")[0]
        cfg = servo_config(base, 0, plant, result["gains"])
        if name.endswith("-vref"):
            cfg = ControllerConfig(**{**cfg.__dict__, "compensation": "reference"})
        assert rest_stiffness(cfg, plant, 0) <= stiffness_limit(plant, 0) or not result["feasible"]
