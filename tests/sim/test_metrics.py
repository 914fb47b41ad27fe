"""Tracking metrics on synthetic runs with known answers."""

import numpy as np
import pytest

from fuzzyarm.sim.metrics import (
    oscillation_flag,
    path_deviation_and_lag,
    settling_time,
    tracking_metrics,
)

T = np.arange(281) / 40.0  # 40 Hz, 7 s


def straight_reference():
    s = np.clip(T / 5.0, 0, 1)
    return np.column_stack([10 * s, np.zeros_like(s)])


def test_error_integral_and_final_error():
    x_ref = straight_reference()
    x = x_ref - [0.0, 0.5]  # constant 0.5-in offset
    m = tracking_metrics(T, x_ref, x, (0, 1), 5.0)
    assert m["max_error"] == pytest.approx(0.5) and m["final_error"] == pytest.approx(0.5)
    assert m["integral_error"] == pytest.approx(0.5 * 7.0)
    assert m["settling_time"] is None
    assert m["max_path_deviation"] == pytest.approx(0.5)


def test_settling_time_after_t_set():
    err = np.where(T < 5.6, 1.0, 0.0)
    assert settling_time(T, err, 5.0, 0.01) == pytest.approx(0.6)
    assert settling_time(T, np.zeros_like(T), 5.0, 0.01) == 0.0
    err[-1] = 1.0
    assert settling_time(T, err, 5.0, 0.01) is None


def test_pure_time_lag_has_no_path_deviation():
    x_ref = straight_reference()
    lagged = np.vstack([np.repeat(x_ref[:1], 8, axis=0), x_ref[:-8]])  # 0.2 s behind
    dev, lag = path_deviation_and_lag(T, x_ref, lagged, (0, 1), 5.0)
    assert dev.max() < 1e-12
    moving = (T > 0.25) & (T < 5.0)
    np.testing.assert_allclose(lag[moving], 0.2, atol=1e-9)
    m = tracking_metrics(T, x_ref, lagged, (0, 1), 5.0)
    assert m["max_error"] == pytest.approx(0.4) and m["max_time_lag"] == pytest.approx(0.2)


def test_oscillation_classes():
    x_ref = straight_reference()
    zig = x_ref.copy()
    zig[:, 1] += 0.05 * (-1.0) ** np.arange(len(T))  # alternates every cycle
    assert oscillation_flag(T, x_ref, zig, (0, 1), 5.0, 1e-4)[0] == "*"
    one = x_ref.copy()
    one[100, 1] += 0.05  # a single blip during the motion
    assert oscillation_flag(T, x_ref, one, (0, 1), 5.0, 1e-4)[0] == "+"
    late = x_ref.copy()
    late[250, 1] += 0.05  # only while servoing to the target
    assert oscillation_flag(T, x_ref, late, (0, 1), 5.0, 1e-4)[0] == "-"
    assert oscillation_flag(T, x_ref, x_ref, (0, 1), 5.0, 1e-4) == ("", 0)


def test_solver_flag_count_needs_a_tip_reversal():
    x_ref = straight_reference()
    flags = np.full(280, 4.0)
    assert oscillation_flag(T, x_ref, x_ref, (0, 1), 5.0, 1e-4, flags)[0] == ""
    back = x_ref.copy()
    back[101:, 0] -= 0.3  # the tip steps back once
    assert oscillation_flag(T, x_ref, back, (0, 1), 5.0, 1e-4, flags)[0] == "*"


def test_orientation_rows_are_reported_separately():
    x_ref = np.column_stack([straight_reference(), np.full(len(T), 1.0)])
    x = x_ref.copy()
    x[:, 2] -= 0.01
    m = tracking_metrics(T, x_ref, x, (0, 1), 5.0)
    assert m["max_error"] == 0.0 and m["max_orientation_error"] == pytest.approx(0.01)
