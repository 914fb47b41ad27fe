"""The default physics step is converged: halving it moves no study metric beyond tolerance.

Each joint's closed loop is sensitive to tiny perturbations (an encoder count flips one
cycle earlier, a stick ends one step later), so a single run's errors scatter by a few per
cent between encoder-noise seeds and between any two step sizes alike, with no trend in the
step. The test therefore compares the mean over ``SEEDS`` noise seeds (paired: the same
noise at both steps) and allows the systematic change max(2 %, one encoder count; one count
× 15 s for the dynamic error) plus three standard errors of the paired differences.
"""

import numpy as np
import pytest

from fuzzyarm.friction.controllers import CONTROLLERS
from fuzzyarm.friction.experiment import DIRECTIONS, T_END, run_joint
from fuzzyarm.plants.gains import tuned_configs
from fuzzyarm.plants.joint import JointPlant

SEEDS = 8
METRICS = ("steady_state_error_deg", "dynamic_error", "max_error_deg")


def _metrics(rate: float, config, joint: int, direction: str) -> np.ndarray:
    rows = [run_joint(JointPlant(physics_rate=rate, noise_seed=s), joint, config, direction, 5.0)
            for s in range(SEEDS)]
    return np.array([[r[m] for m in METRICS] for r in rows])


@pytest.mark.parametrize("name", CONTROLLERS)
def test_halving_the_physics_step_changes_no_metric(name):
    default = JointPlant()
    count = np.degrees(2 * np.pi / default.encoder_counts)
    floor = np.array([count, count * T_END, count])
    for joint, config in enumerate(tuned_configs(name)):
        for direction in DIRECTIONS:
            coarse = _metrics(default.physics_rate, config, joint, direction)
            fine = _metrics(2 * default.physics_rate, config, joint, direction)
            change = coarse - fine
            systematic = np.abs(change.mean(axis=0))
            allowed = (np.maximum(0.02 * np.abs(fine.mean(axis=0)), floor)
                       + 3 * change.std(axis=0, ddof=1) / np.sqrt(SEEDS))
            assert np.all(systematic <= allowed), (
                f"{name} joint {joint + 1} {direction}: "
                + ", ".join(f"{m} {c:.5f} > {a:.5f}" for m, c, a
                            in zip(METRICS, systematic, allowed, strict=True) if c > a))
