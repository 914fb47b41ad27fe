"""The operator front end: device frame, scale, glitch rejection, tracking-loss gating, clutch
and deadman, between an input (a pose stream or a device) and the loop.

An :class:`OperatorSource` is itself an input source of the loop (``latest(now)`` →
:class:`~fuzzyarm.teleop.inputs.Sample`) whose poses are *robot-frame targets* (x, y, z [in],
α, γ [rad]), so the loop needs no input map of its own. Two modes:

- ``absolute`` (the bird, a replay, the page): the source's device pose d (5,) maps to
  target = anchor_robot + M·(d − anchor_device), where M rotates positions by the device
  frame and scales each axis. The first anchor is (device 0 ↔ ``origin``), which is exactly
  the loop's ``InputMap(scale, offset=origin)``; later anchors are captured whenever motion
  is enabled again (below), so the target never jumps.
- ``velocity`` (SpaceMouse, gamepad): each deflection, after a continuous dead band, the
  per-axis enable and scale, is a speed (``speed`` at full deflection); rotated into the
  robot frame it is integrated into the target (steps capped at ``max_dt``).

Angles: the pose has the SM²'s two task angles, α (the tool's pitch) and γ (its roll); they
take the device's turn about y (``ry``) and about x (``rx``); the turn about z (yaw, the SM²'s
β, held at 0) is not used. The device frame (``frame``, roll–pitch–yaw [rad] of the device's
axes in the robot base frame, R = Rz(yaw)·Ry(pitch)·Rx(roll)) rotates positions, velocities
and the turn vector; absolute angles pass unchanged.

Motion is enabled while tracking is good, the ``deadman`` button (if any) is held and the
``clutch`` button (if any) is not. While disabled the target holds; when motion is enabled
again a new anchor is captured (clutch release, deadman press, tracking regained) — the
operator can re-grip without the arm moving.

Glitch rejection (absolute mode): a sample that is malformed or non-finite, or whose position
jumps more than ``max_jump[0]`` in or an angle more than ``max_jump[1]`` rad from the last
accepted one, is dropped and counted; ``reacquire`` consecutive samples that agree with each
other but not with the last accepted one mean the tracker really moved (a re-acquisition):
the newest is accepted with a new anchor. Tracking is *lost* while the newest accepted
sample is older than ``stale`` s; a velocity device is lost when its transport fails.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.teleop.devices.base import AXES, DeviceState, deadband
from fuzzyarm.teleop.inputs import Sample

MODES = ("absolute", "velocity")
STATES = ("tracking", "clutch", "deadman", "lost")
"""What the operator front end is doing: following; holding for the clutch; holding for a
released deadman; holding for lost tracking (no input yet, stale, or the device gone)."""


def frame_matrix(rpy) -> np.ndarray:
    """Rotation (3, 3) R = Rz(yaw)·Ry(pitch)·Rx(roll) of (roll, pitch, yaw) [rad]."""
    roll, pitch, yaw = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _six(values, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=float).reshape(-1)
    if arr.size == 1:
        arr = np.repeat(arr, 6)
    if arr.shape != (6,) or not np.all(np.isfinite(arr)):
        raise InputError(f"operator {name}: one value or six (x, y, z, rx, ry, rz), got "
                         f"{values!r}")
    return arr


@dataclass(frozen=True)
class OperatorConfig:
    """Settings of the operator front end (see the module docstring; PROPOSED defaults).

    ``mode`` "absolute" or "velocity"; ``frame`` (roll, pitch, yaw) [rad]; ``scale`` one
    factor or six (x, y, z, rx, ry, rz); ``speed`` (in/s, rad/s) at full deflection
    (10 in/s, 0.5 rad/s); ``deadband`` fraction of full deflection (0.05: a SpaceMouse at
    rest reads a few counts of 350); ``axes`` the enabled device axes (names of ``AXES``);
    ``clutch``/``deadman`` button names or None; ``max_jump`` (in, rad) per sample, None =
    off (3 in and 0.5 rad: an operator's hand at 60 in/s between 20-Hz samples); ``reacquire``
    samples; ``stale`` [s] (None: three periods of the source); ``max_dt`` [s].
    """

    mode: str = "absolute"
    frame: tuple = (0.0, 0.0, 0.0)
    scale: float | tuple = 1.0
    speed: tuple = (10.0, 0.5)
    deadband: float = 0.05
    axes: tuple = AXES
    clutch: str | None = None
    deadman: str | None = None
    max_jump: tuple | None = (3.0, 0.5)
    reacquire: int = 5
    stale: float | None = None
    max_dt: float = 0.1

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise InputError(f"operator mode {self.mode!r}; valid: {', '.join(MODES)}")
        frame = np.asarray(self.frame, dtype=float).reshape(-1)
        if frame.shape != (3,) or not np.all(np.isfinite(frame)):
            raise InputError(f"device frame: three angles roll, pitch, yaw [rad], got "
                             f"{self.frame!r}")
        if np.any(_six(self.scale, "scale") == 0):
            raise InputError(f"operator scale must be non-zero, got {self.scale!r}")
        speed = np.asarray(self.speed, dtype=float)
        if speed.shape != (2,) or not np.all(np.isfinite(speed)) or np.any(speed <= 0):
            raise InputError(f"operator speed: (in/s, rad/s) > 0, got {self.speed!r}")
        deadband(np.zeros(1), self.deadband)  # validates
        unknown = [a for a in self.axes if a not in AXES]
        if unknown:
            raise InputError(f"operator axes {unknown!r}; valid: {', '.join(AXES)}")
        if self.max_jump is not None:
            jump = np.asarray(self.max_jump, dtype=float)
            if jump.shape != (2,) or not np.all(jump > 0):
                raise InputError(f"max jump: (in, rad) > 0 or None, got {self.max_jump!r}")
        if not (isinstance(self.reacquire, int) and self.reacquire >= 1):
            raise InputError(f"reacquire must be a whole number >= 1, got {self.reacquire!r}")
        for name in ("stale", "max_dt"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise InputError(f"operator {name} must be > 0 s, got {value!r}")


class ButtonPanel:
    """Buttons pressed from outside the device (the page, a keyboard): thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._held: set[str] = set()

    def press(self, name: str) -> None:
        with self._lock:
            self._held.add(name)

    def release(self, name: str) -> None:
        with self._lock:
            self._held.discard(name)

    def held(self) -> frozenset:
        with self._lock:
            return frozenset(self._held)


def workspace_limit(task_map):
    """A limit for :class:`OperatorSource`: the pose with its position moved onto the
    workspace of ``task_map`` (planar arms: scaled along the plane and z), so a velocity
    target cannot wind up beyond the reach."""
    def limit(pose: np.ndarray) -> np.ndarray:
        x, clamped = task_map.clamp(task_map.task(pose))
        if not clamped:
            return pose
        out = np.array(pose, dtype=float)
        if task_map.kind == "planar":
            X = task_map.task(pose)[0]
            ratio = x[0] / X if X != 0 else 0.0
            out[0], out[1], out[2] = pose[0] * ratio, pose[1] * ratio, x[1]
        else:
            out[:3] = x[:3]
        return out
    return limit


class OperatorSource:
    """The operator front end as an input source (see the module docstring).

    ``input``: an input source of device poses (absolute mode) or a device with
    ``poll(now)`` → :class:`DeviceState` (velocity mode); ``config``; ``origin`` (5,) the
    robot-frame pose of device 0 (absolute) or the start target (velocity); ``limit`` an
    optional pose → pose map (:func:`workspace_limit`); ``buttons`` a :class:`ButtonPanel`
    added to the device's buttons.
    """

    def __init__(self, input, config: OperatorConfig, origin, limit=None,
                 buttons: ButtonPanel | None = None) -> None:
        self.input, self.config = input, config
        self.origin = np.array(origin, dtype=float).reshape(-1)
        if self.origin.shape != (5,) or not np.all(np.isfinite(self.origin)):
            raise InputError("operator origin: five finite numbers (x, y, z, alpha, gamma)")
        self.limit = limit
        self.buttons = ButtonPanel() if buttons is None else buttons
        self.period = float(getattr(input, "period", 0.05))
        self._R = frame_matrix(config.frame)
        self._scale = _six(config.scale, "scale")
        enabled = np.array([a in config.axes for a in AXES], dtype=float)
        lin, ang = config.speed
        self._gain = self._scale * enabled * np.array([lin] * 3 + [ang] * 3)
        self._stale = 3.0 * self.period if config.stale is None else config.stale
        self._reset()

    def _reset(self) -> None:
        """The state of a new session: the first anchor, nothing accepted yet."""
        self.counters = {"glitches": 0, "reacquired": 0, "anchors": 0}
        self.state = "lost"
        self._target = self.origin.copy()
        self._anchor = (np.zeros(5), self.origin.copy())  # (device, robot)
        self._device = None  # last accepted device pose, angles unwrapped
        self._device_raw = None
        self._device_t = -math.inf
        self._last_seq = self._accepted_seq = None
        self._run: list[np.ndarray] = []  # consecutive rejected jumps
        self._was_enabled = False
        self._tracked_before = False  # no anchor capture on the first acquisition
        self._last_now = None
        self._seq = 0
        self._sample: Sample | None = None

    # ---- the input-source interface -------------------------------------------------------
    def start(self, clock) -> None:
        """A new session (what a warm-up read changed is forgotten)."""
        self._reset()
        self.input.start(clock)

    def latest(self, now: float) -> Sample | None:
        held = self.buttons.held()
        if self.config.mode == "absolute":
            self._absolute_input(now)
            tracking = self._device is not None and now - self._device_t <= self._stale
        else:
            device: DeviceState = self.input.poll(now)
            self.counters["glitches"] = device.rejected
            held = held | device.buttons
            tracking = device.connected
        state = self._state(tracking, held)
        enabled = state == "tracking"
        if enabled and not self._was_enabled and (self.state != "lost" or self._tracked_before):
            self._capture()
        if self.config.mode == "absolute" and enabled:
            self._follow()
        elif enabled and self._was_enabled:  # velocity: from the poll after the press on
            self._integrate(device, now)
        self._last_now = now
        self._was_enabled, self.state = enabled, state
        self._tracked_before = self._tracked_before or tracking
        if state == "lost":  # no fresh sample: the loop's watchdog holds the arm
            return self._sample
        if self._sample is None or not np.array_equal(self._sample.pose, self._target):
            self._seq += 1
        self._sample = Sample(now, self._target.copy(), self._seq)
        return self._sample

    @property
    def motion_enabled(self) -> bool:
        """True while the target follows the operator."""
        return self.state == "tracking"

    def snapshot(self) -> dict:
        """State and counters for the log and the page."""
        return {"operator": self.state, "motion_enabled": self.motion_enabled,
                **self.counters}

    # ---- the parts ---------------------------------------------------------------------------
    def _state(self, tracking: bool, held: frozenset) -> str:
        cfg = self.config
        if not tracking:
            return "lost"
        if cfg.clutch is not None and cfg.clutch in held:
            return "clutch"
        if cfg.deadman is not None and cfg.deadman not in held:
            return "deadman"
        return "tracking"

    def _capture(self) -> None:
        """A new anchor: the held target stays where it is."""
        if self.config.mode == "absolute" and self._device is not None:
            self._anchor = (self._device.copy(), self._target.copy())
        self.counters["anchors"] += 1

    def _absolute_input(self, now: float) -> None:
        raw = self.input.latest(now)
        if raw is None:
            return
        if raw.seq == self._last_seq:  # a held input confirmed again (the page's slot)
            if raw.seq == self._accepted_seq and raw.t > self._device_t:
                self._device_t = float(raw.t)
            return
        self._last_seq = raw.seq
        try:
            pose = np.asarray(raw.pose, dtype=float).reshape(-1)
            t = float(raw.t)
        except (TypeError, ValueError, OverflowError):
            pose, t = None, math.nan
        if pose is None or pose.shape != (5,) or not (np.isfinite(pose).all()
                                                      and math.isfinite(t)):
            self.counters["glitches"] += 1
            return
        if self._device is None or now - self._device_t > self._stale:
            self._run = []  # (re)acquired: the anchor captured when motion resumes
            self._accept(pose, pose.copy(), t)
            return
        unwrapped = self._device.copy()
        unwrapped[:3] = pose[:3]
        unwrapped[3:] += _wrap(pose[3:] - self._device_raw[3:])
        if self._jump(unwrapped, self._device):
            self.counters["glitches"] += 1
            if self._run and self._jump(pose, self._run[-1]):
                self._run = []
            self._run.append(pose)
            if len(self._run) >= self.config.reacquire:  # the tracker really moved
                self.counters["reacquired"] += 1
                self._run = []
                self._accept(pose, pose.copy(), t)
                self._capture()
            return
        self._run = []
        self._accept(pose, unwrapped, t)

    def _jump(self, a: np.ndarray, b: np.ndarray) -> bool:
        bound = self.config.max_jump
        if bound is None:
            return False
        return bool(math.dist(a[:3], b[:3]) > bound[0]
                    or np.any(np.abs(_wrap(a[3:] - b[3:])) > bound[1]))

    def _accept(self, raw: np.ndarray, unwrapped: np.ndarray, t: float) -> None:
        self._device_raw, self._device, self._device_t = raw, unwrapped, t
        self._accepted_seq = self._last_seq

    def _follow(self) -> None:
        device0, robot0 = self._anchor
        delta = self._device - device0
        target = robot0.copy()
        target[:3] += self._R @ (self._scale[:3] * delta[:3])
        target[3] += self._scale[4] * delta[3]  # α ← ry
        target[4] += self._scale[3] * delta[4]  # γ ← rx
        self._target = self._limited(target)

    def _integrate(self, device: DeviceState, now: float) -> None:
        dt = min(max(now - self._last_now, 0.0), self.config.max_dt)
        command = deadband(device.axes, self.config.deadband) * self._gain
        v, w = self._R @ command[:3], self._R @ command[3:]
        rate = np.array([v[0], v[1], v[2], w[1], w[0]])  # α ← ry, γ ← rx
        self._target = self._limited(self._target + dt * rate)

    def _limited(self, pose: np.ndarray) -> np.ndarray:
        return pose if self.limit is None else np.asarray(self.limit(pose), dtype=float)
