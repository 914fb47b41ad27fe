"""Gamepads through Linux evdev: sticks, triggers, D-pad and buttons → six deflections.

Events are (type, code, value) triples with the codes of ``linux/input-event-codes.h``, as the
kernel's gamepad drivers report them by the layout of the kernel's
``Documentation/input/gamepad.rst``: left stick ``ABS_X``/``ABS_Y``, right stick
``ABS_RX``/``ABS_RY`` (y grows downwards), analog triggers ``ABS_Z`` (left) and ``ABS_RZ``
(right), the D-pad ``ABS_HAT0X``/``ABS_HAT0Y`` (−1, 0, 1), buttons ``BTN_SOUTH`` (A) … An
axis is normalised from its range (``absinfo``: min, max) — centred axes to [−1, 1], the
triggers (rest at their minimum) to [0, 1].

:data:`DEFAULT_MAPPING` (the device frame of :mod:`~fuzzyarm.teleop.devices.base`; the
operator maps it to the robot):

====================  ==================================  ============================
deflection            control                             sign
====================  ==================================  ============================
x (right)             left stick, horizontal              right = +
y (away)              left stick, vertical                forward = +
z (up)                right stick, vertical               forward = +
rx (roll)             right stick, horizontal             right = +
ry (pitch)            right trigger − left trigger        right trigger = +
rz (yaw)              D-pad, horizontal                   left = +
deadman / clutch      left / right shoulder (``lb``/``rb``)
====================  ==================================  ============================

Events apply as they arrive (the kernel groups them into frames ended by ``SYN_REPORT``; a
frame's events are independent axis values, so applying them one by one ends in the same
state).
"""

from __future__ import annotations

import glob
import os
from dataclasses import dataclass, field

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import require
from fuzzyarm.teleop.devices.base import Device, udev_hint

EV_SYN, EV_KEY, EV_ABS = 0x00, 0x01, 0x03
ABS_X, ABS_Y, ABS_Z, ABS_RX, ABS_RY, ABS_RZ = 0x00, 0x01, 0x02, 0x03, 0x04, 0x05
ABS_HAT0X, ABS_HAT0Y = 0x10, 0x11
BUTTONS = {0x130: "a", 0x131: "b", 0x133: "north", 0x134: "west", 0x136: "lb", 0x137: "rb",
           0x138: "lt", 0x139: "rt", 0x13A: "select", 0x13B: "start", 0x13C: "mode",
           0x13D: "thumbl", 0x13E: "thumbr"}
"""evdev key codes of a gamepad (BTN_SOUTH, BTN_EAST, …, BTN_THUMBR) → button names."""
DEFAULT_RANGES = {ABS_X: (-32768, 32767), ABS_Y: (-32768, 32767), ABS_RX: (-32768, 32767),
                  ABS_RY: (-32768, 32767), ABS_Z: (0, 255), ABS_RZ: (0, 255),
                  ABS_HAT0X: (-1, 1), ABS_HAT0Y: (-1, 1)}
"""Axis ranges of an Xbox-360-type pad (the kernel's xpad driver), used when the transport
tells none."""
ONE_SIDED = frozenset({ABS_Z, ABS_RZ})
"""Axes that rest at their minimum (the analog triggers)."""


@dataclass(frozen=True)
class GamepadMapping:
    """Which controls make each deflection: ``axes`` six tuples of (code, sign) terms, summed
    and clipped to [−1, 1], in the order x, y, z, rx, ry, rz; ``buttons`` code → name."""

    axes: tuple = (((ABS_X, 1.0),), ((ABS_Y, -1.0),), ((ABS_RY, -1.0),), ((ABS_RX, 1.0),),
                   ((ABS_RZ, 1.0), (ABS_Z, -1.0)), ((ABS_HAT0X, -1.0),))
    buttons: dict = field(default_factory=lambda: dict(BUTTONS))

    def __post_init__(self) -> None:
        if len(self.axes) != 6 or not all(
                all(len(term) == 2 for term in terms) for terms in self.axes):
            raise InputError("gamepad mapping: six axes, each a tuple of (code, sign) terms")


DEFAULT_MAPPING = GamepadMapping()


class Gamepad(Device):
    """Decodes evdev events (see the module docstring) from ``transport``, whose ``read()``
    returns an event ``(type, code, value)`` or None; ``ranges`` {code: (min, max)} (default:
    the transport's ``ranges`` if it has them, else :data:`DEFAULT_RANGES`)."""

    name = "gamepad"

    def __init__(self, transport, mapping: GamepadMapping = DEFAULT_MAPPING,
                 ranges: dict | None = None) -> None:
        super().__init__(transport)
        self.mapping = mapping
        self.ranges = dict(DEFAULT_RANGES)
        self.ranges.update(getattr(transport, "ranges", None) or {})
        self.ranges.update(ranges or {})
        self.period = 0.05  # sticks held still send nothing: no staleness from silence

    def _reset(self) -> None:
        super()._reset()
        self._values: dict[int, float] = {}  # normalised control values
        self._held: set[str] = set()

    def _normalise(self, code: int, value: int) -> float:
        lo, hi = self.ranges.get(code, (-1, 1))
        if hi <= lo:
            return 0.0
        if code in ONE_SIDED:
            return float(np.clip((value - lo) / (hi - lo), 0.0, 1.0))
        return float(np.clip(2.0 * (value - lo) / (hi - lo) - 1.0, -1.0, 1.0))

    def _decode(self, raw) -> bool | None:
        try:
            kind, code, value = (int(v) for v in raw)
        except (TypeError, ValueError):
            return False
        if kind == EV_ABS:
            self._values[code] = self._normalise(code, value)
            self._axes = np.array([
                np.clip(sum(sign * self._values.get(c, 0.0) for c, sign in terms), -1.0, 1.0)
                for terms in self.mapping.axes])
            return True
        if kind == EV_KEY:
            name = self.mapping.buttons.get(code)
            if name is None:
                return None
            if value:  # 1 pressed, 2 auto-repeat
                self._held.add(name)
            else:
                self._held.discard(name)
            self._buttons = frozenset(self._held)
            return True
        return None  # EV_SYN, EV_MSC …: no input


class EvdevTransport:
    """A gamepad's /dev/input/event* node through python-evdev
    (``pip install 'fuzzyarm[devices]'``), read without blocking."""

    def __init__(self, device) -> None:
        self._device = device
        abs_caps = device.capabilities().get(EV_ABS, [])
        self.ranges = {code: (info.min, info.max) for code, info in abs_caps}

    @classmethod
    def open(cls, path: str | None = None) -> EvdevTransport:
        """The first gamepad (a device with ``BTN_SOUTH`` and ``ABS_X``), or ``path``; a
        clear :class:`InputError` when there is none or it may not be read."""
        evdev = require("evdev", "devices", "--input gamepad")
        rule = 'KERNEL=="event*", SUBSYSTEM=="input", ENV{ID_INPUT_JOYSTICK}=="1"'
        paths = [path] if path else sorted(glob.glob("/dev/input/event*"))
        denied = []
        for node in paths:
            try:
                device = evdev.InputDevice(node)
            except PermissionError:
                denied.append(node)
                continue
            except OSError as exc:
                if path:
                    raise InputError(f"gamepad {path}: cannot open ({exc.strerror})") from None
                continue
            caps = device.capabilities()
            if 0x130 in caps.get(EV_KEY, []) and any(c == ABS_X for c, _ in
                                                     caps.get(EV_ABS, [])):
                return cls(device)
            device.close()
            if path:
                raise InputError(f"{path} is not a gamepad (no BTN_SOUTH and ABS_X)")
        if denied:
            raise InputError(f"no readable gamepad: permission denied on {', '.join(denied)}; "
                             f"{udev_hint('gamepad', rule)} (or join the 'input' group)")
        where = path or "/dev/input"
        raise InputError(f"no gamepad found in {where}: plug one in (`ls /dev/input/by-id`)"
                         + ("" if os.path.isdir("/dev/input") else "; this machine has no "
                            "/dev/input"))

    def read(self):
        event = self._device.read_one()
        return None if event is None else (event.type, event.code, event.value)

    def close(self) -> None:
        self._device.close()


def open_gamepad(path: str | None = None, mapping: GamepadMapping = DEFAULT_MAPPING) -> Gamepad:
    """A :class:`Gamepad` on the first gamepad found (or the evdev node ``path``)."""
    return Gamepad(EvdevTransport.open(path), mapping)
