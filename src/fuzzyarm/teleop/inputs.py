"""Input sources of the teleoperation loop: the emulated bird, a recorded stream, a program.

Every source answers one question, ``latest(now)``: the newest :class:`Sample` the loop can
see at session time ``now`` [s], or None. A sample is a pose in the source's coordinates
(``POSE_FIELDS``: x, y, z [in], α, γ [rad]) with the session time ``t`` at which it became
available, and a sequence number ``seq`` that changes with every new sample. ``start(clock)``
is called once when the session starts. Sources do not validate: the loop rejects and counts
malformed or non-finite samples, so they never reach the arm.

- :class:`BirdEmulator`: the report's 5-DOF "bird" (SPEC §6.2), parameters in :class:`BirdConfig`;
- :class:`ReplaySource`: a recorded stream (:func:`load_stream`: CSV ``t,x,y,z,alpha,gamma``
  or a session log), played at its own timestamps;
- :class:`LatestSlot` (thread-safe ``put``), :class:`QueueSource` and :class:`CallbackSource`
  for programs, tests and the browser page.
"""

from __future__ import annotations

import bisect
import csv
import math
import os
import queue
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Protocol

import numpy as np

from fuzzyarm.infra.checks import bounded, check_fields
from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.teleop.workspace import POSE_FIELDS, InputMap, TaskMap


@dataclass(frozen=True, eq=False)
class Sample:
    """One input sample: ``t`` [s] session time it became available, ``pose`` (5,) in the
    source's coordinates, ``seq`` a number unique to this sample within its source."""

    t: float
    pose: np.ndarray
    seq: int


class InputSource(Protocol):
    """Where the operator's samples come from. A source with compiled parts may also define
    ``warm_up()``: run them once before the session's clock starts (the stream unchanged)."""

    def start(self, clock) -> None:
        """Bind to the session's clock (called once at session time 0)."""

    def latest(self, now: float) -> Sample | None:
        """The newest sample available at session time ``now`` [s], or None."""


# ---- the bird emulator -----------------------------------------------------------------------
@dataclass(frozen=True)
class BirdConfig:
    """The emulated bird. Defaults, each PROPOSED where the report gives no figure:

    - ``rate`` 20 Hz: the report's bird module ran at no more than 20 Hz (SPEC §6.2);
    - ``jitter`` 4 ms rms of each sample's time (a non-real-time host polling the device);
    - ``drop_probability`` 1 % of samples lost ("rare dropped samples", issue #8);
    - ``latency`` 30 ms from measurement to the loop (issue #8: about 30 ms);
    - ``full_scale`` 36 in and ``bits`` 16: positions are signed 16-bit words over ±36 in
      (0.0011 in per count), angles over ±180° — the Flock of Birds' standard-range format;
    - ``position_noise`` 0.02 in and ``angle_noise`` 0.1° rms of white noise (the report calls
      its data "very noisy"; the ``noisy`` preset has 0.1 in and 0.5°);
    - motion along smooth waypoints: ``waypoints`` ((t [s], x, y, z [in], α, γ [rad]), …) in
      the robot frame for a script (minimum-jerk between them, held after the last), else
      random reachable waypoints: joint angles within ±``spread`` rad of the start pose (β = 0,
      inside the joint limits, the device range and away from singularities), reached in
      minimum-jerk joint motions at a mean tip speed of ``speed`` in/s (at least
      ``min_move`` s each) with ``dwell`` s pauses — an operator's calm hand.
    """

    rate: float = bounded(20.0, above=0.0, unit="Hz")
    jitter: float = bounded(0.004, at_least=0.0, unit="s")
    drop_probability: float = bounded(0.01, at_least=0.0, below=1.0)
    latency: float = bounded(0.030, at_least=0.0, unit="s")
    full_scale: float = bounded(36.0, above=0.0, unit="in")
    bits: int = bounded(16, integer=True, at_least=2, at_most=32)
    position_noise: float = bounded(0.02, at_least=0.0, unit="in")
    angle_noise: float = bounded(math.radians(0.1), at_least=0.0, unit="rad")
    speed: float = bounded(4.0, above=0.0, unit="in/s")
    min_move: float = bounded(1.5, above=0.0, unit="s")
    dwell: float = bounded(0.5, at_least=0.0, unit="s")
    spread: float = bounded(0.5, at_least=0.0, unit="rad")
    waypoints: tuple | None = None

    def __post_init__(self) -> None:
        check_fields(self, "bird")
        if self.waypoints is not None:
            points = np.asarray(self.waypoints, dtype=float)
            if points.ndim != 2 or points.shape[1] != 6 or len(points) == 0 \
                    or not np.all(np.isfinite(points)) or np.any(np.diff(points[:, 0]) <= 0):
                raise InputError("bird: waypoints must be rows (t, x, y, z, alpha, gamma) of "
                                 "finite numbers with increasing t")


BIRD_PRESETS = {
    "default": BirdConfig(),
    "noisy": BirdConfig(position_noise=0.1, angle_noise=math.radians(0.5)),
}
"""Named bird settings (``--bird-noise``)."""


def _min_jerk(u: float) -> float:
    """Minimum-jerk blend s(u) = 10u³ − 15u⁴ + 6u⁵ on u ∈ [0, 1] (clamped)."""
    u = min(max(u, 0.0), 1.0)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


class BirdEmulator:
    """The report's bird (SPEC §6.2) as a seeded, deterministic stream (see :class:`BirdConfig`).

    Sample i is measured at τ_i = i/rate + jitter, lost with ``drop_probability``, available at
    τ_i + latency, and reads the true device pose at τ_i plus white noise, clipped to the
    device range and quantised to its words. The true motion is generated in the robot frame
    (``task_map`` gives the robot's poses; random waypoints start at ``q_start`` [rad]) and
    expressed in device coordinates through ``input_map``. The same seed gives the same
    stream whenever and however often it is read.
    """

    CHUNK = 512

    def __init__(self, task_map: TaskMap, config: BirdConfig | None = None,
                 input_map: InputMap | None = None, seed: int = 0,
                 q_start: np.ndarray | None = None, joint_limits=None) -> None:
        config = BirdConfig() if config is None else config
        self.task_map, self.config = task_map, config
        self.input_map = InputMap() if input_map is None else input_map
        self.seed = int(seed)
        robot = task_map.robot
        self.q_start = np.array(robot.q_home if q_start is None else q_start, dtype=float)
        if joint_limits is None:
            joint_limits = (robot.q_min, robot.q_max)
        self._limits = (np.asarray(joint_limits[0], float), np.asarray(joint_limits[1], float))
        self.period = 1.0 / config.rate
        self._chunks: dict[int, tuple] = {}
        self._segments: list[tuple[float, float, np.ndarray, np.ndarray]] = []
        self._ends: list[float] = []  # end time of each segment [s]
        self._waypoints = [self.q_start]
        self._last: Sample | None = None  # newest sample returned
        self._pending: Sample | None = None  # newest sample computed (maybe not yet available)
        lsb = 2.0 ** (config.bits - 1)
        self._quantum = np.array([config.full_scale / lsb] * 3 + [math.pi / lsb] * 2)
        self._words = np.array([lsb] * 5)

    def start(self, clock) -> None:
        pass

    def warm_up(self) -> None:
        """Generate the first motion segment: runs the kinematics and condition-number kernels
        of the waypoint search (the same seed gives the same stream, whenever it is made)."""
        self.true_pose(0.0)

    # ---- the true motion (robot frame) ---------------------------------------------------
    def true_pose(self, tau: float) -> np.ndarray:
        """The operator's pose (5,) in the robot frame at device time ``tau`` [s]."""
        points = self.config.waypoints
        if points is not None:
            return self._scripted(np.asarray(points, dtype=float), tau)
        while not self._ends or self._ends[-1] < tau:
            self._extend()
        t0, t1, qa, qb = self._segments[bisect.bisect_left(self._ends, tau)]
        span = t1 - t0 - self.config.dwell
        s = _min_jerk((tau - t0) / span) if span > 0 else 1.0
        q = qa + s * (qb - qa)
        return self.task_map.pose(self.task_map.robot.fk(q))

    @staticmethod
    def _scripted(points: np.ndarray, tau: float) -> np.ndarray:
        t = points[:, 0]
        if tau <= t[0]:
            return points[0, 1:].copy()
        if tau >= t[-1]:
            return points[-1, 1:].copy()
        k = int(np.searchsorted(t, tau, side="right")) - 1
        s = _min_jerk((tau - t[k]) / (t[k + 1] - t[k]))
        return points[k, 1:] + s * (points[k + 1, 1:] - points[k, 1:])

    def _extend(self) -> None:
        """Append the next random motion segment (waypoint k → k+1, then a dwell)."""
        k = len(self._waypoints)
        qa = self._waypoints[-1]
        qb = self._random_waypoint(np.random.default_rng((self.seed, 1, k)))
        self._waypoints.append(qb)
        robot = self.task_map.robot
        rows = list(robot.position_rows)
        distance = float(np.linalg.norm(robot.fk(qb)[rows] - robot.fk(qa)[rows]))
        move = max(self.config.min_move, distance / self.config.speed)
        t0 = self._ends[-1] if self._ends else 0.0
        self._segments.append((t0, t0 + move + self.config.dwell, qa, qb))
        self._ends.append(t0 + move + self.config.dwell)

    def _random_waypoint(self, rng: np.random.Generator) -> np.ndarray:
        """A reachable configuration near the start pose (see :class:`BirdConfig`)."""
        from fuzzyarm.teleop.safety import condition_number

        robot, cfg = self.task_map.robot, self.config
        lo, hi = self._limits
        beta = robot.linear[1] if self.task_map.kind == "pose" else None
        for _ in range(200):
            q = self.q_start + rng.uniform(-cfg.spread, cfg.spread, robot.n)
            if beta is not None:  # onto the β = 0 manifold (min-norm correction)
                c = beta[:-1]
                q = q - c * (c @ q + beta[-1]) / (c @ c)
            if np.any(q < lo) or np.any(q > hi):
                continue
            x, J = robot.fk_jacobian(q)
            pose = self.task_map.pose(x)
            device = self.input_map.to_device(pose)
            if np.any(np.abs(device[:3]) > 0.95 * cfg.full_scale):
                continue
            clamped = self.task_map.clamp(x)[1]
            if not clamped and condition_number(J, robot) < 8.0:
                return q
        return self.q_start.copy()

    # ---- the measured stream -------------------------------------------------------------
    def _chunk(self, c: int) -> tuple:
        if c not in self._chunks:
            cfg, rng = self.config, np.random.default_rng((self.seed, 2, c))
            n = self.CHUNK
            jitter = np.clip(rng.normal(0.0, cfg.jitter, n), -0.45 * self.period,
                             0.45 * self.period)
            dropped = rng.random(n) < cfg.drop_probability
            sigma = np.array([cfg.position_noise] * 3 + [cfg.angle_noise] * 2)
            noise = rng.normal(0.0, 1.0, (n, 5)) * sigma
            if len(self._chunks) > 8:  # the stream is read forwards: keep a few chunks
                self._chunks.pop(min(self._chunks))
            self._chunks[c] = (jitter, dropped, noise)
        return self._chunks[c]

    def sample(self, i: int) -> Sample | None:
        """Sample i (None if dropped): available time and measured device pose."""
        if self._pending is not None and self._pending.seq == i:
            return self._pending
        jitter, dropped, noise = self._chunk(i // self.CHUNK)
        r = i % self.CHUNK
        if dropped[r]:
            return None
        tau = i * self.period + jitter[r]
        device = self.input_map.to_device(self.true_pose(tau)) + noise[r]
        device[3:] = (device[3:] + math.pi) % (2 * math.pi) - math.pi  # angles wrap at ±180°
        words = np.clip(np.round(device / self._quantum), -self._words, self._words - 1)
        self._pending = Sample(tau + self.config.latency, words * self._quantum, i)
        return self._pending

    def latest(self, now: float) -> Sample | None:
        i = math.floor((now - self.config.latency) * self.config.rate + 0.5)
        last = self._last
        if last is not None and now < last.t:  # a question about the past: no shortcut
            last = None
        while i >= 0 and (last is None or i > last.seq):
            s = self.sample(i)
            if s is not None and s.t <= now:
                last = s
                break
            i -= 1
        self._last = last
        return last


# ---- recorded streams ------------------------------------------------------------------------
STREAM_HEADER = ("t", *POSE_FIELDS)
"""Columns of a recorded stream: time [s], x, y, z [in], alpha, gamma [rad]."""


def load_stream(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Times (N,) [s] and poses (N, 5) of a recorded stream.

    Accepts a CSV whose header has the columns ``t,x,y,z,alpha,gamma`` (in any order, other
    columns ignored) or a teleoperation session log (its input samples ``in_t``, ``in_x`` …).
    Values may be ``nan`` (a sample the loop will reject); anything else that is not a
    number, a missing column, or times that are not finite and increasing is a ParseError
    naming the line and column. A ``.parquet`` session log is read by
    :func:`fuzzyarm.teleop.recording.load_stream_parquet`.
    """
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        from fuzzyarm.teleop.recording import load_stream_parquet

        return load_stream_parquet(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such stream file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, expected a CSV stream file") from None
    except UnicodeDecodeError as exc:
        raise ParseError(f"not UTF-8 text (byte {exc.start})", str(path), 1, 1) from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    lines = [(no, line) for no, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise ParseError("empty stream: expected the header t,x,y,z,alpha,gamma", str(path), 1, 1)
    head_no, head = lines[0]
    names = [name.strip() for name in next(csv.reader([head]))]
    log = all(f"in_{n}" in names for n in STREAM_HEADER)
    wanted = [f"in_{n}" for n in STREAM_HEADER] if log else list(STREAM_HEADER)
    missing = [n for n in wanted if n not in names]
    if missing:
        raise ParseError(f"header lacks column {missing[0]!r}; expected "
                         f"{','.join(STREAM_HEADER)}", str(path), head_no, 1)
    index = [names.index(n) for n in wanted]
    rows = []
    for no, line in lines[1:]:
        fields = next(csv.reader([line]))
        if len(fields) != len(names):
            raise ParseError(f"expected {len(names)} fields, found {len(fields)}", str(path),
                             no, 1)
        values = []
        for k in index:
            try:
                values.append(float(fields[k]))
            except ValueError:
                column = 1 + sum(len(f) + 1 for f in fields[:k])
                raise ParseError(f"column {names[k]!r}: {fields[k].strip()!r} is not a number",
                                 str(path), no, column) from None
        rows.append((no, values))
    if log:  # one row per cycle: keep each input sample once
        rows = [r for i, r in enumerate(rows)
                if math.isfinite(r[1][0]) and (i == 0 or r[1][0] != rows[i - 1][1][0])]
    if not rows:
        raise ParseError("no samples after the header", str(path), head_no, 1)
    previous = -math.inf
    for no, values in rows:
        if not math.isfinite(values[0]) or values[0] <= previous:
            raise ParseError(f"time {values[0]!r} must be finite and later than the previous "
                             f"sample's ({previous:g} s)", str(path), no, 1)
        previous = values[0]
    data = np.array([values for _, values in rows], dtype=float)
    return data[:, 0].copy(), data[:, 1:].copy()


class ReplaySource:
    """A recorded stream played at its own timestamps [s]: sample k is available from t_k on,
    so gaps in the file are gaps in the input. ``period`` is the median sample interval."""

    def __init__(self, t: np.ndarray, poses: np.ndarray) -> None:
        self.t, self.poses = np.asarray(t, dtype=float), np.asarray(poses, dtype=float)
        if self.t.ndim != 1 or self.poses.shape != (len(self.t), 5) or len(self.t) == 0:
            raise InputError("replay: need times (N,) and poses (N, 5), N >= 1")
        self._times = self.t.tolist()
        self.period = float(np.median(np.diff(self.t))) if len(self.t) > 1 else 0.05

    @classmethod
    def from_file(cls, path: str | os.PathLike) -> ReplaySource:
        return cls(*load_stream(path))

    @property
    def end(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])

    def start(self, clock) -> None:
        pass

    def latest(self, now: float) -> Sample | None:
        k = bisect.bisect_right(self._times, now) - 1
        return None if k < 0 else Sample(self._times[k], self.poses[k], k)


# ---- programmatic sources --------------------------------------------------------------------
class LatestSlot:
    """A thread-safe slot holding the newest pose: ``put(pose, t=None)`` from any thread.

    ``t`` [s] defaults to the session clock's time at the call (0 before the session starts).
    Puts that arrive out of order (older ``t`` than the held sample) are ignored, so callbacks
    from a thread pool cannot move the target back in time.
    """

    def __init__(self, period: float = 0.05) -> None:
        self.period = float(period)
        self._lock = threading.Lock()
        self._sample: Sample | None = None
        self._seq = 0
        self._clock = None

    def start(self, clock) -> None:
        self._clock = clock

    def put(self, pose: Sequence[float], t: float | None = None) -> bool:
        """Offer a pose (5 values); returns False if a newer sample is already held."""
        with self._lock:
            if t is None:
                t = self._clock.now() if self._clock is not None else 0.0
            if self._sample is not None and not t >= self._sample.t:
                return False
            self._seq += 1
            try:
                pose = np.array(pose, dtype=float)  # a copy: the caller may reuse its buffer
            except (TypeError, ValueError, OverflowError):
                pass  # kept as given: the loop rejects and counts it
            self._sample = Sample(t, pose, self._seq)
            return True

    def latest(self, now: float) -> Sample | None:
        with self._lock:
            return self._sample


class QueueSource:
    """Drains a ``queue.Queue`` of poses or ``(t, pose)`` pairs; the newest wins (a pose
    without time is stamped with the session time at which it is read)."""

    def __init__(self, q: queue.Queue, period: float = 0.05) -> None:
        self.queue, self.period = q, float(period)
        self._slot = LatestSlot(period)

    def start(self, clock) -> None:
        self._slot.start(clock)

    def latest(self, now: float) -> Sample | None:
        while True:
            try:
                item = self.queue.get_nowait()
            except queue.Empty:
                return self._slot.latest(now)
            if isinstance(item, tuple) and len(item) == 2 and np.ndim(item[1]) == 1:
                self._slot.put(item[1], float(item[0]))
            else:
                self._slot.put(item, now)


@dataclass
class CallbackSource:
    """Calls ``fn(now)`` every cycle; it returns a pose, ``(t, pose)``, or None (no input)."""

    fn: Callable[[float], object]
    period: float = 0.05
    _seq: int = field(default=0, init=False)

    def start(self, clock) -> None:
        pass

    def latest(self, now: float) -> Sample | None:
        out = self.fn(now)
        if out is None:
            return None
        t, pose = (out if isinstance(out, tuple) and len(out) == 2 and np.ndim(out[1]) == 1
                   else (now, out))
        self._seq += 1
        return Sample(t, pose, self._seq)  # the loop validates


def bird_config(preset: str = "default", **changes) -> BirdConfig:
    """A named bird preset (``BIRD_PRESETS``) with field overrides."""
    if preset not in BIRD_PRESETS:
        raise InputError(f"unknown bird preset {preset!r}; valid: {', '.join(BIRD_PRESETS)}")
    return replace(BIRD_PRESETS[preset], **changes)
