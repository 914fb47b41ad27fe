"""Clocks of the teleoperation loop: wall-clock real time, or simulated time as fast as possible.

A clock gives the session time ``now()`` [s since ``start()``], blocks in ``wait_until(t)``
until the session time reaches ``t``, measures compute time with ``perf()`` [s, any origin]
and is told ``stop()`` at the end. Tests substitute their own clock with the same methods.
"""

from __future__ import annotations

import os
import time
from typing import Protocol

from fuzzyarm.infra.errors import InputError


class Clock(Protocol):
    realtime: bool

    def start(self) -> None:
        """Session time 0 is now."""

    def now(self) -> float:
        """Session time [s]."""

    def wait_until(self, t: float) -> float:
        """Block until the session time is at least ``t`` [s]; returns the session time."""

    def perf(self) -> float:
        """A high-resolution counter [s] for measuring compute time."""

    def stop(self) -> None:
        """The session is over (undo what ``start`` changed)."""


class WallClock:
    """Real time: ``time.perf_counter``; ``wait_until`` sleeps, then spins the last ``spin``
    seconds. A sleeping thread wakes 0.05–2 ms late (measured on a 2-core VM: up to 2.2 ms
    with 0.5 ms of spin, 35 µs when spinning throughout), so loops with a period below
    ``spin`` (default 2 ms: 500 Hz and faster) keep one core busy and never sleep."""

    realtime = True

    def __init__(self, spin: float = 2e-3, priority: int | None = None) -> None:
        if priority is not None and not (isinstance(priority, int) and 1 <= priority <= 99):
            raise InputError(f"real-time priority must be 1 … 99, got {priority!r}")
        self.spin, self.priority = float(spin), priority
        self._t0 = time.perf_counter()
        self._previous = None

    def start(self) -> None:
        """Session time 0 is now; with ``priority`` the calling thread runs under SCHED_FIFO
        at that priority (Linux; root or CAP_SYS_NICE) until :meth:`stop`."""
        if self.priority is not None:
            try:
                self._previous = (os.sched_getscheduler(0), os.sched_getparam(0))
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.priority))
            except (AttributeError, PermissionError, OSError) as exc:
                raise InputError(f"real-time priority {self.priority}: not allowed here "
                                 f"({getattr(exc, 'strerror', None) or exc}); run as root, "
                                 f"grant CAP_SYS_NICE, or leave it out") from None
        self._t0 = time.perf_counter()

    def stop(self) -> None:
        if self._previous is not None:
            os.sched_setscheduler(0, *self._previous)
            self._previous = None

    def now(self) -> float:
        return time.perf_counter() - self._t0

    def wait_until(self, t: float) -> float:
        target = self._t0 + t
        remaining = target - time.perf_counter()
        if remaining > self.spin:
            time.sleep(remaining - self.spin)
        while (now := time.perf_counter()) < target:
            pass
        return now - self._t0

    perf = staticmethod(time.perf_counter)


class SimulatedClock:
    """Simulated time (``--no-realtime``): ``wait_until`` jumps to the deadline at once, so a
    session runs as fast as the computer allows and its results do not depend on load."""

    realtime = False

    def __init__(self) -> None:
        self._t = 0.0

    def start(self) -> None:
        self._t = 0.0

    def now(self) -> float:
        return self._t

    def wait_until(self, t: float) -> float:
        self._t = max(self._t, float(t))
        return self._t

    def stop(self) -> None:
        pass

    perf = staticmethod(time.perf_counter)
