"""3Dconnexion SpaceMouse over USB HID (hidraw through hidapi): six axes and the buttons.

The report format (written from the USB HID usage tables and the layout that the open-source
drivers spacenavd and libndofdev read, as seen in USB captures of a SpaceNavigator):

- report 1, 7 bytes: ``01`` then X, Y, Z translation, each a little-endian signed 16-bit
  count (about ±350 at full deflection);
- report 2, 7 bytes: ``02`` then the rotations RX, RY, RZ, same encoding;
- newer devices (SpaceMouse Wireless, Compact, Pro Wireless, Enterprise, the universal
  receiver) send all six in report 1, 13 bytes: ``01`` X Y Z RX RY RZ;
- report 3: ``03`` then a little-endian bit mask of the buttons held (bit 0 = ``b1``, the
  left button of a two-button device, bit 1 = ``b2``, …);
- other reports (4: LEDs, 0x17: battery) carry no input and are ignored.

The device reports in its own frame (X right, Y towards the operator, Z down); the decoder
turns that into the frame of :mod:`~fuzzyarm.teleop.devices.base` (y away from the operator,
z up) by a half turn about X: (x, −y, −z, rx, −ry, −rz). Which report layout a device uses is
told by the report's length, so the decoder needs no model table; :data:`MODELS` is only for
finding a device.
"""

from __future__ import annotations

import os

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import require
from fuzzyarm.teleop.devices.base import Device, udev_hint

MODELS = {
    (0x046D, 0xC603): "SpaceMouse Plus XT", (0x046D, 0xC605): "CadMan",
    (0x046D, 0xC606): "SpaceMouse Classic", (0x046D, 0xC621): "SpaceBall 5000",
    (0x046D, 0xC623): "SpaceTraveler", (0x046D, 0xC625): "SpacePilot",
    (0x046D, 0xC626): "SpaceNavigator", (0x046D, 0xC627): "SpaceExplorer",
    (0x046D, 0xC628): "SpaceNavigator for Notebooks", (0x046D, 0xC629): "SpacePilot Pro",
    (0x046D, 0xC62B): "SpaceMouse Pro", (0x256F, 0xC62E): "SpaceMouse Wireless (cable)",
    (0x256F, 0xC62F): "SpaceMouse Wireless (receiver)",
    (0x256F, 0xC631): "SpaceMouse Pro Wireless (cable)",
    (0x256F, 0xC632): "SpaceMouse Pro Wireless (receiver)",
    (0x256F, 0xC633): "SpaceMouse Enterprise", (0x256F, 0xC635): "SpaceMouse Compact",
    (0x256F, 0xC652): "3Dconnexion Universal Receiver",
}
"""USB (vendor, product) ids of 3Dconnexion devices → model name."""
FULL_SCALE = 350.0
"""Counts at full deflection (the SpaceNavigator's range; larger counts are clipped)."""
_FLIP = np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])  # device frame → ours (half turn about X)


class SpaceMouse(Device):
    """Decodes SpaceMouse HID reports (see the module docstring) from ``transport``, whose
    ``read()`` returns one report's bytes (report id first) or None. ``full_scale``: counts
    at full deflection."""

    name = "spacemouse"

    def __init__(self, transport, full_scale: float = FULL_SCALE) -> None:
        super().__init__(transport)
        if not full_scale > 0:
            raise InputError(f"spacemouse: full scale must be > 0 counts, got {full_scale!r}")
        self.full_scale = float(full_scale)
        self.period = 0.016  # about 60 reports/s while deflected

    def _reset(self) -> None:
        super()._reset()
        self._raw = np.zeros(6)  # counts, device frame

    def _decode(self, raw) -> bool | None:
        report = bytes(raw)
        if not report:
            return False
        kind = report[0]
        if kind in (1, 2):
            if kind == 1 and len(report) >= 13:
                self._raw[:] = np.frombuffer(report[1:13], dtype="<i2")
            elif len(report) >= 7:
                start = 0 if kind == 1 else 3
                self._raw[start:start + 3] = np.frombuffer(report[1:7], dtype="<i2")
            else:
                return False
            self._axes = np.clip(_FLIP * self._raw / self.full_scale, -1.0, 1.0)
            return True
        if kind == 3:
            if len(report) < 2:
                return False
            mask = int.from_bytes(report[1:], "little")
            self._buttons = frozenset(f"b{bit + 1}" for bit in range(mask.bit_length())
                                      if mask >> bit & 1)
            return True
        return None  # LEDs, battery: no input


class HidTransport:
    """A hidraw device through hidapi (``pip install 'fuzzyarm[devices]'``), non-blocking."""

    def __init__(self, device) -> None:
        self._device = device

    @classmethod
    def open(cls, path: str | None = None) -> HidTransport:
        """The first 3Dconnexion device found (or the hidraw ``path``); a clear
        :class:`InputError` when there is none or it may not be opened."""
        hid = require("hid", "devices", "--input spacemouse")
        if not hasattr(hid, "device"):
            raise InputError("`input` spacemouse needs hidapi's 'hid' module (pip install "
                             "hidapi); another package named 'hid' is installed")
        found = [d for d in hid.enumerate() if (d["vendor_id"], d["product_id"]) in MODELS]
        if path is not None:
            found = [d for d in found if _text(d["path"]) == path]
        if not found:
            where = f" at {path}" if path else ""
            raise InputError(f"no 3Dconnexion SpaceMouse found{where} (USB ids 046d:c6xx or "
                             f"256f:c6xx): plug it in and check `lsusb`")
        # a device with several interfaces: the multi-axis controller (usage page 1, usage 8)
        found.sort(key=lambda d: (d.get("usage_page"), d.get("usage")) != (1, 8))
        info = found[0]
        device = hid.device()
        try:
            device.open_path(info["path"])
        except OSError as exc:
            node, model = _text(info["path"]), MODELS[(info["vendor_id"], info["product_id"])]
            denied = node.startswith("/dev/") and not os.access(node, os.R_OK | os.W_OK)
            why = "permission denied" if denied else f"cannot open it ({exc})"
            rule = f'KERNEL=="hidraw*", ATTRS{{idVendor}}=="{info["vendor_id"]:04x}"'
            raise InputError(f"{model} at {node}: {why}; {udev_hint('spacemouse', rule)}"
                             ) from None
        device.set_nonblocking(1)
        return cls(device)

    def read(self):
        data = self._device.read(64)
        return bytes(data) if data else None

    def close(self) -> None:
        self._device.close()


def _text(path) -> str:
    return path.decode() if isinstance(path, bytes) else str(path)


def open_spacemouse(path: str | None = None) -> SpaceMouse:
    """A :class:`SpaceMouse` on the first 3Dconnexion device (or the hidraw ``path``)."""
    return SpaceMouse(HidTransport.open(path))
