"""Jerk-limited setpoints: the bounds hold sample by sample, for any input, on either profile."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzyarm.infra.errors import InputError
from fuzzyarm.teleop import KinematicArm
from fuzzyarm.teleop.setpoints import (
    FirProfile,
    SmoothedArm,
    SmoothingLimits,
    make_profile,
    resolve_backend,
)

DT = 1e-3


def _derivatives(samples: np.ndarray, dt: float):
    v = np.diff(samples, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    return v, a, np.diff(a, axis=0) / dt


def _within(values: np.ndarray, bound: np.ndarray) -> bool:
    # discrete differences of floats: 3rd differences over 1e-9 s³ amplify rounding
    return bool(np.all(np.abs(values) <= bound * (1 + 1e-6) + 1e-6))


class RecordingArm(KinematicArm):
    """A kinematic arm that keeps every setpoint it receives."""

    def __init__(self, n: int) -> None:
        super().__init__(n)
        self.commands: list[np.ndarray] = []

    def command(self, q):
        super().command(q)
        self.commands.append(np.array(q, dtype=float))


@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.integers(1, 300), st.floats(-2, 2), st.floats(-2, 2)),
                min_size=1, max_size=5),
       st.floats(0.2, 3), st.floats(2, 80), st.floats(50, 5000))
def test_fir_profile_never_exceeds_its_limits(steps, V, A, J):
    limits = SmoothingLimits(V, (A, A / 2), J)
    profile = FirProfile(2, limits, DT)
    out = [profile.reset(np.zeros(2))]
    for length, r1, r2 in steps:  # a reference that jumps, holds, jumps
        out += [profile.step(np.array([r1, r2])) for _ in range(length)]
    v, a, j = _derivatives(np.array(out), DT)
    assert _within(v, np.array([V, V]))
    assert _within(a, np.array([A, A / 2]))
    assert _within(j, np.array([J, J]))


def test_fir_step_response_settles_without_overshoot():
    profile = make_profile(1, SmoothingLimits(1.0, 10.0, 200.0), DT, backend="fir")
    assert profile.n1 == 200 and profile.n2 == 100  # T1 = 2V/A, T2 = 2A/J
    profile.reset(np.zeros(1))
    out = np.array([profile.step(np.array([0.5]))[0] for _ in range(2000)])
    assert out.max() <= 0.5 and np.all(np.diff(out) >= -1e-15)  # monotone, no overshoot
    assert out[-1] == pytest.approx(0.5, abs=1e-12)
    # a cruise of 0.5 s at V plus the averages' lengths (0.3 s): settled by 0.8 s
    assert np.flatnonzero(np.abs(out - 0.5) > 1e-9)[-1] < 800


def test_limits_are_validated_per_joint():
    with pytest.raises(InputError, match="jerk limit must be > 0"):
        SmoothingLimits(jerk=0.0)
    with pytest.raises(InputError, match="velocity needs 1 or 3 values"):
        SmoothingLimits(velocity=(1.0, 2.0)).arrays(3)
    with pytest.raises(InputError, match="valid: auto, fir, ruckig"):
        resolve_backend("spline")


@pytest.mark.parametrize("backend", ["fir", "ruckig"])
def test_smoothed_arm_follows_the_loop_within_limits(backend):
    if backend == "ruckig":
        pytest.importorskip("ruckig")
    limits = SmoothingLimits(1.0, 40.0, 1600.0)
    inner = RecordingArm(2)
    arm = SmoothedArm(inner, limits, rate=1000.0, backend=backend)
    assert arm.backend == backend
    q0 = np.array([0.1, -0.2])
    np.testing.assert_array_equal(arm.reset(q0, 0.025), q0)
    inner.commands.clear()
    period, q = 0.025, q0.copy()
    for k in range(120):  # a staircase: 0.02 rad per cycle for 40 cycles, then rest
        if k < 40:
            q = q + np.array([0.02, -0.01])
        arm.command(q)
        measured = arm.advance(period)
    assert len(inner.commands) == 120 * 25  # one inner setpoint per ms
    v, a, j = _derivatives(np.vstack([q0, *inner.commands]), 1e-3)
    assert _within(v, np.ones(2)) and _within(a, 40 * np.ones(2))
    assert _within(j, 1600 * np.ones(2))
    np.testing.assert_allclose(measured, q, atol=1e-9)  # 2 s of rest: at the last setpoint


def test_smoothed_arm_tolerates_uneven_advances():
    arm = SmoothedArm(KinematicArm(1), rate=1000.0, backend="fir")
    arm.reset(np.zeros(1), 0.025)
    arm.command(np.array([0.01]))
    for dt in (0.0004, 0.0131, 0.0, 0.0115, 0.2):  # an overrun's catch-up, a final bit
        q = arm.advance(dt)
    assert arm.time == pytest.approx(0.225)
    assert q[0] == pytest.approx(0.01, abs=1e-12)


def test_auto_backend_is_ruckig_exactly_when_installed():
    from fuzzyarm.infra.optional import available

    assert resolve_backend("auto") == ("ruckig" if available("ruckig") else "fir")
