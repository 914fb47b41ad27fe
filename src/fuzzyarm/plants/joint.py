"""Fast single-joint plant and its compiled closed loop (numba).

Each joint of SM² is a two-mass system (on by default, ``flexible=False`` makes it rigid):

- the motor/gear side: reflected rotor inertia ``rotor_inertia`` [kg·m²]; the joint friction
  (:mod:`fuzzyarm.friction.models`) and the drive torque act here, and by default the joint
  encoder measures here (SM²'s joint encoders sit at the drive, before the flexible boom),
  so the tracking error of the study is the motor-side error (``sensor="link"`` moves the
  encoder, and the error, behind the compliance);
- the link side: the boom + payload inertia ``inertia − rotor_inertia + payload·r²``, on
  which the residual gravity-compensation torque acts;
- a torsional spring–damper between them (harmonic-drive + boom compliance lumped at the
  joint), stiffness chosen so that the link's first natural frequency on a locked drive is
  ``flex_frequency`` Hz at the nominal payload, damping ratio ``flex_damping``.

Also: torque saturation at ±peak [N·m]; a computation/actuation delay of ``delay_cycles``
control cycles (the torque computed from the measurement at cycle k is applied from cycle
k + delay on); an incremental encoder with ``encoder_noise`` counts rms of seeded Gaussian
jitter before quantisation (velocity = filtered backward difference, so the velocity is noisy
too). Physics runs at ``physics_rate`` Hz, an integer multiple of the controller's
``control_rate`` Hz (zero-order hold between control cycles), symplectic Euler for the
spring, the friction step of :func:`~fuzzyarm.friction.models.friction_step` (implicit LuGre;
exact stops for the set-valued models).
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numba import njit

from fuzzyarm.friction import controllers as _controllers
from fuzzyarm.friction import models as _models
from fuzzyarm.friction.controllers import JointController, control_law
from fuzzyarm.friction.models import (
    SM2_PEAK_TORQUE,
    JointFriction,
    direction_multiplier,
    friction_step,
    load_multiplier,
    model_code,
)
from fuzzyarm.fuzzy import kernels as _kernels
from fuzzyarm.infra.checks import bounded, check_fields, one_of
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.jitcache import guard

#: log columns of :func:`simulate_joint` (one row per control cycle)
LOG_FIELDS = ("t", "q", "q_meas", "v", "v_meas", "tau", "friction", "gc", "q_link", "v_link")
#: payload [kg] at which ``flex_frequency`` holds (the structure's stiffness is fixed there)
NOMINAL_PAYLOAD = 2.0


@dataclass(frozen=True)
class JointPlant:
    """Joints 1–3 of SM² as independent single-joint plants (arrays of shape (n,)).

    Defaults match the MuJoCo arm (:mod:`fuzzyarm.plants.mujoco_arm`) between nodes N1 and
    N2: link inertia about each joint plus 0.5 kg·m² of reflected rotor inertia, and the
    tip's distance from each joint axis as payload radius.

    inertia [kg·m²] total (rotor + link) without payload; rotor_inertia [kg·m²] its
    motor/gear part; payload_radius [m]; peak_torque [N·m]; encoder_counts per revolution;
    encoder_noise [counts rms]; noise_seed; velocity_filter time constant [s]; payload [kg];
    friction_scale multiplies every friction level; flex_frequency [Hz] and flex_damping
    (ratio) of the joint/boom compliance, ``flexible`` switches it; delay_cycles (≥ 0) of
    computation/actuation delay; rates in Hz; ``sensor``: where the encoder (and the study's
    error) sits, "motor" (the drive side, SM²'s, default) or "link" (after the compliance).
    The default 5-kHz physics keeps every metric of the standard experiment within 2 % or
    one encoder count of the 10-kHz result (``tests/friction/test_friction_convergence.py``).

    PROPOSED values (not from the report): 3 Hz first mode — the light 1-m booms carry the
    payload 1.4–1.8 m out on a small harmonic drive; k = J_link·(2π·3 Hz)² ≈ 4.6 kN·m/rad on
    joint 1, within the range of small harmonic drives in series with a thin boom, and twice
    the tuner's 1.5-Hz servo-bandwidth limit; 2 % structural damping (bolted aluminium);
    one 2-ms control cycle of delay (read encoders, compute, write the DAC); 1 count rms
    encoder jitter (interpolation/electrical noise of a 2¹⁸-count encoder).
    """

    inertia: tuple = (6.9, 7.3, 2.85)
    rotor_inertia: tuple = (0.5, 0.5, 0.5)
    payload_radius: tuple = (1.81, 1.84, 1.38)
    peak_torque: tuple = SM2_PEAK_TORQUE
    friction: JointFriction = field(default_factory=JointFriction)
    encoder_counts: int = 2**18
    encoder_noise: float = bounded(1.0, at_least=0.0, unit="counts")
    noise_seed: int = 0
    velocity_filter: float = 0.005
    payload: float = bounded(NOMINAL_PAYLOAD, at_least=0.0, unit="kg")
    friction_scale: float = bounded(1.0, at_least=0.0)
    flexible: bool = True
    flex_frequency: float = bounded(3.0, above=0.0, unit="Hz")
    flex_damping: float = bounded(0.02, at_least=0.0, below=1.0)
    delay_cycles: int = bounded(1, integer=True, at_least=0, at_most=100)
    physics_rate: float = 5000.0
    control_rate: float = 500.0
    sensor: str = "motor"

    def __post_init__(self):
        check_fields(self, "plant")
        one_of(self.sensor, "sensor", ("motor", "link"), "plant")
        n = len(self.inertia)
        for name in ("payload_radius", "peak_torque", "rotor_inertia"):
            if len(getattr(self, name)) != n:
                raise InputError(f"plant: {name} needs {n} values")
        if self.friction.params.n < n:
            raise InputError(f"plant: friction defines {self.friction.params.n} joints, need {n}")
        substeps = self.physics_rate / self.control_rate
        if self.control_rate <= 0 or substeps < 1 or abs(substeps - round(substeps)) > 1e-9:
            raise InputError("plant: physics_rate must be an integer multiple of control_rate")
        if not all(0 < r < i for r, i in zip(self.rotor_inertia, self.inertia, strict=True)):
            raise InputError("plant: rotor_inertia must be > 0 and below the total inertia")
        if self.flexible and 2 * math.pi * max(self.natural_frequency(j) for j in range(n)) \
                / self.physics_rate > 0.2:
            raise InputError("plant: physics_rate too low for the flexible mode "
                             "(need > 30 steps per period)")

    @property
    def n(self) -> int:
        return len(self.inertia)

    @property
    def sensed_index(self) -> int:
        """Index of the encoder's position in the physics state (0 motor, 4 link)."""
        return 4 if self.sensor == "link" and self.flexible else 0

    @property
    def substeps(self) -> int:
        return round(self.physics_rate / self.control_rate)

    def joint_inertia(self, j: int) -> float:
        """Total inertia of joint j (0-based) including the payload [kg·m²]."""
        return self.inertia[j] + self.payload * self.payload_radius[j] ** 2

    def link_inertia(self, j: int, payload: float | None = None) -> float:
        """Link-side inertia of joint j (boom + payload) [kg·m²]."""
        payload = self.payload if payload is None else payload
        return self.inertia[j] - self.rotor_inertia[j] + payload * self.payload_radius[j] ** 2

    def stiffness(self, j: int) -> float:
        """Torsional stiffness of joint j [N·m/rad]: flex_frequency on a locked drive at the
        nominal payload (fixed by the structure, so another payload shifts the mode)."""
        return self.link_inertia(j, NOMINAL_PAYLOAD) * (2 * math.pi * self.flex_frequency) ** 2

    def spring_damping(self, j: int) -> float:
        """Damping of the joint's spring [N·m·s/rad] (ratio flex_damping on a locked drive)."""
        return 2 * self.flex_damping * math.sqrt(self.stiffness(j) * self.link_inertia(j))

    def natural_frequency(self, j: int, locked: bool = False) -> float:
        """Undamped two-mass mode of joint j [Hz]: free drive (default) or locked drive."""
        k, jl, jm = self.stiffness(j), self.link_inertia(j), self.rotor_inertia[j]
        w2 = k / jl if locked else k * (1 / jm + 1 / jl)
        return math.sqrt(w2) / (2 * math.pi)

    def with_(self, **changes) -> JointPlant:
        return replace(self, **changes)

    def drive(self, joint: int) -> np.ndarray:
        """Packed mechanics of one joint for the numba kernels: [J_motor, J_link, k, c,
        flexible] (rigid: J_motor = total inertia)."""
        if not self.flexible:
            return np.array([self.joint_inertia(joint), 0.0, 0.0, 0.0, 0.0])
        return np.array([self.rotor_inertia[joint], self.link_inertia(joint),
                         self.stiffness(joint), self.spring_damping(joint), 1.0])


@njit(cache=True)
def _physics_step(model, fp, var, gc, mech, payload, h, tau, st):
    """Advance one joint by h [s] under the motor torque tau [N·m].

    st (in place): [q_motor, v_motor, z, hyst, q_link, v_link]; mech from
    :meth:`JointPlant.drive`. Returns (friction torque, GC residual torque) [N·m].
    """
    q, v, z, hyst, ql, vl = st[0], st[1], st[2], st[3], st[4], st[5]
    flexible = mech[4] == 1.0
    if not flexible:
        ql = q
    tgc = gc[0] + gc[1] * (ql - gc[2]) - gc[3] * hyst
    if flexible:  # spring torque on the link (symplectic Euler), friction on the motor side
        ts = mech[2] * (q - ql) + mech[3] * (v - vl)
        drive = tau - ts
    else:
        ts = 0.0
        drive = tau + tgc
    v_new, z, f, v_mean = friction_step(model, fp, load_multiplier(var, q, payload),
                                        direction_multiplier(var, v, drive), mech[0], v, z,
                                        drive, h)
    q_old_link = ql
    q += h * v_mean
    if flexible:
        vl += h * (ts + tgc) / mech[1]
        ql += h * vl
    else:
        vl, ql = v_new, q
    hyst += (ql - q_old_link) / gc[4]
    hyst = min(1.0, max(-1.0, hyst))
    st[0], st[1], st[2], st[3], st[4], st[5] = q, v_new, z, hyst, ql, vl
    return f, tgc


@njit(cache=True)
def _closed_loop(model, fp, var, gc, mech, peak, q_res, v_filter, payload, h, substeps,
                 q_ref, v_ref, a_ref, noise, delay, sensed, st, kind, cp, g0, g1, tab, state,
                 k0, meas, pending, log):
    """Run one joint: control at every row of q_ref (period substeps·h), physics in between;
    the rows are cycles k0, k0 + 1, … of a run (a run may go in pieces).

    sensed: the index in ``st`` the encoder reads (0 motor side, 4 link side).
    noise: encoder jitter [rad] per cycle; delay: cycles between computing and applying a
    torque; st: physics state (see :func:`_physics_step`), meas: [measured q [rad], its
    filtered velocity [rad/s]], pending: the ring buffer of commanded torques (delay + 1)
    [N·m] — all three updated in place (start a run with meas and pending zero). log rows:
    t, q, q_meas, v, v_meas, tau (commanded, saturated), mean friction, mean GC torque,
    q_link, v_link.
    """
    dt = h * substeps
    alpha = dt / (v_filter + dt)
    for i in range(q_ref.shape[0]):
        k = k0 + i
        q_new_meas = np.round((st[sensed] + noise[i]) / q_res) * q_res
        meas[1] += alpha * ((q_new_meas - meas[0]) / dt - meas[1]) if k > 0 else 0.0
        meas[0] = q_new_meas
        tau = control_law(kind, cp, g0, g1, tab, state, q_ref[i] - meas[0], meas[1], v_ref[i],
                          a_ref[i], dt)
        tau = min(peak, max(-peak, tau))
        pending[k % (delay + 1)] = tau
        applied = pending[(k + 1) % (delay + 1)] if k >= delay else 0.0
        f_sum, g_sum = 0.0, 0.0
        for _ in range(substeps):
            f, tgc = _physics_step(model, fp, var, gc, mech, payload, h, applied, st)
            f_sum += f
            g_sum += tgc
        log[i, 0] = k * dt
        log[i, 1] = st[0]
        log[i, 2] = meas[0]
        log[i, 3] = st[1]
        log[i, 4] = meas[1]
        log[i, 5] = tau
        log[i, 6] = f_sum / substeps
        log[i, 7] = g_sum / substeps
        log[i, 8] = st[4]
        log[i, 9] = st[5]


#: source files whose njit code each cached kernel here inlines (see fuzzyarm.infra.jitcache)
_PHYSICS_SOURCES = (Path(_models.__file__),)
_LOOP_SOURCES = (*_PHYSICS_SOURCES, Path(_controllers.__file__), Path(_kernels.__file__))
guard(_physics_step, _PHYSICS_SOURCES)
guard(_closed_loop, _LOOP_SOURCES)


def _initial_state(plant: JointPlant, joint: int, q0: float, hyst0: float) -> np.ndarray:
    """At rest at q0 with the spring pre-loaded by the GC residual (no start transient)."""
    ql = q0
    if plant.flexible:
        g = plant.friction.gravity.as_array()[joint]
        k = plant.stiffness(joint)
        for _ in range(3):  # fixed point of k·(ql − q0) = τ_gc(ql)
            ql = q0 + (g[0] + g[1] * (ql - g[2]) - g[3] * hyst0) / k
    return np.array([q0, 0.0, 0.0, hyst0, ql, 0.0])


def _loop_with(law):
    """:func:`_closed_loop` calling ``law`` (an njit function with ``control_law``'s signature,
    e.g. exported C through ctypes: :func:`fuzzyarm.deploy.law.numba_law`) in place of
    ``control_law``: the same code with that one name rebound; compiled per law, not cached."""
    loop = _closed_loop.py_func
    rebound = types.FunctionType(loop.__code__, {**loop.__globals__, "control_law": law},
                                 loop.__name__)
    return njit(rebound)


def simulate_joint(plant: JointPlant, joint: int, controller: JointController,
                   q_ref: np.ndarray, v_ref: np.ndarray, a_ref: np.ndarray,
                   q0: float | None = None, hyst0: float = 0.0,
                   law=None) -> dict[str, np.ndarray]:
    """Closed-loop run of joint ``joint`` (0-based) along a reference sampled at the control rate.

    q_ref [rad], v_ref [rad/s], a_ref [rad/s²]: arrays of equal length (one per control
    cycle); q0 initial position [rad] (default q_ref[0], at rest); hyst0 ∈ [−1, 1] initial
    GC direction memory (−1 after a motion in −q). Returns a dict of arrays named by
    :data:`LOG_FIELDS` (q/q_meas [rad], v [rad/s], torques [N·m]).
    The controller is reset first and keeps its final state. ``law``: another control law in
    place of the numba one (see :func:`_loop_with`); the controller still supplies its state.
    """
    q_ref, v_ref, a_ref = (np.ascontiguousarray(a, dtype=float) for a in (q_ref, v_ref, a_ref))
    if not (q_ref.shape == v_ref.shape == a_ref.shape) or q_ref.ndim != 1:
        raise InputError("simulate_joint: q_ref, v_ref, a_ref must be 1-D of equal length")
    if not (np.all(np.isfinite(q_ref)) and np.all(np.isfinite(v_ref))
            and np.all(np.isfinite(a_ref))):
        raise InputError("simulate_joint: reference contains NaN/inf")
    if not 0 <= joint < plant.n:
        raise InputError(f"simulate_joint: joint index {joint} outside 0..{plant.n - 1}")
    servo = JointServo(plant, joint, controller, float(q_ref[0] if q0 is None else q0), hyst0,
                       law)
    log = servo.run(q_ref, v_ref, a_ref)
    return {name: log[:, i].copy() for i, name in enumerate(LOG_FIELDS)}


class JointServo:
    """Joint ``joint`` (0-based) of ``plant`` under ``controller``, run a block of control
    cycles at a time: a run in blocks is the run in one piece (same arithmetic, same encoder
    jitter stream). Starts at rest at q0 [rad] (GC direction memory hyst0 ∈ [−1, 1]) with the
    controller reset; ``cycles`` counts the control cycles run. ``law``: another control law in
    place of the numba one (:func:`_loop_with`); the controller still supplies its state."""

    def __init__(self, plant: JointPlant, joint: int, controller: JointController, q0: float,
                 hyst0: float = 0.0, law=None) -> None:
        fr = plant.friction
        params = fr.params.scaled(plant.friction_scale)
        q_res = 2 * np.pi / plant.encoder_counts
        self._physics = (model_code(params.model), params.as_array()[joint],
                         fr.variation.as_array()[joint], fr.gravity.as_array()[joint],
                         plant.drive(joint), float(plant.peak_torque[joint]), q_res,
                         plant.velocity_filter, plant.payload, 1.0 / plant.physics_rate,
                         plant.substeps)
        self._delay, self._sensed = plant.delay_cycles, plant.sensed_index
        self._rng = np.random.default_rng((plant.noise_seed, joint))
        self._sigma = plant.encoder_noise * q_res
        self.controller = controller
        controller.reset()
        self.state = _initial_state(plant, joint, float(q0), float(hyst0))
        """Physics state [q_motor, v_motor, z, hyst, q_link, v_link] (rad, rad/s)."""
        self.meas = np.zeros(2)
        """[measured angle [rad], its filtered velocity [rad/s]] of the last cycle."""
        self._pending = np.zeros(plant.delay_cycles + 1)
        self._loop = _closed_loop if law is None else _loop_with(law)
        self.cycles = 0

    def run(self, q_ref: np.ndarray, v_ref: np.ndarray, a_ref: np.ndarray) -> np.ndarray:
        """The next len(q_ref) cycles along the reference [rad, rad/s, rad/s²]; their log rows
        (columns :data:`LOG_FIELDS`)."""
        noise = self._rng.normal(0.0, self._sigma, len(q_ref))
        log = np.zeros((len(q_ref), len(LOG_FIELDS)))
        c = self.controller
        self._loop(*self._physics, q_ref, v_ref, a_ref, noise, self._delay, self._sensed,
                   self.state, c.kind, c.params, c.grid0, c.grid1, c.table, c.state,
                   self.cycles, self.meas, self._pending, log)
        self.cycles += len(q_ref)
        return log


@njit(cache=True)
def _open_loop(model, fp, var, gc, mech, payload, h, tau, st, out):
    for k in range(tau.shape[0]):
        f, _ = _physics_step(model, fp, var, gc, mech, payload, h, tau[k], st)
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = st[0], st[1], st[2], f
        out[k, 4], out[k, 5] = st[4], st[5]


guard(_open_loop, _PHYSICS_SOURCES)


def open_loop(plant: JointPlant, joint: int, tau: np.ndarray, v0: float = 0.0,
              q0: float = 0.0, deflection: float = 0.0) -> dict[str, np.ndarray]:
    """Apply a torque sequence [N·m] (one value per physics step) to the motor side of one
    joint, no controller. Both sides start at velocity v0 [rad/s]; the link starts at
    q0 + deflection [rad] (flexible plant), the drive at q0.

    Returns q, v (motor side) [rad, rad/s], z (LuGre bristle state [rad]), friction [N·m],
    q_link, v_link per step (rigid plant: link = motor).
    """
    tau = np.ascontiguousarray(tau, dtype=float)
    if not np.all(np.isfinite(tau)):
        raise InputError("open_loop: torque sequence contains NaN/inf")
    fr = plant.friction
    params = fr.params.scaled(plant.friction_scale)
    out = np.zeros((len(tau), 6))
    ql = q0 + deflection if plant.flexible else q0
    st = np.array([float(q0), float(v0), 0.0, 0.0, float(ql), float(v0)])
    _open_loop(model_code(params.model), params.as_array()[joint],
               fr.variation.as_array()[joint], fr.gravity.as_array()[joint],
               plant.drive(joint), plant.payload, 1.0 / plant.physics_rate, tau, st, out)
    return {"q": out[:, 0], "v": out[:, 1], "z": out[:, 2], "friction": out[:, 3],
            "q_link": out[:, 4], "v_link": out[:, 5]}
