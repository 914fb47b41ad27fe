"""Oscillation detection for the FIKM (SPEC §4.6.2): a ring buffer of sign-change flags.

Each cycle the signs of the commanded joint steps dθ_j are compared with the previous ones.
If any joint changed sign a flag 1 is pushed into a ring of ``length`` entries (default 10),
otherwise a 0. An oscillation is detected while at least ``threshold`` (default 4) flags are
set. A zero dθ_j neither sets a flag nor updates the stored sign of joint j, and the buffer
starts empty, so an oscillation without sign changes (EQ 3-31: +0.2, +0.4, +0.2, …) is never
detected. "Zero" is relative to the step: a joint with |dθ_j| ≤ ``deadband``·max_k |dθ_k|
(default 1e-9) counts as zero. Round-off in a Jacobian column that should be zero (e.g. a
tool-roll joint's position rows, ~1e-15 in against ~80 in) gives random ±1e-50 rad steps whose
sign flips would otherwise read as oscillation; the relative band ignores them at any step size,
while a genuine oscillation is detected however small the whole step is (an absolute band in
radians would blind the detector once the steps shrink below it near convergence).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from fuzzyarm.infra.errors import InputError

DEADBAND = 1e-9
"""Joint steps with |dθ_j| ≤ DEADBAND·max_k |dθ_k| count as zero for the sign comparison."""


@njit(cache=True)
def push_sign_flag(dq, signs, ring, pos, deadband):
    """Update ``signs`` (n,) and ``ring`` (L,) int64 with the step ``dq`` (n,) [rad].

    ``pos`` is the ring write index, ``deadband`` the zero band as a fraction of max_k |dθ_k|
    (0: only exact zeros); returns ``(flag, next_pos, n_flags)``.
    """
    band = 0.0
    for j in range(dq.shape[0]):
        band = max(band, abs(dq[j]))
    band *= deadband
    flag = 0
    for j in range(dq.shape[0]):
        s = 1.0 if dq[j] > band else (-1.0 if dq[j] < -band else 0.0)
        if s != 0.0:
            if signs[j] != 0.0 and s != signs[j]:
                flag = 1
            signs[j] = s
    ring[pos] = flag
    nxt = pos + 1
    if nxt >= ring.shape[0]:
        nxt = 0
    count = 0
    for k in range(ring.shape[0]):
        count += ring[k]
    return flag, nxt, count


class OscillationDetector:
    """Stateful detector: ``update(dq)`` pushes one cycle's flag and returns ``oscillating``."""

    def __init__(self, n: int, length: int = 10, threshold: int = 4, deadband: float = DEADBAND):
        if n < 1 or length < 1 or not 1 <= threshold <= length or not deadband >= 0:
            raise InputError(
                f"oscillation detector: need n >= 1, length >= 1, 1 <= threshold <= length and "
                f"deadband >= 0, got n={n}, length={length}, threshold={threshold}, "
                f"deadband={deadband}"
            )
        self.n, self.length, self.threshold = int(n), int(length), int(threshold)
        self.deadband = float(deadband)
        self.reset()

    def reset(self) -> None:
        """Empty the ring and forget the stored signs."""
        self.signs = np.zeros(self.n)
        self.ring = np.zeros(self.length, dtype=np.int64)
        self.pos = 0
        self.n_flags = 0
        self.flag = 0

    @property
    def oscillating(self) -> bool:
        """True while at least ``threshold`` of the last ``length`` flags are set."""
        return self.n_flags >= self.threshold

    def update(self, dq) -> bool:
        """Push the flag of joint step ``dq`` (n,) [rad]; return whether oscillating now."""
        dq = np.ascontiguousarray(dq, dtype=float)
        if dq.shape != (self.n,) or not np.all(np.isfinite(dq)):
            raise InputError(f"oscillation detector: dq must be {self.n} finite values")
        self.flag, self.pos, self.n_flags = push_sign_flag(dq, self.signs, self.ring, self.pos,
                                                           self.deadband)
        return self.oscillating
