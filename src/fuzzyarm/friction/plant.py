"""Fast single-joint plant and its compiled closed loop (numba).

Each joint is an independent rigid body: inertia J [kg·m²] (plus payload·r² for a payload
[kg] at r [m]), friction (:mod:`fuzzyarm.friction.models`), residual gravity-compensation
torque, torque saturation at ±peak [N·m] and an incremental encoder (quantised position,
velocity = filtered backward difference). Physics runs at ``physics_rate`` Hz, an integer
multiple of the controller's ``control_rate`` Hz (zero-order hold between control cycles).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numba import njit

from fuzzyarm.errors import InputError
from fuzzyarm.friction.controllers import JointController, control_law
from fuzzyarm.friction.models import (
    SM2_PEAK_TORQUE,
    JointFriction,
    direction_multiplier,
    friction_step,
    load_multiplier,
    model_code,
)

#: log columns of :func:`simulate_joint` (one row per control cycle)
LOG_FIELDS = ("t", "q", "q_meas", "v", "v_meas", "tau", "friction", "gc")


@dataclass(frozen=True)
class JointPlant:
    """Joints 1–3 of SM² as independent single-joint plants (arrays of shape (n,)).

    Defaults match the MuJoCo arm (:mod:`fuzzyarm.friction.mujoco_arm`) between nodes N1 and
    N2: link inertia about each joint plus about 0.5 kg·m² of reflected rotor inertia, and the
    tip's distance from each joint axis as payload radius.

    inertia [kg·m²] without payload; payload_radius [m]; peak_torque [N·m];
    encoder_counts per revolution; velocity_filter time constant [s]; payload [kg];
    friction_scale multiplies every friction level; rates in Hz.
    """

    inertia: tuple = (6.9, 7.3, 2.85)
    payload_radius: tuple = (1.81, 1.84, 1.38)
    peak_torque: tuple = SM2_PEAK_TORQUE
    friction: JointFriction = field(default_factory=JointFriction)
    encoder_counts: int = 2**18
    velocity_filter: float = 0.005
    payload: float = 2.0
    friction_scale: float = 1.0
    physics_rate: float = 5000.0
    control_rate: float = 500.0

    def __post_init__(self):
        n = len(self.inertia)
        for name in ("payload_radius", "peak_torque"):
            if len(getattr(self, name)) != n:
                raise InputError(f"plant: {name} needs {n} values")
        if self.friction.params.n < n:
            raise InputError(f"plant: friction defines {self.friction.params.n} joints, need {n}")
        substeps = self.physics_rate / self.control_rate
        if self.control_rate <= 0 or substeps < 1 or abs(substeps - round(substeps)) > 1e-9:
            raise InputError("plant: physics_rate must be an integer multiple of control_rate")
        if not (np.isfinite(self.payload) and self.payload >= 0):
            raise InputError(f"plant: payload must be >= 0 kg, got {self.payload}")
        if not (np.isfinite(self.friction_scale) and self.friction_scale >= 0):
            raise InputError(f"plant: friction scale must be >= 0, got {self.friction_scale}")

    @property
    def n(self) -> int:
        return len(self.inertia)

    @property
    def substeps(self) -> int:
        return round(self.physics_rate / self.control_rate)

    def joint_inertia(self, j: int) -> float:
        """Inertia of joint j (0-based) including the payload [kg·m²]."""
        return self.inertia[j] + self.payload * self.payload_radius[j] ** 2

    def with_(self, **changes) -> JointPlant:
        return replace(self, **changes)


@njit(cache=True)
def _closed_loop(model, fp, var, gc, inertia, peak, q_res, v_filter, payload, h, substeps,
                 q_ref, v_ref, a_ref, q0, hyst0, kind, cp, g0, g1, tab, state, log):
    """Run one joint: control at every row of q_ref (period substeps·h), physics in between.

    log rows: t, q, q_meas, v, v_meas, tau (applied, saturated), mean friction, mean GC torque.
    """
    dt = h * substeps
    q, v, z, hyst = q0, 0.0, 0.0, hyst0
    q_meas = np.round(q / q_res) * q_res
    v_meas = 0.0
    alpha = dt / (v_filter + dt)
    for k in range(q_ref.shape[0]):
        q_new_meas = np.round(q / q_res) * q_res
        v_meas += alpha * ((q_new_meas - q_meas) / dt - v_meas) if k > 0 else 0.0
        q_meas = q_new_meas
        tau = control_law(kind, cp, g0, g1, tab, state, q_ref[k] - q_meas, v_meas, v_ref[k],
                          a_ref[k], dt)
        if tau > peak:
            tau = peak
        elif tau < -peak:
            tau = -peak
        f_sum, g_sum = 0.0, 0.0
        load = load_multiplier(var, q, payload)  # configuration changes little in one cycle
        for _ in range(substeps):
            tgc = gc[0] + gc[1] * (q - gc[2]) - gc[3] * hyst
            mult = load * direction_multiplier(var, v, tau + tgc)
            v_new, z, f = friction_step(model, fp, mult, inertia, v, z, tau + tgc, h)
            dq = h * v_new
            q += dq
            v = v_new
            hyst += dq / gc[4]
            if hyst > 1.0:
                hyst = 1.0
            elif hyst < -1.0:
                hyst = -1.0
            f_sum += f
            g_sum += tgc
        log[k, 0] = k * dt
        log[k, 1] = q
        log[k, 2] = q_meas
        log[k, 3] = v
        log[k, 4] = v_meas
        log[k, 5] = tau
        log[k, 6] = f_sum / substeps
        log[k, 7] = g_sum / substeps


def simulate_joint(plant: JointPlant, joint: int, controller: JointController,
                   q_ref: np.ndarray, v_ref: np.ndarray, a_ref: np.ndarray,
                   q0: float | None = None, hyst0: float = 0.0) -> dict[str, np.ndarray]:
    """Closed-loop run of joint ``joint`` (0-based) along a reference sampled at the control rate.

    q_ref [rad], v_ref [rad/s], a_ref [rad/s²]: arrays of equal length (one per control
    cycle); q0 initial position [rad] (default q_ref[0], at rest); hyst0 ∈ [−1, 1] initial
    GC direction memory (−1 after a motion in −q). Returns a dict of arrays named by
    :data:`LOG_FIELDS` (q/q_meas [rad], v [rad/s], torques [N·m]).
    The controller is reset first and keeps its final state.
    """
    q_ref, v_ref, a_ref = (np.ascontiguousarray(a, dtype=float) for a in (q_ref, v_ref, a_ref))
    if not (q_ref.shape == v_ref.shape == a_ref.shape) or q_ref.ndim != 1:
        raise InputError("simulate_joint: q_ref, v_ref, a_ref must be 1-D of equal length")
    if not (np.all(np.isfinite(q_ref)) and np.all(np.isfinite(v_ref))
            and np.all(np.isfinite(a_ref))):
        raise InputError("simulate_joint: reference contains NaN/inf")
    if not 0 <= joint < plant.n:
        raise InputError(f"simulate_joint: joint index {joint} outside 0..{plant.n - 1}")
    fr = plant.friction
    params = fr.params.scaled(plant.friction_scale)
    controller.reset()
    log = np.zeros((len(q_ref), len(LOG_FIELDS)))
    _closed_loop(model_code(params.model), params.as_array()[joint],
                 fr.variation.as_array()[joint], fr.gravity.as_array()[joint],
                 plant.joint_inertia(joint), float(plant.peak_torque[joint]),
                 2 * np.pi / plant.encoder_counts, plant.velocity_filter, plant.payload,
                 1.0 / plant.physics_rate, plant.substeps, q_ref, v_ref, a_ref,
                 float(q_ref[0] if q0 is None else q0), float(hyst0), controller.kind,
                 controller.params, controller.grid0, controller.grid1, controller.table,
                 controller.state, log)
    return {name: log[:, i].copy() for i, name in enumerate(LOG_FIELDS)}


@njit(cache=True)
def _open_loop(model, fp, var, gc, inertia, payload, h, tau, q0, v0, out):
    q, v, z, hyst = q0, v0, 0.0, 0.0
    for k in range(tau.shape[0]):
        tgc = gc[0] + gc[1] * (q - gc[2]) - gc[3] * hyst
        mult = load_multiplier(var, q, payload) * direction_multiplier(var, v, tau[k] + tgc)
        v, z, f = friction_step(model, fp, mult, inertia, v, z, tau[k] + tgc, h)
        q += h * v
        hyst = min(1.0, max(-1.0, hyst + h * v / gc[4]))
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = q, v, z, f


def open_loop(plant: JointPlant, joint: int, tau: np.ndarray, v0: float = 0.0,
              q0: float = 0.0) -> dict[str, np.ndarray]:
    """Apply a torque sequence [N·m] (one value per physics step) to one joint, no controller.

    Returns q [rad], v [rad/s], z (LuGre bristle state [rad]) and friction [N·m] per step.
    """
    tau = np.ascontiguousarray(tau, dtype=float)
    fr = plant.friction
    params = fr.params.scaled(plant.friction_scale)
    out = np.zeros((len(tau), 4))
    _open_loop(model_code(params.model), params.as_array()[joint],
               fr.variation.as_array()[joint], fr.gravity.as_array()[joint],
               plant.joint_inertia(joint), plant.payload, 1.0 / plant.physics_rate, tau,
               float(q0), float(v0), out)
    return {"q": out[:, 0], "v": out[:, 1], "z": out[:, 2], "friction": out[:, 3]}
