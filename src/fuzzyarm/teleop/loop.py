"""The fixed-rate teleoperation loop: input → target → dx → IK step → safety → arm → log.

Cycle k is due at t_k = k·T (T = 1/rate). It reads the newest input sample, maps it to a task
target (``InputMap`` then ``TaskMap``, clamped to the workspace), forms dx = target − f(θ) from
the commanded (default, SPEC §6.4) or measured joint angles θ, asks the solver for dθ and
passes it through the safety layer (non-finite → hold; singularity slow-down; the whole
setpoint step scaled to the joint speed limits; joints stopped at their bounds), then commands
the arm and simulates it to t_{k+1}. The arm holds (its setpoint unchanged) while the watchdog
sees stale input, after an emergency stop until :meth:`TeleopLoop.reset`, and after a
non-finite step, and while an operator front end (a source with ``motion_enabled``, see
:mod:`fuzzyarm.teleop.operator`) holds for its clutch or a released deadman; when tracking
resumes the solver restarts from the held pose, so nothing jumps.

On a wall clock a cycle that overruns its period skips the deadlines it missed (counted) and
the next cycle starts at the next future deadline; nothing bursts to catch up. On the
simulated clock there are no deadlines and the session runs as fast as possible.
"""

from __future__ import annotations

import gc
import math
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzyarm.ik.base import IKSolver
from fuzzyarm.infra.checks import number, one_of
from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.kinematics import Robot
from fuzzyarm.plants.base import Plant
from fuzzyarm.teleop.clock import Clock, SimulatedClock
from fuzzyarm.teleop.inputs import InputSource, Sample
from fuzzyarm.teleop.log import Recorder, SessionLog, log_columns
from fuzzyarm.teleop.operator import STATES
from fuzzyarm.teleop.safety import (
    STATUS_CODE,
    SafetyConfig,
    Watchdog,
    condition_number,
    joint_limits,
    limit_step,
    singularity_scale,
)
from fuzzyarm.teleop.workspace import InputMap, TaskMap

OPERATOR_CODE = {name: k for k, name in enumerate(STATES)}
"""Log code of each state of the operator front end."""
MAX_RATE = 20000.0
"""Highest loop rate accepted [Hz]."""
FEEDBACK = ("commanded", "measured")


def _warm(part) -> None:
    """Run the ``warm_up()`` of an input source or an arm, where it has one."""
    warm_up = getattr(part, "warm_up", None)
    if warm_up is not None:
        warm_up()


def _checked_rate(rate) -> float:
    """The loop rate [Hz] as a float, if in (0, MAX_RATE]."""
    return number(rate, "rate", "loop", above=0.0, at_most=MAX_RATE, unit="Hz")


class TeleopLoop:
    """One teleoperation session of ``robot`` with ``solver`` from ``source`` on ``arm``.

    ``rate`` [Hz]; ``clock`` (default simulated); ``input_map`` device → robot frame;
    ``task_map`` (default ``TaskMap(robot)`` with the safety's workspace margin); ``safety``;
    ``feedback`` "commanded" or "measured" joint angles for the IK; ``q0`` start [rad]
    (default the robot's home pose). ``run()`` returns the :class:`SessionLog`; the methods
    :meth:`estop`, :meth:`reset`, :meth:`home`, :meth:`set_solver` and :meth:`snapshot` may be
    called from other threads while it runs.
    """

    def __init__(self, robot: Robot, solver: IKSolver, source: InputSource, arm: Plant, *,
                 rate: float = 40.0, clock: Clock | None = None,
                 input_map: InputMap | None = None, task_map: TaskMap | None = None,
                 safety: SafetyConfig | None = None, feedback: str = "commanded",
                 q0: np.ndarray | None = None, meta: dict | None = None) -> None:
        rate = _checked_rate(rate)
        one_of(feedback, "feedback", FEEDBACK)
        self.robot, self.solver, self.source, self.arm = robot, solver, source, arm
        self.rate, self.period = rate, 1.0 / rate
        arm.period = self.period
        self.clock = SimulatedClock() if clock is None else clock
        self.safety = SafetyConfig() if safety is None else safety
        self.input_map = InputMap() if input_map is None else input_map
        self.task_map = (TaskMap(robot, margin=self.safety.workspace_margin)
                         if task_map is None else task_map)
        self.feedback = feedback
        q0 = np.array(robot.q_home if q0 is None else q0, dtype=float).reshape(-1)
        self.lo, self.hi = joint_limits(robot, self.safety.joint_margin)
        if q0.shape != (robot.n,) or not np.all(np.isfinite(q0)):
            raise InputError(f"q0 must be {robot.n} finite joint angles [rad]")
        if np.any(q0 < self.lo) or np.any(q0 > self.hi):
            raise InputError(f"q0 = {q0.tolist()} lies outside the joint limits less the "
                             f"margin ({self.lo.tolist()} … {self.hi.tolist()} rad)")
        self.q0 = q0
        speed = np.broadcast_to(np.asarray(self.safety.max_joint_speed, float), (robot.n,))
        self.max_step = speed * self.period
        timeout = self.safety.watchdog_timeout
        self.watchdog = Watchdog(3.0 * getattr(source, "period", 0.05) if timeout is None
                                 else timeout)
        self.meta = dict(meta or {})
        self._lock = threading.Lock()
        self._estop = False
        self._estop_cleared = False
        self._homing = False
        self._pending: dict = {}  # solver, rate or arm changes for the next cycle
        self._snapshot: dict = {}
        self._recent: deque = deque(maxlen=600)
        self._initial_rate = self.rate
        self._rows = list(robot.position_rows)
        self._operator = source if hasattr(source, "motion_enabled") else None
        self._setpoints = hasattr(arm, "setpoint")
        self._columns = log_columns(self.task_map.names, robot.n,
                                    operator=self._operator is not None,
                                    setpoints=self._setpoints)

    # ---- controls (any thread) -------------------------------------------------------------
    def estop(self) -> None:
        """Latched emergency stop: the arm holds until :meth:`reset`."""
        with self._lock:
            self._estop = True

    def reset(self) -> None:
        """Clear the emergency stop; tracking resumes from the held pose."""
        with self._lock:
            if self._estop:
                self._estop, self._estop_cleared = False, True

    def home(self) -> None:
        """Move back to the start pose q0 (the robot's home pose by default) in joint space at
        the speed limit, then track the input again."""
        with self._lock:
            self._homing = True

    def set_solver(self, solver: IKSolver) -> None:
        """Switch the IK solver at the next cycle (it restarts from the current pose). Its
        kernels are compiled (or loaded) here, in the caller's thread, not inside a cycle."""
        self._warm_solver(solver)
        with self._lock:
            self._pending["solver"] = solver

    def set_rate(self, rate: float) -> None:
        """Change the loop rate [Hz] from the next cycle on."""
        rate = _checked_rate(rate)
        with self._lock:
            self._pending["rate"] = rate

    def set_arm(self, arm: Plant) -> None:
        """Drive another arm from the next cycle on; it starts at rest at the commanded pose.
        Its kernels are compiled (or loaded) here, in the caller's thread."""
        if arm is not self.arm:  # (the arm in use is warm, and its warm-up would reset it)
            _warm(arm)
        with self._lock:
            self._pending["arm"] = arm

    def snapshot(self) -> dict:
        """The latest cycle's state (time, target, joints, tip, error, status …) and
        ``recent``: (start time [s], compute [µs], error [in]) of the last cycles."""
        with self._lock:
            return {**self._snapshot, "recent": list(self._recent)}

    # ---- the session -------------------------------------------------------------------------
    def run(self, duration: float | None = None, stop: threading.Event | None = None,
            on_cycle: Callable[[dict], None] | None = None,
            recorder: Callable[[list[str]], Recorder] | None = None) -> SessionLog:
        """Run until ``duration`` [s] of session time (None: until ``stop`` is set or Ctrl-C).

        Cycles run at deadlines before ``duration``; the arm is then simulated to it. A
        KeyboardInterrupt ends the session cleanly (the log so far is returned), so does an
        arm fault (``meta["fault"]``). ``on_cycle(snapshot)`` is called after every cycle
        (keep it short). ``recorder(columns)`` makes the log's recorder (default the in-memory
        :class:`~fuzzyarm.teleop.log.Recorder`; a long session passes a
        :class:`~fuzzyarm.teleop.recording.StreamingRecorder`).
        """
        if duration is not None:
            number(duration, "duration", above=0.0, unit="s")
        s = self._begin(recorder)
        end_time = math.inf if duration is None else duration
        try:
            while s.deadline < end_time - 1e-9 * self.period and not (stop is not None
                                                                     and stop.is_set()):
                self._cycle(s, on_cycle)
        except KeyboardInterrupt:
            s.ending["interrupted"] = True
        except FuzzyarmError as exc:  # e.g. the simulated arm diverged: keep the log so far
            s.ending["fault"] = str(exc)
        finally:
            self.clock.stop()
        return self._finish(s, duration)

    def _begin(self, recorder: Callable[[list[str]], Recorder] | None = None) -> _Session:
        """Warm up, put the arm and the solver at q0, then start the clock (deadline 0)."""
        s = _Session(self.robot, self._columns, self.q0,
                     Recorder(self._columns) if recorder is None else recorder(self._columns))
        if self._operator is not None:
            s.counters.update(operator_holds=0, clutch_engagements=0)
        self._warm_up()
        s.q_meas = np.asarray(self.arm.reset(self.q0, self.period), dtype=float)
        self.solver.reset(s.q_cmd.copy())
        gc.collect()
        gc.freeze()  # objects made so far stay out of the cycle collector's pauses
        self.clock.start()
        self.source.start(self.clock)
        return s

    def _cycle(self, s: _Session, on_cycle: Callable[[dict], None] | None) -> None:
        """One cycle at deadline ``s.deadline``: its steps in order."""
        clock = self.clock
        c = _Cycle(now=clock.wait_until(s.deadline))
        c.estop, cleared, homing, pending = self._take_controls(s)
        self._catch_up_arm(s)
        row = s.rec.next_row()  # (a cycle cut short by a fault leaves its row empty)
        c.p_in = clock.perf()
        raw = self.source.latest(c.now)
        c.p0 = clock.perf()
        c.holding = self._read_input(s, raw, c.now)
        c.operator = self._operator_hold(s)
        q_fb = self._feedback(s, pending, cleared)
        c.status, c.scale, c.limited, c.diag = self._step(s, q_fb, c.estop, homing, c.holding,
                                                          c.operator)
        self.arm.command(s.q_cmd)
        c.p1 = clock.perf()
        self._advance_arm(s, c)
        c.p2 = clock.perf()
        self._log(s, c, row)
        self._pace(s, row)
        self._publish(s, c, row, on_cycle)
        s.deadline = s.t_base + s.k * self.period

    def _take_controls(self, s: _Session) -> tuple[bool, bool, bool, dict]:
        """Read the controls set from other threads: (e-stop, e-stop cleared, homing, pending
        changes); a new arm starts at rest at the commanded pose, a new rate rebases the
        deadlines on this one."""
        with self._lock:
            estop, cleared, homing = self._estop, self._estop_cleared, self._homing
            pending, self._pending, self._estop_cleared = self._pending, {}, False
        if "arm" in pending:
            self.arm = pending["arm"]
            s.q_meas = np.asarray(self.arm.reset(s.q_cmd, self.period), dtype=float)
            s.arm_at = s.deadline
        if "rate" in pending:
            self._retime(pending["rate"])
            s.t_base, s.k = s.deadline, 0
        return estop, cleared, homing, pending

    def _catch_up_arm(self, s: _Session) -> None:
        """After an overrun the arm lived on meanwhile: simulate it to this deadline."""
        if s.arm_at < s.deadline - 1e-12:
            s.q_meas = np.asarray(self.arm.advance(s.deadline - s.arm_at), dtype=float)
            s.arm_at = s.deadline

    def _read_input(self, s: _Session, raw: Sample | None, now: float) -> bool:
        """Validate, map and clamp a new sample (``raw``) into the target; returns whether the
        watchdog holds the arm (input stale or never seen)."""
        counters = s.counters
        if raw is not None and raw.seq != s.last_seq:
            s.last_seq = raw.seq
            counters["samples_received"] += 1
            accepted = self._accept(raw, s.in_pose)
            if accepted is None:
                counters["samples_rejected"] += 1
            else:
                s.in_pose, clamped_target, clamped = accepted
                s.sample, s.target, s.accepted_seq = raw, clamped_target, raw.seq
                counters["samples_clamped"] += int(clamped)
        elif raw is not None and raw.seq == s.accepted_seq and raw.t > s.sample.t:
            s.sample = raw  # a held input (the browser's target) confirmed again
        return self.watchdog.check(now, None if s.sample is None else s.sample.t)

    def _operator_hold(self, s: _Session) -> str | None:
        """The operator front end's hold after this cycle's read: "clutch" or "deadman" (the
        arm holds), else None; counts clutch engagements and notes a resumption."""
        op = self._operator
        if op is None:
            return None
        state = op.state
        hold = state if state in ("clutch", "deadman") else None
        if state == "clutch" and s.op_state != "clutch":
            s.counters["clutch_engagements"] += 1
        s.op_resumed = s.op_state in ("clutch", "deadman") and hold is None
        s.op_state = state
        return hold

    def _feedback(self, s: _Session, pending: dict, cleared: bool) -> np.ndarray:
        """The joint angles the IK starts from (commanded or measured); a new solver, any
        pending change, a cleared e-stop or resumed tracking (watchdog, operator) restarts
        the solver there."""
        q_fb = s.q_cmd if self.feedback == "commanded" else s.q_meas
        if "solver" in pending:
            self.solver = pending["solver"]
        if pending or cleared or self.watchdog.resumed or s.op_resumed:
            self.solver.reset(q_fb.copy())
        return q_fb

    def _step(self, s: _Session, q_fb: np.ndarray, estop: bool, homing: bool,
              holding: bool, operator: str | None = None
              ) -> tuple[str, float, bool, dict | None]:
        """The new commanded pose ``s.q_cmd``: held (e-stop, watchdog, the operator's clutch
        or deadman), homing, or an IK step through the safety layer. Returns (status,
        singularity scale, limited, diagnostics)."""
        if estop:
            return "e-stop", 1.0, False, None
        if homing:
            return "homing", 1.0, self._home_step(s), None
        if holding or s.target is None:
            return "watchdog", 1.0, False, None
        if operator is not None:
            s.counters["operator_holds"] += 1
            return operator, 1.0, False, None
        dq, diag = self._ik_step(s, q_fb)
        if dq is None:
            return "non-finite", 1.0, False, diag
        status, scale, limited = self._safety(s, q_fb, dq)
        return status, scale, limited, diag

    def _home_step(self, s: _Session) -> bool:
        """One step towards q0 at the speed limit; True while still on the way."""
        q_new = np.empty(self.robot.n)
        limited = limit_step(self.q0, s.zeros, s.q_cmd, self.max_step, self.lo, self.hi,
                             q_new)[0]
        s.q_cmd = q_new
        if not limited:  # arrived
            s.q_cmd = self.q0.copy()
            with self._lock:
                self._homing = False
            self.solver.reset(s.q_cmd.copy())
        return limited

    def _ik_step(self, s: _Session, q_fb: np.ndarray) -> tuple[np.ndarray | None, dict | None]:
        """The solver's dθ [rad] towards the target from q_fb (None if not finite: the solver
        restarts) and its diagnostics."""
        s.kernel(*s.kargs, q_fb, s.x_fb, s.J)
        dq = np.asarray(self.solver.step(q_fb.copy(), s.target - s.x_fb), dtype=float)
        diag = getattr(self.solver, "diagnostics", None)
        if dq.shape != (self.robot.n,) or not np.isfinite(dq).all():
            self.solver.reset(q_fb.copy())
            return None, diag
        return dq, diag

    def _safety(self, s: _Session, q_fb: np.ndarray, dq: np.ndarray) -> tuple[str, float, bool]:
        """Singularity slow-down, then the step scaled to the speed limits and stopped at the
        joint bounds, into ``s.q_cmd``: (status, scale, limited)."""
        status, scale = "ok", 1.0
        if self.safety.singularity is not None:
            scale, status = singularity_scale(self.robot, q_fb, s.J, dq,
                                              *self.safety.singularity)
            dq = dq * scale
        q_new = np.empty(self.robot.n)
        limited, bound = limit_step(q_fb, dq, s.q_cmd, self.max_step, self.lo, self.hi, q_new)
        if bound and status == "ok":
            status = "joint-bound"
        s.q_cmd = q_new
        return status, scale, limited or bound

    def _advance_arm(self, s: _Session, c: _Cycle) -> None:
        """The arm lives one period on. ``c`` keeps what was measured before: the tip the arm
        reported (None: from the kinematics), the joint angles and their task pose."""
        c.tip = self.arm.tip()
        c.x_meas = np.empty(self.robot.m)
        s.kernel(*s.kargs, s.q_meas, c.x_meas, s.J_scratch)
        if c.tip is not None:
            c.x_meas[self._rows] = self.task_map.position(c.tip)
        c.q_meas = s.q_meas
        s.q_meas = np.asarray(self.arm.advance(self.period), dtype=float)
        s.arm_at = s.deadline + self.period

    def _log(self, s: _Session, c: _Cycle, row: np.ndarray) -> None:
        """The cycle's row: times, input, target, error, joints, tip, timings, flags and the
        solver's diagnostics."""
        ix = s.rec.index
        row[0], row[1] = s.deadline, c.now
        if s.sample is not None:
            row[s.c_in] = (s.sample.t, *s.in_pose)
        if s.target is not None:
            n_pos = len(self._rows)
            row[s.c_target] = s.target
            row[ix["error"]] = math.dist(s.target[:n_pos], c.x_meas[:n_pos])
        row[s.c_q], row[s.c_qm], row[s.c_tip] = s.q_cmd, c.q_meas, c.x_meas
        row[ix["compute_us"]] = (c.p1 - c.p0) * 1e6
        row[ix["jitter_us"]] = (c.now - s.deadline) * 1e6
        row[ix["arm_us"]] = (c.p2 - c.p1) * 1e6
        row[ix["input_us"]] = (c.p0 - c.p_in) * 1e6
        row[ix["watchdog"]], row[ix["estop"]] = float(c.holding), float(c.estop)
        row[ix["limit"]], row[ix["scale"]] = float(c.limited), c.scale
        row[ix["status"]] = STATUS_CODE[c.status]
        if c.diag:
            row[ix["rho"]] = c.diag.get("rho_filtered", np.nan)
            row[ix["oscillating"]] = c.diag.get("oscillating", np.nan)
        if self._operator is not None:
            row[ix["operator"]] = OPERATOR_CODE.get(self._operator.state, np.nan)
            row[ix["glitches"]] = self._operator.counters.get("glitches", 0)
        if self._setpoints:
            row[s.c_sp] = getattr(self.arm, "setpoint", np.nan)

    def _pace(self, s: _Session, row: np.ndarray) -> None:
        """Deadline accounting: skip the deadlines this cycle overran (counted), never burst."""
        clock, T = self.clock, self.period
        end = clock.now() if clock.realtime else s.deadline
        skipped = max(0, math.floor((end - s.deadline) / T - 1e-9)) if end > s.deadline + T \
            else 0
        row[s.rec.index["missed"]] = skipped
        s.k += 1 + skipped

    def _publish(self, s: _Session, c: _Cycle, row: np.ndarray,
                 on_cycle: Callable[[dict], None] | None) -> None:
        """The cycle's snapshot for other threads (:meth:`snapshot`) and ``on_cycle``."""
        ix = s.rec.index
        snap = {"t": s.deadline, "status": c.status, "target": s.target,
                "q": s.q_cmd, "q_meas": c.q_meas, "x": c.x_meas, "tip": c.tip,
                "error": row[ix["error"]], "compute_us": row[ix["compute_us"]],
                "watchdog": c.holding, "estop": c.estop, "rho": row[ix["rho"]],
                "oscillating": row[ix["oscillating"]], "limit": c.limited,
                "rate": self.rate, "cycles": s.rec.rows, "trips": self.watchdog.trips,
                "ik_substeps": getattr(self.solver, "substeps", 1),
                "smoothing": getattr(self.arm, "backend", "off")}
        if self._operator is not None:
            snap["operator"] = self._operator.state
            snap["glitches"] = self._operator.counters.get("glitches", 0)
        with self._lock:
            self._snapshot = snap
            self._recent.append((c.now, row[ix["compute_us"]], row[ix["error"]]))
        if on_cycle is not None:
            on_cycle(snap)

    def _finish(self, s: _Session, duration: float | None) -> SessionLog:
        """Simulate the arm to the session's end; the final error and the log."""
        robot = self.robot
        stop_time = s.deadline if duration is None else duration
        if s.arm_at < stop_time - 1e-12 and "fault" not in s.ending:
            s.q_meas = np.asarray(self.arm.advance(stop_time - s.arm_at), dtype=float)
        final_error = None
        if s.target is not None:
            tip_p = self.arm.tip()
            x_end = robot.fk(s.q_meas)
            if tip_p is not None:
                x_end[self._rows] = self.task_map.position(tip_p)
            final_error = float(np.linalg.norm(s.target[self._rows] - x_end[self._rows]))
        self.q_cmd, self.q_meas = s.q_cmd, s.q_meas
        if self._operator is not None:  # dropped and counted, like a non-finite sample
            glitches = int(self._operator.counters.get("glitches", 0))
            s.counters.update(samples_glitched=glitches,
                              reacquisitions=int(self._operator.counters.get("reacquired", 0)))
            s.counters["samples_rejected"] += glitches
        meta = {**self.meta, "robot": robot.name, "rate": self._initial_rate,
                "realtime": bool(self.clock.realtime), "duration": duration,
                "feedback": self.feedback, "q0": self.q0.tolist(),
                "watchdog_timeout": self.watchdog.timeout,
                "watchdog_trips": self.watchdog.trips, "final_error": final_error,
                **s.counters, **s.ending}
        return s.rec.log(meta)

    def _retime(self, rate: float) -> None:
        """Loop rate [Hz] and what depends on it: period, per-cycle speed limit, the arm's
        setpoint interpolation."""
        self.rate, self.period = rate, 1.0 / rate
        speed = np.broadcast_to(np.asarray(self.safety.max_joint_speed, float), (self.robot.n,))
        self.max_step = speed * self.period
        self.arm.period = self.period

    def _warm_up(self) -> None:
        """Compile or load every numba kernel of a cycle before the clock starts: the solver's,
        the kinematics', the safety layer's, and those of the input source and the arm (their
        ``warm_up()``, where they have one)."""
        _warm(self.source)
        _warm(self.arm)
        self._warm_solver(self.solver)
        q = self.q0.copy()
        J = self.robot.fk_jacobian(q)[1]
        if self.safety.singularity is not None:
            condition_number(J, self.robot)
        limit_step(q, q, q, self.max_step, self.lo, self.hi, q.copy())
        self.source.latest(0.0)

    def _warm_solver(self, solver: IKSolver) -> None:
        """One step of ``solver`` from q0 (it is reset before it is used)."""
        q = self.q0.copy()
        solver.step(q.copy(), np.zeros(self.robot.m))
        solver.reset(q)

    def _accept(self, raw: Sample, previous: np.ndarray):
        """(robot-frame pose, clamped target, clamped?) of a new sample, or None if it is
        malformed or non-finite (it then never reaches the arm)."""
        try:
            device = np.asarray(raw.pose, dtype=float).reshape(-1)
            t = float(raw.t)
        except (TypeError, ValueError, OverflowError):  # text, ragged lists, 10**400
            return None
        if device.shape != (5,) or not (np.isfinite(device).all() and math.isfinite(t)):
            return None
        with np.errstate(over="ignore", invalid="ignore"):
            pose = self.input_map.to_robot(device)
        for i in (3, 4):  # angles: the turn closest to the previous sample's
            jump = pose[i] - previous[i]
            if abs(jump) > math.pi:  # (False while previous is NaN)
                pose[i] -= 2 * math.pi * round(jump / (2 * math.pi))
        if not np.isfinite(pose).all():
            return None
        target, clamped = self.task_map.clamp(self.task_map.task(pose))
        return pose, target, clamped


class _Session:
    """What one session carries from cycle to cycle (see :meth:`TeleopLoop.run`): the log,
    its column slices, the kinematics buffers, the joints, the input and the deadlines."""

    def __init__(self, robot: Robot, columns: list[str], q0: np.ndarray,
                 recorder: Recorder) -> None:
        self.rec = recorder
        ix, n, m = self.rec.index, robot.n, robot.m
        self.c_in = slice(ix["in_t"], ix["in_t"] + 6)
        self.c_target = slice(ix["in_gamma"] + 1, ix["q1"])
        self.c_q, self.c_qm = slice(ix["q1"], ix["q1"] + n), slice(ix["qm1"], ix["qm1"] + n)
        self.c_tip = slice(ix["qm1"] + n, ix["qm1"] + n + m)
        self.c_sp = slice(ix["sp1"], ix["sp1"] + n) if "sp1" in ix else None
        self.counters = {"samples_received": 0, "samples_rejected": 0, "samples_clamped": 0}
        self.ending: dict = {}  # how the session ended, if not by its duration
        self.kernel, self.kargs = robot.kernel, robot.kernel_args()  # FK + Jacobian
        self.x_fb, self.J, self.J_scratch = np.empty(m), np.empty((m, n)), np.empty((m, n))
        self.zeros = np.zeros(n)
        self.q_cmd = q0.copy()  # commanded joint angles [rad]
        self.q_meas = q0.copy()  # measured joint angles [rad]
        self.arm_at = 0.0  # session time of the arm's state [s]
        self.last_seq = self.accepted_seq = None
        self.sample: Sample | None = None  # newest accepted sample
        self.in_pose = np.full(5, np.nan)  # its pose in the robot frame
        self.target: np.ndarray | None = None  # its clamped task target
        self.t_base, self.k = 0.0, 0  # deadline of cycle k: t_base + k·T (rebased by a new rate)
        self.deadline = 0.0
        self.op_state: str | None = None  # the operator front end's state the cycle before
        self.op_resumed = False  # its clutch/deadman hold ended this cycle


@dataclass(slots=True)
class _Cycle:
    """What one cycle's steps pass on to its log row and snapshot."""

    now: float
    estop: bool = False
    holding: bool = False
    status: str = "ok"
    scale: float = 1.0
    limited: bool = False
    diag: dict | None = None
    operator: str | None = None
    tip: np.ndarray | None = None
    x_meas: np.ndarray | None = None
    q_meas: np.ndarray | None = None
    p_in: float = 0.0
    p0: float = 0.0
    p1: float = 0.0
    p2: float = 0.0
