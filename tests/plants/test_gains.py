"""The shipped servo gains, read without the tuner or the friction study."""

import subprocess
import sys

import numpy as np

from fuzzyarm.friction.experiment import peak_speeds
from fuzzyarm.plants.gains import JOINTS, PEAK_SPEEDS, load_tuned, tuned_configs


def test_the_servos_velocity_normalisation_is_the_standard_experiments_peak_speed():
    np.testing.assert_allclose(PEAK_SPEEDS, peak_speeds(5.0)[: len(JOINTS)], rtol=1e-12)


def test_tuned_configs_carry_the_stored_gains_and_the_nominal_context():
    stored = load_tuned()["controllers"]["fuzzy-e"]
    configs = tuned_configs("fuzzy-e")
    assert [c.gains for c in configs] == [entry["gains"] for entry in stored]
    assert [c.v_max for c in configs] == list(PEAK_SPEEDS)
    assert [c.k_fuzzy for c in configs] == [45.0, 28.0, 28.0]


def test_the_gains_load_without_the_tuner_or_the_study():
    code = ("import sys; from fuzzyarm.plants.gains import tuned_configs; tuned_configs('pd'); "
            "import fuzzyarm.plants.arms; "
            "bad = [m for m in sys.modules if m.startswith(('fuzzyarm.friction.tuning', "
            "'fuzzyarm.friction.experiment', 'fuzzyarm.experiments'))]; "
            "print(bad); sys.exit(1 if bad else 0)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
