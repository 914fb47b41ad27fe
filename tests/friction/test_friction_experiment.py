"""The standard experiment: references from the sm2 model, metrics, tuning, ordering."""

import numpy as np
import pytest

from fuzzyarm.errors import InputError
from fuzzyarm.friction import experiment as ex
from fuzzyarm.friction.controllers import ControllerConfig
from fuzzyarm.friction.plant import JointPlant
from fuzzyarm.friction.tuning import TuningSetup, make_config, tune_joint
from fuzzyarm.kinematics import preset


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


def test_residual_gravity_makes_the_directions_differ():
    plant = JointPlant()
    cfg = make_config("pd", 1, plant, {"kp": 800.0, "kd": 80.0, "tau0": 0.1, "eps": 0.01})
    rows = [ex.run_joint(plant, 1, cfg, d, 5.0) for d in ex.DIRECTIONS]
    a, b = (r["steady_state_error_deg"] for r in rows)
    assert abs(a - b) > 0.1 * (a + b) / 2


def test_short_study_ordering():
    """Same budget for all: fuzzy error-only under the report's 0.5°, and a constant
    compensation that vanishes at rest (τ0·sgn(v_ref)) leaves a larger error than τ0·sgn(e)."""
    plant = JointPlant()
    setup = TuningSetup(budget=10, sobol=8)
    results = {
        "fuzzy-e": tune_joint("fuzzy-e", 0, plant, setup),
        "pd": tune_joint("pd", 0, plant, setup),
        "pd-vref": tune_joint("pd", 0, plant, setup, compensation="reference"),
    }
    assert all(r["evaluations"] == 10 for r in results.values())

    def steady(name, **changes):
        cfg = make_config(name.split("-vref")[0], 0, plant, results[name]["gains"])
        cfg = ControllerConfig(**{**cfg.__dict__, **changes})
        return np.mean([ex.run_joint(plant, 0, cfg, d, 5.0)["steady_state_error_deg"]
                        for d in ex.DIRECTIONS])

    assert steady("fuzzy-e") < 0.5
    assert steady("pd") < steady("pd-vref", compensation="reference")
