"""Oscillation detection by sign-change flags in a 10-entry ring (SPEC §4.6.2, §7 item 6)."""

import numpy as np
import pytest

from fuzzyarm.ik.oscillation import OscillationDetector
from fuzzyarm.infra.errors import InputError


def _run(detector, steps):
    return [detector.update(np.atleast_1d(np.asarray(s, dtype=float))) for s in steps]


def test_alternating_signs_trigger_at_the_fourth_flag():
    det = OscillationDetector(n=2)
    states, counts = [], []
    for k in range(8):
        sign = 1.0 if k % 2 == 0 else -1.0
        states.append(det.update(np.array([0.01 * sign, 0.002])))
        counts.append(det.n_flags)
    # the first step has no previous sign; flags 1, 2, 3, 4 follow at steps 2..5
    assert counts[:6] == [0, 1, 2, 3, 4, 5]
    assert states[:5] == [False, False, False, False, True]
    assert all(states[4:])


def test_eq_3_31_oscillation_without_sign_change_is_never_detected():
    det = OscillationDetector(n=1)
    assert not any(_run(det, [0.2, 0.4] * 50))
    assert det.n_flags == 0


def test_zero_steps_neither_flag_nor_forget_the_sign():
    det = OscillationDetector(n=1)
    _run(det, [0.1, 0.0, 0.0, 0.1, 0.0])
    assert det.n_flags == 0
    det.update(np.array([-0.1]))  # compared with the last non-zero sign (+)
    assert det.flag == 1


def test_flags_age_out_of_the_ring():
    det = OscillationDetector(n=1, length=10, threshold=4)
    _run(det, [1, -1, 1, -1, 1])
    assert det.oscillating
    _run(det, [1] * 6)  # the four flags are still in the last 10 entries
    assert det.n_flags == 4
    _run(det, [1])
    assert det.n_flags == 3 and not det.oscillating


def test_any_joint_changing_sign_sets_the_flag():
    det = OscillationDetector(n=3)
    _run(det, [[0.1, 0.1, 0.1], [0.1, -0.1, 0.1]])
    assert det.flag == 1 and det.n_flags == 1


def test_threshold_and_length_are_configurable_and_reset_clears():
    det = OscillationDetector(n=1, length=5, threshold=3)
    assert _run(det, [1, -1, 1, -1]) == [False, False, False, True]
    det.reset()
    assert det.n_flags == 0 and not det.oscillating


@pytest.mark.parametrize(("n", "length", "threshold"), [(0, 10, 4), (1, 10, 11), (1, 0, 1)])
def test_invalid_configurations_are_rejected(n, length, threshold):
    with pytest.raises(InputError):
        OscillationDetector(n=n, length=length, threshold=threshold)


def test_non_finite_or_misshapen_steps_are_rejected():
    det = OscillationDetector(n=2)
    with pytest.raises(InputError):
        det.update(np.array([np.nan, 0.0]))
    with pytest.raises(InputError):
        det.update(np.array([0.1]))


def test_round_off_sized_steps_count_as_zero():
    """A Jacobian column that should be zero gives ±1e-50 rad steps: not an oscillation."""
    det = OscillationDetector(n=2)
    noise = [[0.01, 1e-52], [0.01, -3e-51], [0.012, 2e-53], [0.011, -1e-50], [0.01, 4e-52]]
    assert not any(_run(det, noise)) and det.n_flags == 0
    strict = OscillationDetector(n=2, deadband=0.0)
    assert _run(strict, noise)[-1] and strict.n_flags == 4
