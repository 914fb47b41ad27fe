"""Operator devices decode recorded report and event sequences, and fail with the fix.

The SpaceMouse reports are built from the documented HID layout (report 1: translation, 2:
rotation, or 1 with all six on newer devices; 3: button mask; little-endian int16 counts of
about ±350), the gamepad events from ``linux/input-event-codes.h`` codes — see the modules'
docstrings for the sources.
"""

import struct
import sys
import types

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.teleop import SimulatedClock
from fuzzyarm.teleop.devices import (
    Gamepad,
    RecordedTransport,
    SpaceMouse,
    deadband,
    open_device,
)
from fuzzyarm.teleop.devices import gamepad as gp
from fuzzyarm.teleop.devices import spacemouse as sm


def translation(x, y, z):
    return struct.pack("<B3h", 1, x, y, z)


def rotation(rx, ry, rz):
    return struct.pack("<B3h", 2, rx, ry, rz)


def six(x, y, z, rx, ry, rz):
    return struct.pack("<B6h", 1, x, y, z, rx, ry, rz)


def play(device, items, until, step=0.01, **kwargs):
    """Poll ``device`` over a RecordedTransport of ``items`` on a simulated clock; the states
    at each poll."""
    clock = SimulatedClock()
    device.transport = RecordedTransport(items, **kwargs)
    clock.start()
    device.start(clock)
    states = []
    for now in np.arange(0.0, until, step):
        clock.wait_until(now)
        states.append(device.poll(now))
    return states


def test_spacenavigator_split_reports_in_the_operator_frame():
    mouse = SpaceMouse(None)
    states = play(mouse, [(0.0, translation(175, -350, 70)), (0.0, rotation(35, 0, -350)),
                          (0.05, translation(0, 0, 0))], until=0.1)
    first = states[0]
    # device frame x right, y towards the operator, z down → ours: (x, −y, −z, rx, −ry, −rz)
    np.testing.assert_allclose(first.axes, [0.5, 1.0, -0.2, 0.1, 0.0, 1.0])
    assert first.seq == 2 and first.t == 0.0 and first.connected
    np.testing.assert_allclose(states[-1].axes, [0, 0, 0, 0.1, 0, 1.0])  # rotation held
    assert states[-1].seq == 3 and states[-1].t == pytest.approx(0.05)


def test_newer_devices_send_six_axes_in_one_report_and_counts_are_clipped():
    mouse = SpaceMouse(None)
    state = play(mouse, [(0.0, six(-700, 350, -350, 0, 175, 0))], until=0.01)[-1]
    np.testing.assert_allclose(state.axes, [-1.0, -1.0, 1.0, 0.0, -0.5, 0.0])


def test_spacemouse_buttons_ignored_and_rejected_reports():
    mouse = SpaceMouse(None)
    states = play(mouse, [(0.00, b"\x03\x01\x00"), (0.02, b"\x03\x03\x00"),
                          (0.04, b"\x17\x64"),  # battery: no input, not an error
                          (0.05, b"\x01\x10"),  # cut short: rejected, counted
                          (0.06, b"\x03\x00\x00"), (0.07, b"")], until=0.1)
    assert states[0].buttons == {"b1"}
    assert states[2].buttons == {"b1", "b2"}
    assert states[4].rejected == 0 and states[4].seq == 2
    assert states[-1].buttons == frozenset() and states[-1].rejected == 2


def test_unplugged_device_is_disconnected_and_at_rest():
    mouse = SpaceMouse(None)
    states = play(mouse, [(0.0, b"\x03\x01\x00"), (0.0, translation(350, 0, 0))], until=0.1,
                  fail_at=0.05)
    assert states[4].connected and states[4].axes[0] == 1.0
    assert not states[5].connected and not states[5].axes.any() and not states[5].buttons


def test_nothing_is_read_before_the_session_starts():
    """The loop's warm-up polls its source before the clock starts: a recording must not
    be drained then, and the session starts from rest."""
    pad = Gamepad(RecordedTransport([(0.0, (gp.EV_KEY, 0x136, 1)),
                                     (0.5, (gp.EV_ABS, gp.ABS_X, 32767))]))
    assert pad.poll(0.0).seq == 0  # the warm-up
    clock = SimulatedClock()
    clock.start()
    pad.start(clock)
    assert pad.poll(0.0).buttons == {"lb"} and not pad.poll(0.0).axes.any()
    clock.wait_until(0.5)
    assert pad.poll(0.5).axes[0] == pytest.approx(1.0)


def test_gamepad_default_mapping():
    pad = Gamepad(None)
    events = [(0.00, (gp.EV_ABS, gp.ABS_X, 32767)), (0.00, (gp.EV_ABS, gp.ABS_Y, -32768)),
              (0.00, (gp.EV_SYN, 0, 0)),
              (0.02, (gp.EV_ABS, gp.ABS_RY, -32768)), (0.02, (gp.EV_ABS, gp.ABS_RX, 32767)),
              (0.02, (gp.EV_ABS, gp.ABS_RZ, 255)), (0.02, (gp.EV_ABS, gp.ABS_Z, 51)),
              (0.02, (gp.EV_ABS, gp.ABS_HAT0X, -1)),
              (0.04, (gp.EV_KEY, 0x136, 1)), (0.04, (gp.EV_KEY, 0x137, 1)),
              (0.06, (gp.EV_KEY, 0x137, 0)), (0.06, (gp.EV_KEY, 0x2FF, 1)),  # unknown key
              (0.07, ("junk",))]
    states = play(pad, events, until=0.1)
    np.testing.assert_allclose(states[0].axes, [1.0, 1.0, 0, 0, 0, 0], atol=1e-4)
    # right stick forward → +z, right → +rx; RT − LT → +ry; D-pad left → +rz
    np.testing.assert_allclose(states[2].axes, [1.0, 1.0, 1.0, 1.0, 0.8, 1.0], atol=1e-4)
    assert states[4].buttons == {"lb", "rb"}
    assert states[-1].buttons == {"lb"} and states[-1].rejected == 1


def test_gamepad_ranges_from_the_transport():
    pad = Gamepad(None, ranges={gp.ABS_X: (0, 255)})  # a DualShock's sticks: 0 … 255
    state = play(pad, [(0.0, (gp.EV_ABS, gp.ABS_X, 191))], until=0.01)[-1]
    assert state.axes[0] == pytest.approx(2 * 191 / 255 - 1)


def test_deadband_is_continuous():
    values = np.array([-1.0, -0.5, -0.1, 0.0, 0.05, 0.1, 0.55, 1.0])
    np.testing.assert_allclose(deadband(values, 0.1), [-1.0, -4 / 9, 0, 0, 0, 0, 0.5, 1.0])
    with pytest.raises(InputError, match="dead band"):
        deadband(values, 1.0)


# ---- the hardware transports fail with the fix --------------------------------------------
@pytest.fixture
def fake_module(monkeypatch):
    def install(name, **attrs):
        module = types.ModuleType(name)
        module.__dict__.update(attrs)
        monkeypatch.setitem(sys.modules, name, module)
        return module
    return install


def test_spacemouse_absent_library_device_and_permission(fake_module, monkeypatch):
    monkeypatch.setitem(sys.modules, "hid", None)  # not installed
    with pytest.raises(InputError, match=r"pip install 'fuzzyarm\[devices\]'"):
        open_device("spacemouse")
    fake_module("hid", enumerate=lambda: [], device=object)
    with pytest.raises(InputError, match=r"no 3Dconnexion SpaceMouse found .*lsusb"):
        open_device("spacemouse")

    class Denied:
        def open_path(self, path):
            raise OSError("open failed")

    info = {"vendor_id": 0x256F, "product_id": 0xC635, "path": b"/dev/hidraw7",
            "usage_page": 1, "usage": 8}
    fake_module("hid", enumerate=lambda: [info], device=Denied)
    monkeypatch.setattr(sm.os, "access", lambda path, mode: False)
    with pytest.raises(InputError) as err:
        open_device("spacemouse")
    message = str(err.value)
    assert message.startswith("SpaceMouse Compact at /dev/hidraw7: permission denied")
    assert 'ATTRS{idVendor}=="256f"' in message and "udevadm" in message
    assert "\n" not in message


def test_gamepad_absent_and_permission(fake_module, monkeypatch):
    def denied(path):
        raise PermissionError(13, "Permission denied")

    fake_module("evdev", InputDevice=denied)
    monkeypatch.setattr(gp.glob, "glob", lambda pattern: ["/dev/input/event3"])
    with pytest.raises(InputError, match=r"permission denied on /dev/input/event3; .*udev rule"):
        open_device("gamepad")
    monkeypatch.setattr(gp.glob, "glob", lambda pattern: [])
    with pytest.raises(InputError, match="no gamepad found in /dev/input"):
        open_device("gamepad")
    with pytest.raises(InputError, match="valid: spacemouse, gamepad"):
        open_device("wiimote")
