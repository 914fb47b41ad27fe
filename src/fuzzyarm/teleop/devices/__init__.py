"""Operator devices: 3Dconnexion SpaceMouse (USB HID) and gamepads (Linux evdev).

Each decodes its raw input from an injectable transport into a :class:`DeviceState` (six
deflections in [−1, 1] and the buttons held); the hardware transports import hidapi and
python-evdev lazily (``pip install 'fuzzyarm[devices]'``), and a missing device, library
or permission is an :class:`~fuzzyarm.infra.errors.InputError` that says what to do.
"""

from fuzzyarm.teleop.devices.base import AXES, DeviceState, RecordedTransport, deadband
from fuzzyarm.teleop.devices.gamepad import DEFAULT_MAPPING, Gamepad, GamepadMapping, open_gamepad
from fuzzyarm.teleop.devices.spacemouse import MODELS, SpaceMouse, open_spacemouse

DEVICES = ("spacemouse", "gamepad")


def open_device(kind: str, path: str | None = None):
    """The first ``kind`` device found (or the one at ``path``)."""
    from fuzzyarm.infra.errors import InputError

    if kind == "spacemouse":
        return open_spacemouse(path)
    if kind == "gamepad":
        return open_gamepad(path)
    raise InputError(f"device {kind!r}; valid: {', '.join(DEVICES)}")


__all__ = ["AXES", "DEFAULT_MAPPING", "DEVICES", "MODELS", "DeviceState", "Gamepad",
           "GamepadMapping", "RecordedTransport", "SpaceMouse", "deadband", "open_device",
           "open_gamepad", "open_spacemouse"]
