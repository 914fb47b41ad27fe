"""What every operator device shares: its state, its transport, and how it fails.

A device decodes raw input from a *transport* into a :class:`DeviceState`: six deflections
in [−1, 1] in the device's own right-handed frame (x right, y away from the operator, z up;
rx, ry, rz the turns about those axes, right-hand rule) and the names of the buttons held.
The transport is injectable: real hardware (hidraw through hidapi, evdev), or a
:class:`RecordedTransport` that plays back a recorded sequence on the session clock, which is
how the tests drive the decoders.

``poll(now)`` drains whatever the transport has (never blocks) and returns the state at
session time ``now`` [s]; it is called once per loop cycle. A transport that stops (the
device unplugged) makes the state ``connected=False``: the operator then holds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from fuzzyarm.infra.errors import InputError

AXES = ("x", "y", "z", "rx", "ry", "rz")
"""Names of the six deflections (device frame; translations then turns)."""


@dataclass(frozen=True, eq=False)
class DeviceState:
    """A device at one instant: ``axes`` (6,) deflections in [−1, 1] (``AXES``), ``buttons``
    held, ``t`` [s] session time of the newest input that changed it, ``seq`` counts the
    inputs decoded, ``connected`` False once the transport has failed, ``rejected`` the
    reports that could not be decoded (wrong length, unknown layout)."""

    axes: np.ndarray = field(default_factory=lambda: np.zeros(6))
    buttons: frozenset = frozenset()
    t: float = -math.inf
    seq: int = 0
    connected: bool = True
    rejected: int = 0


class Transport(Protocol):
    def read(self):
        """The next pending raw input (a report's bytes, or an event tuple), or None when
        nothing is pending. Never blocks. OSError when the device has gone."""

    def close(self) -> None:
        """Release the device."""


class RecordedTransport:
    """Plays ``items`` [(t [s], raw input), …] back: an item is pending once the bound
    clock's time reaches its t (none before). ``start(clock)`` binds the clock (the device's
    start does);
    ``fail_at`` [s]: from then on ``read`` raises OSError (the device unplugged)."""

    def __init__(self, items: Sequence[tuple[float, object]], fail_at: float | None = None):
        self.items = sorted(items, key=lambda item: item[0])
        self.fail_at = fail_at
        self._next = 0
        self._clock = None
        self.closed = False

    def start(self, clock) -> None:
        self._clock, self._next = clock, 0

    def read(self):
        if self._clock is None:  # before the session starts nothing has happened yet
            return None
        now = self._clock.now()
        if self.fail_at is not None and now >= self.fail_at:
            raise OSError(19, "No such device")
        if self._next < len(self.items) and self.items[self._next][0] <= now:
            self._next += 1
            return self.items[self._next - 1][1]
        return None

    def close(self) -> None:
        self.closed = True


def udev_hint(kind: str, match: str) -> str:
    """The fix for a device the user may not open: a udev rule (``match``: its keys)."""
    return (f"give your user access with a udev rule, e.g. `echo '{match}, MODE=\"0660\", "
            f"TAG+=\"uaccess\"' | sudo tee /etc/udev/rules.d/70-fuzzyarm-{kind}.rules && sudo "
            f"udevadm control --reload-rules && sudo udevadm trigger`, then replug the device")


def deadband(values: np.ndarray, width: float) -> np.ndarray:
    """Deflections with a dead band: 0 within ±``width``, then rescaled so the output still
    runs continuously from 0 to ±1 (no step at the band's edge)."""
    if not 0.0 <= width < 1.0:
        raise InputError(f"dead band must be in [0, 1), got {width!r}")
    magnitude = np.clip((np.abs(values) - width) / (1.0 - width), 0.0, 1.0)
    return np.sign(values) * magnitude


class Device:
    """Common polling of a decoder over a transport (subclasses implement ``_decode``)."""

    name = "device"

    def __init__(self, transport) -> None:
        self.transport = transport
        self.period = 0.05
        """Nominal input period [s] (the loop's watchdog timeout is three of them)."""
        self._reset()

    def _reset(self) -> None:
        self._axes = np.zeros(6)
        self._buttons: frozenset = frozenset()
        self._t, self._seq, self._rejected = -math.inf, 0, 0
        self._connected = True

    def start(self, clock) -> None:
        """The session starts: at rest, nothing held (what a warm-up read is forgotten)."""
        self._reset()
        start = getattr(self.transport, "start", None)
        if start is not None:
            start(clock)

    def _decode(self, raw) -> bool | None:
        """Apply one raw input to ``_axes``/``_buttons``: True if it was input, None if it
        carries none (e.g. a battery report), False if it is not understood."""
        raise NotImplementedError

    def poll(self, now: float) -> DeviceState:
        """Drain the transport (see the module docstring); the state at ``now`` [s]."""
        while self._connected:
            try:
                raw = self.transport.read()
            except OSError:
                self._connected = False
                self._axes = np.zeros(6)
                self._buttons = frozenset()
                break
            if raw is None:
                break
            decoded = self._decode(raw)
            if decoded:
                self._t, self._seq = now, self._seq + 1
            elif decoded is not None:
                self._rejected += 1
        return DeviceState(self._axes.copy(), self._buttons, self._t, self._seq,
                           self._connected, self._rejected)

    def close(self) -> None:
        self.transport.close()
