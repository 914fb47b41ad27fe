"""The SM² arm as a MuJoCo rigid-body model, built programmatically from the ``sm2`` DH table.

Joints 1–3 are driven by the controllers under test; joints 4–7 are either held (welded at
their start angles, ``driven=3``) or all seven are hinges (``driven=7``: joints 4–7 then follow
their references with a friction-free PD servo). Each physics step applies, through
``qfrc_applied``: the held command torque, LuGre friction of the driven joints (explicit
closed-form bristle update, the same parameters as the joint plant), and the residual
gravity-compensation (GC) error. Gravity itself is zero (the GC carries the arm). The GC
residual is a Cartesian force at the tip [N]: active in x-y (small, dragging behind the last
motion direction) and passive in z (counterweight spring error about the support height plus
pulley drag), F = (−g_xy·h_x, −g_xy·h_y, −k_z·(z − z_s) − g_z·h_z), h ∈ [−1, 1] play-type
direction memories (SPEC §6.1).

The joint plant's one-cycle computation delay and seeded encoder jitter
(``JointPlant.delay_cycles``, ``encoder_noise``, ``noise_seed``) apply here too. What
differs: the drive is rigid (rotor inertia as ``armature`` on the joint itself, no
motor–link spring), so the joint plant's two-mass joint compliance is absent; the booms'
flexibility is available only as the optional lumped mid-link hinges below.

Optional lumped flexibility: links 2 and 3 each get a passive mid-link hinge with stiffness
[N·m/rad] and damping [N·m·s/rad] about the pitch axis. Lengths come in inches from the DH
table and are converted to metres; the rotor inertia of each driven joint (``armature``) is
set so that the joint's inertia at the start pose equals the single-joint plant's lumped
inertia, so the controllers tuned on that plant see the same joint.

MuJoCo is an optional dependency (extra ``sim``), imported when a model is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from fuzzyarm.friction import models as _models
from fuzzyarm.friction.models import (
    direction_multiplier,
    load_multiplier,
    lugre_force,
)
from fuzzyarm.infra.checks import bounded, check_fields, number, one_of
from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.infra.jitcache import guard
from fuzzyarm.infra.optional import require
from fuzzyarm.plants.joint import JointPlant

INCH = 0.0254
"""One inch [m]: the kinematic models are in inches, MuJoCo in metres."""
#: SM²'s joint angles [rad] at truss nodes N1 and N2 (the ``sm2`` model; joint 1 makes the
#: major motion, θ4 and θ5 keep the tool orientation α, β constant). N1 is the arm's default
#: start pose, where its rotor inertias are calibrated; the standard experiment of the
#: friction study moves between the two.
Q_N1 = (-0.35, 0.60, -1.40, 0.50, 0.0, 0.0, 0.0)
Q_N2 = (0.35, 0.65, -1.50, 0.55, -0.70, 0.0, 0.0)


def _mujoco():
    return require("mujoco", "sim", "the MuJoCo arm")


@dataclass(frozen=True)
class ArmConfig:
    """The MuJoCo SM² arm: the joint plant's drive parameters plus the arm's own.

    joint: friction, payload [kg], friction scale, lumped inertias, peak torques, encoder,
    velocity filter and control rate (a :class:`JointPlant`); driven: 3 or 7 hinges;
    link_mass [kg] per link; flexible: mid-link spring–damper in links 2 and 3
    (flex_stiffness [N·m/rad], flex_damping [N·m·s/rad]); GC residual: gc_xy [N],
    gc_z_stiffness [N/m], gc_z_drag [N], gc_play [m]; physics_rate [Hz]. Wrist joints 4–7
    (driven=7, friction-free): rotor inertia ``wrist_armature`` [kg·m²] each and a PID servo
    with three closed-loop poles at ``wrist_bandwidth`` Hz (PROPOSED: small harmonic drives,
    a servo stiff enough to hold the wrist against the GC residual while the booms move).
    """

    joint: JointPlant = field(default_factory=JointPlant)
    driven: int = 3
    link_mass: tuple = (1.0, 1.5, 1.5, 0.5, 0.3, 0.3, 0.4)
    flexible: bool = False
    flex_stiffness: float = 4000.0
    flex_damping: float = 20.0
    gc_xy: float = 1.0
    gc_z_stiffness: float = 20.0
    gc_z_drag: float = 3.0
    gc_play: float = 0.0127
    physics_rate: float = bounded(2000.0, at_least=1000.0, unit="Hz")
    wrist_armature: float = bounded(0.05, at_least=0.0, unit="kg·m²")
    wrist_bandwidth: float = 5.0

    def __post_init__(self):
        one_of(self.driven, "driven", (3, 7), "MuJoCo arm")
        check_fields(self, "MuJoCo arm")
        number(self.wrist_bandwidth, "wrist_bandwidth", "MuJoCo arm", above=0.0,
               at_most=self.joint.control_rate / 20, unit="Hz")
        if self.joint.friction.params.model != "lugre":
            raise InputError("MuJoCo arm: only the 'lugre' friction model (smooth) can be "
                             "applied as an external force; use the joint plant for "
                             f"{self.joint.friction.params.model!r}")
        substeps = self.physics_rate / self.joint.control_rate
        if abs(substeps - round(substeps)) > 1e-9:
            raise InputError("MuJoCo arm: physics_rate must be an integer multiple of the "
                             "control rate")


def _rot(axis: str, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _quat(r: np.ndarray) -> str:
    """Rotation matrix → MuJoCo quaternion text (w x y z)."""
    w = np.sqrt(max(0.0, 1 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    if w > 1e-6:
        x, y, z = (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), \
            (r[1, 0] - r[0, 1]) / (4 * w)
    else:  # 180° rotation
        x = np.sqrt(max(0.0, 1 + r[0, 0] - r[1, 1] - r[2, 2])) / 2
        y = (r[0, 1] + r[1, 0]) / (4 * x) if x > 1e-6 else np.sqrt(max(0.0, (1 + r[1, 1]) / 2))
        z = (r[0, 2] + r[2, 0]) / (4 * x) if x > 1e-6 else 0.0
    return f"{w:.12g} {x:.12g} {y:.12g} {z:.12g}"


def build_mjcf(config: ArmConfig, q_start: np.ndarray) -> str:
    """MJCF text of the arm: joint i rotates about z of DH frame i−1 (standard DH)."""
    from fuzzyarm.kinematics import preset

    dh = np.asarray(preset("sm2").dh, dtype=float)  # rows (θ_off, d [in], a [in], α)
    if len(q_start) != len(dh):
        raise DefinitionError(f"MuJoCo arm: q_start needs {len(dh)} values")
    lines, closing = [], []
    for i, (off, d, a, alpha) in enumerate(dh):
        d, a = d * INCH, a * INCH
        hinge = i < config.driven
        # body i sits at DH frame i-1; a held joint's angle is folded into its placement
        rot = np.eye(3) if hinge else _rot("z", q_start[i])
        lines.append(f'<body name="link{i + 1}" pos="0 0 0" quat="{_quat(rot)}">')
        closing.append("</body>")
        if hinge:
            lines.append(f'<joint name="j{i + 1}" type="hinge" axis="0 0 1"/>')
        tip = _rot("z", off) @ np.array([a, 0.0, 0.0]) + np.array([0.0, 0.0, d])
        mass = config.link_mass[i]
        flex = config.flexible and i in (1, 2) and d == 0 and off == 0
        seg = tip / 2 if flex else tip
        if np.linalg.norm(seg) > 1e-6:
            lines.append(f'<geom type="capsule" fromto="0 0 0 {seg[0]:.9g} {seg[1]:.9g} '
                         f'{seg[2]:.9g}" size="0.02" mass="{mass / (2 if flex else 1):.9g}"/>')
        else:
            lines.append(f'<geom type="sphere" size="0.02" mass="{mass:.9g}"/>')
        if flex:
            lines.append(f'<body name="flex{i + 1}" pos="{seg[0]:.9g} {seg[1]:.9g} 0">')
            closing.append("</body>")
            lines.append(f'<joint name="flex{i + 1}" type="hinge" axis="0 0 1" '
                         f'stiffness="{config.flex_stiffness}" damping="{config.flex_damping}"/>')
            lines.append(f'<geom type="capsule" fromto="0 0 0 {seg[0]:.9g} {seg[1]:.9g} 0" '
                         f'size="0.02" mass="{mass / 2:.9g}"/>')
        place = (_rot("z", off) @ _rot("x", alpha))
        lines.append(f'<body name="frame{i + 1}" pos="{seg[0]:.9g} {seg[1]:.9g} {seg[2]:.9g}" '
                     f'quat="{_quat(place)}">')
        closing.append("</body>")
    lines.append(f'<body name="tip"><geom type="sphere" size="0.03" '
                 f'mass="{max(config.joint.payload, 1e-3):.9g}"/><site name="tcp"/></body>')
    body = "\n".join(lines + closing[::-1])
    return (f'<mujoco model="sm2"><option timestep="{1.0 / config.physics_rate:.9g}" '
            f'gravity="0 0 0" integrator="implicitfast"/><worldbody>\n{body}\n'
            f"</worldbody></mujoco>")


@njit(cache=True)
def _apply_friction(fp, var, qvel, qpos, driven, positions, z, drive, payload, h, fric, held,
                    qfrc_applied):
    """One physics step's applied forces: LuGre friction ``fric`` [N·m] of the driven joints
    (rows of fp/var; bristle states z updated in place), then ``held`` with the driven joints'
    entries replaced by ``drive`` minus their friction, written into MuJoCo's
    ``qfrc_applied``."""
    for j in range(driven.shape[0]):
        v = qvel[driven[j]]
        z[j], fric[j] = lugre_force(fp[j], load_multiplier(var[j], qpos[positions[j]], payload),
                                    direction_multiplier(var[j], v, drive[j]), v, z[j], h)
    qfrc_applied[:] = held
    for j in range(driven.shape[0]):
        qfrc_applied[driven[j]] = drive[j] - fric[j]


guard(_apply_friction, [Path(_models.__file__)])


class MujocoArm:
    """A built arm: ``run(controllers, reference)`` simulates one experiment direction."""

    def __init__(self, config: ArmConfig = ArmConfig(), q_start=None):
        mujoco = _mujoco()
        self.config = config
        self.q_start = np.asarray(Q_N1 if q_start is None else q_start, dtype=float)
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(config, self.q_start))
        self.data = mujoco.MjData(self.model)
        self.dof = [self.model.joint(f"j{i + 1}").dofadr[0] for i in range(config.driven)]
        self.qpos = [self.model.joint(f"j{i + 1}").qposadr[0] for i in range(config.driven)]
        self.tip = self.model.body("tip").id
        self._calibrate_armature()

    def _calibrate_armature(self) -> None:
        """Rotor inertia of joints 1–3 so that M_jj at the start pose equals the lumped joint
        inertia; the wrist joints get ``wrist_armature``."""
        mujoco = _mujoco()
        plant = self.config.joint
        for d in self.dof[3:]:
            self.model.dof_armature[d] = self.config.wrist_armature
        self.reset(self.q_start)
        full = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, full)
        for j in range(3):
            target = plant.joint_inertia(j)
            self.model.dof_armature[self.dof[j]] = max(0.0, target - full[self.dof[j],
                                                                         self.dof[j]])

    def reset(self, q: np.ndarray) -> None:
        """At rest at joint angles q [rad] (driven joints, in order)."""
        mujoco = _mujoco()
        mujoco.mj_resetData(self.model, self.data)
        for k, adr in enumerate(self.qpos):
            self.data.qpos[adr] = q[k]
        mujoco.mj_forward(self.model, self.data)

    def inertia(self) -> np.ndarray:
        """Diagonal joint inertias (with armature) of the driven joints at the current pose
    [kg·m²]."""
        mujoco = _mujoco()
        full = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, full)
        return np.array([full[d, d] for d in self.dof])

    def run(self, controllers, q_ref: np.ndarray, v_ref: np.ndarray, a_ref: np.ndarray,
            hyst0: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Closed loop along a reference sampled at the control rate (rows: cycles, columns:
        joints 1..7 [rad, rad/s, rad/s²]). ``controllers``: one JointController per joint 1–3.

        Returns arrays t [s], q [rad] (cycles × driven), tau [N·m] (cycles × 3), tip [m].
        """
        servo = ArmServo(self, controllers, q_ref[0], hyst0)
        n_cycles = len(q_ref)
        log_q = np.zeros((n_cycles, self.config.driven))
        log_tau = np.zeros((n_cycles, 3))
        log_tip = np.zeros((n_cycles, 3))
        for k in range(n_cycles):
            servo.cycle(q_ref[k], v_ref[k], a_ref[k])
            log_q[k], log_tau[k], log_tip[k] = servo.q, servo.tau, servo.tip
        if not np.all(np.isfinite(log_q)):
            raise InputError("MuJoCo arm: simulation diverged (NaN)")
        return {"t": np.arange(n_cycles) * servo.dt, "q": log_q, "tau": log_tau, "tip": log_tip}

    def _servo_gains(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """PID gains (kp, kd, ki) of the wrist servo (driven=7): three coincident closed-loop
        poles at ``wrist_bandwidth`` Hz on each joint's effective inertia 1/(M⁻¹)_jj at the
        current pose (the coupled arm is lighter than M_jj suggests), wrist armature
        included: kp = 3Jω², kd = 3Jω, ki = Jω³."""
        mujoco = _mujoco()
        full = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, full)
        inverse = np.linalg.inv(full)
        m = np.array([1.0 / inverse[d, d] for d in self.dof[3:]])
        w = 2 * np.pi * self.config.wrist_bandwidth
        return 3 * m * w**2, 3 * m * w, m * w**3


class ArmServo:
    """The arm's joint servos run one control cycle at a time (batch runs and teleoperation).

    Starts at rest at ``q0`` [rad] (one value per driven joint; longer vectors are cut) with
    the controllers reset; ``hyst0`` ∈ [−1, 1]³ is the initial GC direction memory. Each
    :meth:`cycle` measures joints 1–3 (encoder jitter and quantisation, filtered backward-
    difference velocity), computes the controllers' torques (saturated at peak, applied after
    the plant's delay), adds the wrist servo (``driven=7``), LuGre friction and the GC residual,
    and steps the physics ``substeps`` times. Afterwards ``q`` [rad] (true angles of the driven
    joints), ``q_meas`` [rad] (measured joints 1–3), ``tau`` [N·m] and ``tip`` [m] (TCP in the
    base frame) describe the arm; ``time`` [s] counts the cycles run.
    """

    NOISE_BLOCK = 256
    """Encoder jitter drawn per joint in blocks (the same stream as one draw per cycle)."""

    def __init__(self, arm: MujocoArm, controllers, q0, hyst0=None):
        c, plant = arm.config, arm.config.joint
        self.arm, self.controllers = arm, list(controllers)
        self.substeps = round(c.physics_rate / plant.control_rate)
        self.h = 1.0 / c.physics_rate
        self.dt = self.h * self.substeps
        params = plant.friction.params.scaled(plant.friction_scale)
        self._fp = np.ascontiguousarray(params.as_array()[:3])
        self._var = np.ascontiguousarray(plant.friction.variation.as_array()[:3])
        arm.reset(np.asarray(q0, dtype=float))
        for ctl in self.controllers:
            ctl.reset()
        self._q_res = 2 * np.pi / plant.encoder_counts
        self._z, self._fric = np.zeros(3), np.zeros(3)
        self._memory = np.zeros(3) if hyst0 is None else np.asarray(hyst0, float).copy()
        self._tip_prev = arm.data.xpos[arm.tip].copy()
        self._z_support = self._tip_prev[2]
        self._rng = [np.random.default_rng((plant.noise_seed, j)) for j in range(3)]
        self._noise, self._noise_start = np.zeros((0, 3)), 0
        self._k = 0
        self.q_meas = self._measure(np.asarray(q0, dtype=float)[:3])
        self._v_meas = np.zeros(3)
        self._pending = np.zeros((plant.delay_cycles + 1, 3))  # commanded torques, ring buffer
        self._alpha = self.dt / (plant.velocity_filter + self.dt)
        self._peak = np.asarray(plant.peak_torque, dtype=float)
        self._servo = arm._servo_gains()
        self._wrist_integral = np.zeros(max(c.driven - 3, 0))
        self._frc, self._trq = np.zeros(3), np.zeros(3)
        self._qfrc_gc = np.zeros(arm.model.nv)
        self._driven = np.array(arm.dof[:3])
        self._wrist = np.array(arm.dof[3:], dtype=int)
        self._qpos = np.array(arm.qpos, dtype=int)
        self._positions = self._qpos[:3]
        self._no_torque = np.zeros(3)
        self.tau = np.zeros(3)
        self.q = self._angles()
        self.tip = self._tip_prev.copy()

    @property
    def time(self) -> float:
        """Simulated time [s]: cycles run × control period."""
        return self._k * self.dt

    def _angles(self) -> np.ndarray:
        return self.arm.data.qpos[self._qpos]

    def _measure(self, q: np.ndarray) -> np.ndarray:
        """Encoder reading of joints 1–3 in cycle ``self._k`` (jitter, then quantisation)."""
        row = self._k - self._noise_start
        if row >= len(self._noise):
            sigma = self.arm.config.joint.encoder_noise * self._q_res
            self._noise = np.stack([g.normal(0.0, sigma, self.NOISE_BLOCK) for g in self._rng],
                                   axis=1)
            self._noise_start, row = self._k, 0
        return np.round((q + self._noise[row]) / self._q_res) * self._q_res

    def cycle(self, q_ref: np.ndarray, v_ref: np.ndarray, a_ref: np.ndarray) -> None:
        """One control cycle towards the references of joints 1..7 [rad, rad/s, rad/s²]."""
        mujoco = _mujoco()
        arm, c, plant, dt = self.arm, self.arm.config, self.arm.config.joint, self.dt
        q_now = self._angles()
        new_meas = self._measure(q_now[:3])
        if self._k > 0:
            self._v_meas += self._alpha * ((new_meas - self.q_meas) / dt - self._v_meas)
        self.q_meas = new_meas
        tau = np.array([ctl.step(q_ref[j] - new_meas[j], self._v_meas[j], v_ref[j], a_ref[j],
                                 dt) for j, ctl in enumerate(self.controllers)])
        tau = np.minimum(np.maximum(tau, -self._peak), self._peak)
        k, pending = self._k, self._pending
        pending[k % len(pending)] = tau
        applied = pending[(k + 1) % len(pending)] if k >= plant.delay_cycles else self._no_torque
        extra = np.zeros(c.driven - 3)
        if c.driven == 7:  # wrist joints 4–7: the PID servo
            qv = arm.data.qvel[self._wrist]
            e = q_ref[3:7] - q_now[3:]
            self._wrist_integral += e * dt
            kp, kd, ki = self._servo
            extra = kp * e + kd * (v_ref[3:7] - qv) + ki * self._wrist_integral
        # residual GC force: updated once per control cycle (it varies slowly)
        tip = arm.data.xpos[arm.tip].copy()
        self._memory = np.minimum(np.maximum(self._memory + (tip - self._tip_prev) / c.gc_play,
                                             -1.0), 1.0)
        self._tip_prev = tip
        memory = self._memory
        self._frc[:] = (-c.gc_xy * memory[0], -c.gc_xy * memory[1],
                        -c.gc_z_stiffness * (tip[2] - self._z_support) - c.gc_z_drag * memory[2])
        self._qfrc_gc[:] = 0.0
        mujoco.mj_applyFT(arm.model, arm.data, self._frc, self._trq, tip, arm.tip,
                          self._qfrc_gc)
        drive = self._qfrc_gc[self._driven] + applied
        held = self._qfrc_gc.copy()
        held[self._wrist] += extra
        data, model = arm.data, arm.model
        for _ in range(self.substeps):
            _apply_friction(self._fp, self._var, data.qvel, data.qpos, self._driven,
                            self._positions, self._z, drive, plant.payload, self.h, self._fric,
                            held, data.qfrc_applied)
            mujoco.mj_step(model, data)
        self._k += 1
        self.tau = tau
        self.q = self._angles()
        self.tip = arm.data.xpos[arm.tip].copy()
