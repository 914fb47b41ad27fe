"""The tuner's feasibility rule: hunting, chattering or too stiff at rest is infeasible, for
all controllers alike."""

import math

import numpy as np
import pytest

from fuzzyarm.friction.controllers import CONTROLLERS
from fuzzyarm.friction.experiment import DIRECTIONS, run_joint, torque_ripple
from fuzzyarm.friction.tuning import (
    INFEASIBLE,
    MAX_RIPPLE,
    TuningSetup,
    cost,
    feasible,
    rest_stiffness,
    search_space,
    stiffness_limit,
    tune_joint,
    with_stiffness,
)
from fuzzyarm.plants.gains import servo_config
from fuzzyarm.plants.joint import JointPlant


def row(ripple=0.0, hunting=False, ss=0.01):
    return {"torque_ripple": ripple, "hunting": hunting, "steady_rms_deg": ss,
            "dynamic_error": 0.1, "max_error_deg": 0.1}


def test_torque_ripple_sees_fast_reversals_not_the_slow_motion_torque():
    t = np.arange(7501) / 500.0
    slow = 10.0 * np.sin(2 * np.pi * 0.2 * t)                # the motion's own torque
    buzz = slow + 4.0 * np.sign(np.sin(2 * np.pi * 7.0 * t)) * (t < 5)  # a 7-Hz relay
    assert torque_ripple(t, slow) < 0.1
    assert 3.5 < torque_ripple(t, buzz) < 5.5  # ≈ the relay's own rms, 4 N·m


def test_rule_is_the_same_hard_line_for_every_controller():
    peak = 45.0
    limit = MAX_RIPPLE * peak
    assert feasible([row(0.99 * limit)] * 2, peak)
    assert not feasible([row(1.01 * limit), row()], peak)
    assert not feasible([row(hunting=True), row()], peak)
    worst_feasible = cost([row(limit, ss=50.0)] * 2, peak)
    best_infeasible = cost([row(hunting=True, ss=0.0), row(ss=0.0)], peak)
    assert best_infeasible > INFEASIBLE > worst_feasible
    # a larger violation costs more, so the search can climb out of the infeasible region
    assert cost([row(3 * limit)] * 2, peak) > cost([row(2 * limit)] * 2, peak)


def test_relay_like_constant_compensation_is_infeasible_and_a_soft_one_is_not():
    """The previous optimum (τ0 = 37 % of peak, band 0.007°) chatters on SM²'s joint 1."""
    plant = JointPlant()
    relay = {"kp": 784.4, "kd": 38.1, "tau0": 16.5, "eps": 1.3e-4}
    soft = {"kp": 100.0, "kd": 30.0, "tau0": 5.0, "eps": 5e-3}
    for gains, ok in ((relay, False), (soft, True)):
        rows = [run_joint(plant, 0, servo_config("pd", 0, plant, gains), d, 5.0)
                for d in DIRECTIONS]
        assert feasible(rows, plant.peak_torque[0]) is ok


def test_rest_stiffness_of_a_pd_is_kp_plus_the_compensation_band_slope():
    plant = JointPlant()
    count = 2 * math.pi / plant.encoder_counts
    wide = servo_config("pd", 0, plant, {"kp": 100.0, "kd": 30.0, "tau0": 5.0, "eps": 5e-3})
    narrow = servo_config("pd", 0, plant, {"kp": 100.0, "kd": 30.0, "tau0": 5.0, "eps": 1e-5})
    assert rest_stiffness(wide, plant, 0) == pytest.approx(100.0 + 5.0 / 5e-3)
    assert rest_stiffness(narrow, plant, 0) == pytest.approx(100.0 + 5.0 / count)
    # the limit: a 1.5-Hz loop on the joint's inertia
    assert stiffness_limit(plant, 0) == pytest.approx(plant.joint_inertia(0) * (3 * math.pi) ** 2)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_stiffness_cap_applies_to_every_controller(name):
    """The same settings with every stiffness-setting gain (kp, τ0, k_scale) scaled up past
    the limit break the rule, whatever the scheme; the rest stiffness scales with them."""
    plant = JointPlant()
    peak = float(plant.peak_torque[0])
    limit = stiffness_limit(plant, 0)
    gains = {p: math.sqrt(lo * hi) for p, lo, hi in search_space(name, 0, plant)}
    calm = [row(), row()]  # runs that neither hunt nor chatter
    base = servo_config(name, 0, plant, gains)
    k = rest_stiffness(base, plant, 0)
    factor = max(2.0, 2.0 * limit / k)
    stiff = servo_config(name, 0, plant, {p: v * factor if p in ("kp", "tau0", "k_scale") else v
                                         for p, v in gains.items()})
    assert rest_stiffness(stiff, plant, 0) == pytest.approx(factor * k, rel=1e-3)  # PID: ki·dt
    assert not feasible(with_stiffness(calm, stiff, plant, 0), peak)
    assert feasible(with_stiffness(calm, base, plant, 0), peak) == (k <= limit)
    assert cost(with_stiffness(calm, stiff, plant, 0), peak) > INFEASIBLE


def test_tuned_setting_reports_feasibility():
    result = tune_joint("pd", 0, JointPlant(), TuningSetup(budget=6, sobol=4))
    assert result["evaluations"] == 6
    assert result["feasible"] == (result["cost"] < INFEASIBLE)


def test_worker_processes_give_the_in_process_gains_in_task_order():
    from fuzzyarm.friction.tuning import tune_all

    setup = TuningSetup(budget=3, sobol=2)
    names = ("pd", "fuzzy-e", "pid-vref")
    finished = []
    alone = tune_all(names, setup=setup, jobs=1)
    pooled = tune_all(names, setup=setup, jobs=2, progress=lambda n, j: finished.append((n, j)))
    assert pooled == alone
    assert list(pooled["controllers"]) == list(names)
    assert sorted(finished) == sorted((n, j) for n in names for j in range(3))


def test_a_worker_count_below_one_is_refused():
    import pytest

    from fuzzyarm.friction.tuning import tune_all
    from fuzzyarm.infra.errors import InputError

    with pytest.raises(InputError, match="jobs"):
        tune_all(("pd",), jobs=0)
