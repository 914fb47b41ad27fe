"""The fixed-rate teleoperation loop: input → target → dx → IK step → safety → arm → log.

Cycle k is due at t_k = k·T (T = 1/rate). It reads the newest input sample, maps it to a task
target (``InputMap`` then ``TaskMap``, clamped to the workspace), forms dx = target − f(θ) from
the commanded (default, SPEC §6.4) or measured joint angles θ, asks the solver for dθ and
passes it through the safety layer (non-finite → hold; singularity slow-down; the whole
setpoint step scaled to the joint speed limits; joints stopped at their bounds), then commands
the arm and simulates it to t_{k+1}. The arm holds (its setpoint unchanged) while the watchdog
sees stale input, after an emergency stop until :meth:`TeleopLoop.reset`, and after a
non-finite step; when tracking resumes the solver restarts from the held pose, so nothing jumps.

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

import numpy as np

from fuzzyarm.ik.base import IKSolver
from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.kinematics import Robot
from fuzzyarm.teleop.arms import Arm
from fuzzyarm.teleop.clock import Clock, SimulatedClock
from fuzzyarm.teleop.inputs import InputSource, Sample
from fuzzyarm.teleop.log import Recorder, SessionLog, log_columns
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

MAX_RATE = 20000.0
"""Highest loop rate accepted [Hz]."""
FEEDBACK = ("commanded", "measured")


class TeleopLoop:
    """One teleoperation session of ``robot`` with ``solver`` from ``source`` on ``arm``.

    ``rate`` [Hz]; ``clock`` (default simulated); ``input_map`` device → robot frame;
    ``task_map`` (default ``TaskMap(robot)`` with the safety's workspace margin); ``safety``;
    ``feedback`` "commanded" or "measured" joint angles for the IK; ``q0`` start [rad]
    (default the robot's home pose). ``run()`` returns the :class:`SessionLog`; the methods
    :meth:`estop`, :meth:`reset`, :meth:`home`, :meth:`set_solver` and :meth:`snapshot` may be
    called from other threads while it runs.
    """

    def __init__(self, robot: Robot, solver: IKSolver, source: InputSource, arm: Arm, *,
                 rate: float = 40.0, clock: Clock | None = None,
                 input_map: InputMap | None = None, task_map: TaskMap | None = None,
                 safety: SafetyConfig | None = None, feedback: str = "commanded",
                 q0: np.ndarray | None = None, meta: dict | None = None) -> None:
        if not (isinstance(rate, (int, float)) and math.isfinite(rate)
                and 0 < rate <= MAX_RATE):
            raise InputError(f"loop rate must be in (0, {MAX_RATE:g}] Hz, got {rate!r}")
        if feedback not in FEEDBACK:
            raise InputError(f"feedback {feedback!r}; valid: {', '.join(FEEDBACK)}")
        self.robot, self.solver, self.source, self.arm = robot, solver, source, arm
        self.rate, self.period = float(rate), 1.0 / float(rate)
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
        self._columns = log_columns(self.task_map.names, robot.n)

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
        """Switch the IK solver at the next cycle (it restarts from the current pose)."""
        with self._lock:
            self._pending["solver"] = solver

    def set_rate(self, rate: float) -> None:
        """Change the loop rate [Hz] from the next cycle on."""
        if not (isinstance(rate, (int, float)) and math.isfinite(rate)
                and 0 < rate <= MAX_RATE):
            raise InputError(f"loop rate must be in (0, {MAX_RATE:g}] Hz, got {rate!r}")
        with self._lock:
            self._pending["rate"] = float(rate)

    def set_arm(self, arm: Arm) -> None:
        """Drive another arm from the next cycle on; it starts at rest at the commanded pose."""
        with self._lock:
            self._pending["arm"] = arm

    def snapshot(self) -> dict:
        """The latest cycle's state (time, target, joints, tip, error, status …) and
        ``recent``: (start time [s], compute [µs], error [in]) of the last cycles."""
        with self._lock:
            return {**self._snapshot, "recent": list(self._recent)}

    # ---- the session -------------------------------------------------------------------------
    def run(self, duration: float | None = None, stop: threading.Event | None = None,
            on_cycle: Callable[[dict], None] | None = None) -> SessionLog:
        """Run until ``duration`` [s] of session time (None: until ``stop`` is set or Ctrl-C).

        Cycles run at deadlines before ``duration``; the arm is then simulated to it. A
        KeyboardInterrupt ends the session cleanly (the log so far is returned), so does an
        arm fault (``meta["fault"]``). ``on_cycle(snapshot)`` is called after every cycle
        (keep it short).
        """
        if duration is not None and not (math.isfinite(duration) and duration > 0):
            raise InputError(f"duration must be > 0 s, got {duration!r}")
        robot, clock = self.robot, self.clock
        rec = Recorder(self._columns)
        ix = rec.index
        n, m, n_pos = robot.n, robot.m, len(self._rows)
        c_in = slice(ix["in_t"], ix["in_t"] + 6)
        c_target = slice(ix["in_gamma"] + 1, ix["q1"])
        c_q, c_qm = slice(ix["q1"], ix["q1"] + n), slice(ix["qm1"], ix["qm1"] + n)
        c_tip = slice(ix["qm1"] + n, ix["qm1"] + n + m)
        counters = {"samples_received": 0, "samples_rejected": 0, "samples_clamped": 0}
        ending: dict = {}  # how the session ended, if not by its duration
        kernel, kargs = robot.kernel, robot.kernel_args()  # FK + Jacobian into our buffers
        x_fb, J, J_scratch = np.empty(m), np.empty((m, n)), np.empty((m, n))
        zeros = np.zeros(n)
        self._warm_up()
        q_meas = np.asarray(self.arm.reset(self.q0, self.period), dtype=float)
        arm_at = 0.0  # session time of the arm's state
        q_cmd = self.q0.copy()
        self.solver.reset(q_cmd.copy())
        last_seq = accepted_seq = None
        sample: Sample | None = None  # newest accepted sample
        in_pose = np.full(5, np.nan)  # robot frame
        target = None
        gc.collect()
        gc.freeze()  # objects made so far stay out of the cycle collector's pauses
        clock.start()
        self.source.start(clock)
        t_base, k = 0.0, 0  # deadline of cycle k: t_base + k·T (rebased on a rate change)
        deadline = 0.0
        end_time = math.inf if duration is None else duration
        try:
            while deadline < end_time - 1e-9 * self.period and not (stop is not None
                                                                   and stop.is_set()):
                now = clock.wait_until(deadline)
                with self._lock:
                    estop, cleared, homing = self._estop, self._estop_cleared, self._homing
                    pending, self._pending, self._estop_cleared = self._pending, {}, False
                if "arm" in pending:  # the new arm starts at rest at the commanded pose
                    self.arm = pending["arm"]
                    q_meas = np.asarray(self.arm.reset(q_cmd, self.period), dtype=float)
                    arm_at = deadline
                if "rate" in pending:
                    self._retime(pending["rate"])
                    t_base, k = deadline, 0
                T, arm = self.period, self.arm
                if arm_at < deadline - 1e-12:  # after an overrun: the arm lived on meanwhile
                    q_meas = np.asarray(arm.advance(deadline - arm_at), dtype=float)
                    arm_at = deadline
                row = rec.next_row()
                # 1. input: validate new samples, map, clamp
                p_in = clock.perf()
                raw = self.source.latest(now)
                p0 = clock.perf()
                if raw is not None and raw.seq != last_seq:
                    last_seq = raw.seq
                    counters["samples_received"] += 1
                    accepted = self._accept(raw, in_pose)
                    if accepted is None:
                        counters["samples_rejected"] += 1
                    else:
                        in_pose, clamped_target, clamped = accepted
                        sample, target, accepted_seq = raw, clamped_target, raw.seq
                        counters["samples_clamped"] += int(clamped)
                elif raw is not None and raw.seq == accepted_seq and raw.t > sample.t:
                    sample = raw  # a held input (the browser's target) confirmed again
                holding = self.watchdog.check(now, None if sample is None else sample.t)
                q_fb = q_cmd if self.feedback == "commanded" else q_meas
                if "solver" in pending:
                    self.solver = pending["solver"]
                if pending or cleared or self.watchdog.resumed:
                    self.solver.reset(q_fb.copy())
                # 2. the step
                status, scale, limited = "ok", 1.0, False
                diag = None
                if estop:
                    status = "e-stop"
                elif homing:
                    status = "homing"
                    q_new = np.empty(n)
                    limited = limit_step(self.q0, zeros, q_cmd, self.max_step, self.lo, self.hi,
                                         q_new)[0]
                    q_cmd = q_new
                    if not limited:  # arrived
                        q_cmd = self.q0.copy()
                        with self._lock:
                            self._homing = False
                        self.solver.reset(q_cmd.copy())
                elif holding or target is None:
                    status = "watchdog"
                else:
                    kernel(*kargs, q_fb, x_fb, J)
                    dq = np.asarray(self.solver.step(q_fb.copy(), target - x_fb), dtype=float)
                    diag = getattr(self.solver, "diagnostics", None)
                    if dq.shape != (n,) or not np.isfinite(dq).all():
                        status = "non-finite"
                        self.solver.reset(q_fb.copy())
                    else:
                        if self.safety.singularity is not None:
                            scale, status = singularity_scale(robot, q_fb, J, dq,
                                                              *self.safety.singularity)
                            dq = dq * scale
                        q_new = np.empty(n)
                        limited, bound = limit_step(q_fb, dq, q_cmd, self.max_step, self.lo,
                                                    self.hi, q_new)
                        if bound and status == "ok":
                            status = "joint-bound"
                        limited = limited or bound
                        q_cmd = q_new
                arm.command(q_cmd)
                p1 = clock.perf()
                # 3. the arm lives one period on
                tip_p = arm.tip()
                x_meas = np.empty(m)
                kernel(*kargs, q_meas, x_meas, J_scratch)
                if tip_p is not None:
                    x_meas[self._rows] = self.task_map.position(tip_p)
                q_meas_seen = q_meas
                q_meas = np.asarray(arm.advance(T), dtype=float)
                arm_at = deadline + T
                p2 = clock.perf()
                # 4. log
                row[0], row[1] = deadline, now
                if sample is not None:
                    row[c_in] = (sample.t, *in_pose)
                if target is not None:
                    row[c_target] = target
                    row[ix["error"]] = math.dist(target[:n_pos], x_meas[:n_pos])
                row[c_q], row[c_qm], row[c_tip] = q_cmd, q_meas_seen, x_meas
                row[ix["compute_us"]] = (p1 - p0) * 1e6
                row[ix["jitter_us"]] = (now - deadline) * 1e6
                row[ix["arm_us"]] = (p2 - p1) * 1e6
                row[ix["input_us"]] = (p0 - p_in) * 1e6
                row[ix["watchdog"]], row[ix["estop"]] = float(holding), float(estop)
                row[ix["limit"]], row[ix["scale"]] = float(limited), scale
                row[ix["status"]] = STATUS_CODE[status]
                if diag:
                    row[ix["rho"]] = diag.get("rho_filtered", np.nan)
                    row[ix["oscillating"]] = diag.get("oscillating", np.nan)
                # 5. deadline accounting: skip what was missed, never burst
                end = clock.now() if clock.realtime else deadline
                skipped = max(0, math.floor((end - deadline) / T - 1e-9)) if end > deadline + T \
                    else 0
                row[ix["missed"]] = skipped
                k += 1 + skipped
                snap = {"t": deadline, "status": status, "target": target,
                        "q": q_cmd, "q_meas": q_meas_seen, "x": x_meas,
                        "tip": None if tip_p is None else tip_p, "error": row[ix["error"]],
                        "compute_us": row[ix["compute_us"]], "watchdog": holding,
                        "estop": estop, "rho": row[ix["rho"]],
                        "oscillating": row[ix["oscillating"]], "limit": limited,
                        "rate": self.rate, "cycles": rec.rows, "trips": self.watchdog.trips}
                with self._lock:
                    self._snapshot = snap
                    self._recent.append((now, row[ix["compute_us"]], row[ix["error"]]))
                if on_cycle is not None:
                    on_cycle(snap)
                deadline = t_base + k * T
        except KeyboardInterrupt:
            ending["interrupted"] = True
        except FuzzyarmError as exc:  # e.g. the simulated arm diverged: keep the log so far
            ending["fault"] = str(exc)
        finally:
            clock.stop()
        stop_time = deadline if duration is None else duration
        if arm_at < stop_time - 1e-12 and "fault" not in ending:
            q_meas = np.asarray(self.arm.advance(stop_time - arm_at), dtype=float)
        final_error = None
        if target is not None:
            tip_p = self.arm.tip()
            x_end = robot.fk(q_meas)
            if tip_p is not None:
                x_end[self._rows] = self.task_map.position(tip_p)
            final_error = float(np.linalg.norm(target[self._rows] - x_end[self._rows]))
        self.q_cmd, self.q_meas = q_cmd, q_meas
        meta = {**self.meta, "robot": robot.name, "rate": self._initial_rate,
                "realtime": bool(clock.realtime), "duration": duration,
                "feedback": self.feedback, "q0": self.q0.tolist(),
                "watchdog_timeout": self.watchdog.timeout,
                "watchdog_trips": self.watchdog.trips, "final_error": final_error, **counters,
                **ending}
        return rec.log(meta)

    def _retime(self, rate: float) -> None:
        """Loop rate [Hz] and what depends on it: period, per-cycle speed limit, the arm's
        setpoint interpolation."""
        self.rate, self.period = rate, 1.0 / rate
        speed = np.broadcast_to(np.asarray(self.safety.max_joint_speed, float), (self.robot.n,))
        self.max_step = speed * self.period
        self.arm.period = self.period

    def _warm_up(self) -> None:
        """Compile or load every numba kernel of a cycle before the clock starts."""
        q = self.q0.copy()
        self.solver.step(q.copy(), np.zeros(self.robot.m))
        self.solver.reset(q)
        J = self.robot.fk_jacobian(q)[1]
        if self.safety.singularity is not None:
            condition_number(J, self.robot)
        limit_step(q, q, q, self.max_step, self.lo, self.hi, q.copy())
        self.source.latest(0.0)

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
