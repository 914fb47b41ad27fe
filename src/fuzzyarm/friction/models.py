"""Joint friction models, vectorized over joints, and the SM² default parameters.

Units: angles in rad, velocities in rad/s, torques in N·m (the SM² torque-command unit used by
the report's controllers is 0.01 N·m, see :data:`COMMAND_UNIT`).

Models (``FrictionParams.model``):

- ``"coulomb"``  Coulomb + viscous, ``F = Fc·sgn(v) + b·v``; sticks while ``|τ| ≤ Fc``.
- ``"stribeck"`` Tustin/Stribeck exponential curve
  ``F = sgn(v)·[Fc + (Fs − Fc)·exp(−(|v|/vs)^δ)] + b·v``; sticks while ``|τ| ≤ Fs``: exact
  stick–slip (the static level held exactly at zero velocity, the Stribeck curve when
  sliding); ``"stick-slip"`` is the same model under the name the friction study uses.
- ``"karnopp"``  the Stribeck curve with Karnopp's zero-velocity band ``|v| < dv``.
- ``"lugre"``    LuGre (Canudas de Wit et al. 1995): bristle state ``z``,
  ``ż = v − σ0·|v|·z/g(v)``, ``F = σ0·z + σ1·ż + σ2·v`` with ``g`` the Stribeck curve
  (``σ2`` is the viscous coefficient, equal to ``b``): stiction, Stribeck effect, presliding
  and frictional lag. Like the original model it creeps slowly under a sustained load
  between Fc and Fs, and a suddenly applied load breaks away somewhat below Fs (bristle
  overshoot); below Fc only the elastic presliding deflection ≤ Fs/σ0 remains.

The set-valued models (coulomb/stribeck/karnopp) are stepped implicitly (stick when the step
would reverse the velocity), LuGre with the closed-form bristle update for constant velocity
over the step and a linearised implicit velocity update, so every model is stable at any step.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numba import njit

from fuzzyarm.infra.errors import DefinitionError

#: N·m per SM² torque-command unit (the report's scale factors 4500/2800/2800 are full-scale
#: commands; with this unit they equal the joints' peak torques 45/28/28 N·m).
COMMAND_UNIT = 0.01

MODELS = ("coulomb", "stribeck", "karnopp", "lugre", "stick-slip")
#: "stick-slip" is the exact stick–slip model of the friction study: the Stribeck model
MODEL_CODE = {"coulomb": 0, "stribeck": 1, "karnopp": 2, "lugre": 3, "stick-slip": 1}

#: SM² joints 1–3: peak torques [N·m] (= 4500/2800/2800 command units).
SM2_PEAK_TORQUE = (45.0, 28.0, 28.0)


def _columns(*arrays) -> np.ndarray:
    """Per-joint parameter arrays side by side (float): shape (n, len(arrays))."""
    return np.stack([np.asarray(a, dtype=float) for a in arrays], axis=1)


@dataclass(frozen=True)
class FrictionParams:
    """Friction levels of ``n`` joints (each field an array of shape (n,)).

    fc, fs: Coulomb and static level [N·m]; vs: Stribeck velocity [rad/s]; delta: Stribeck
    exponent (1 Tustin, 2 Gaussian); b: viscous [N·m·s/rad]; sigma0: bristle stiffness
    [N·m/rad]; sigma1: bristle damping [N·m·s/rad]; dv: Karnopp band [rad/s]; elastic:
    LuGre's purely elastic presliding range as a fraction of fc/σ0 (0 = the classic model).
    """

    fc: np.ndarray
    fs: np.ndarray
    vs: np.ndarray
    b: np.ndarray
    sigma0: np.ndarray
    sigma1: np.ndarray
    delta: np.ndarray
    dv: np.ndarray
    model: str = "lugre"
    elastic: float = 0.0

    def __post_init__(self):
        if self.model not in MODELS:
            raise DefinitionError(f"friction model {self.model!r}; valid: {', '.join(MODELS)}")
        n = None
        for name in ("fc", "fs", "vs", "b", "sigma0", "sigma1", "delta", "dv"):
            value = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            if not np.all(np.isfinite(value)) or np.any(value < 0):
                raise DefinitionError(f"friction parameter {name} must be finite and >= 0")
            n = len(value) if n is None else n
            if len(value) != n:
                raise DefinitionError(f"friction parameter {name} has {len(value)} joints, not {n}")
            object.__setattr__(self, name, value)
        if np.any(self.fs < self.fc):
            raise DefinitionError("friction: static level fs must be >= Coulomb level fc")
        if np.any(self.vs <= 0) or np.any(self.delta <= 0):
            raise DefinitionError("friction: vs and delta must be > 0")
        if not 0.0 <= self.elastic < 1.0:
            raise DefinitionError(f"friction: elastic must be in [0, 1), got {self.elastic!r}")

    @property
    def n(self) -> int:
        return len(self.fc)

    def scaled(self, factor: float | np.ndarray) -> FrictionParams:
        """Every friction level (fc, fs, b) multiplied by ``factor``; bristles keep their
        presliding displacement ``fs/σ0`` (so σ0 scales too)."""
        f = np.broadcast_to(np.asarray(factor, dtype=float), self.fc.shape)
        return replace(self, fc=self.fc * f, fs=self.fs * f, b=self.b * f,
                       sigma0=self.sigma0 * f, sigma1=self.sigma1 * np.sqrt(f))

    def as_array(self) -> np.ndarray:
        """Parameters packed for the numba kernels: shape (n, 9)."""
        return _columns(self.fc, self.fs, self.vs, self.b, self.sigma0, self.sigma1,
                        self.delta, self.dv, np.full_like(self.fc, self.elastic))


@dataclass(frozen=True)
class Variation:
    """How friction levels change with configuration, payload and direction (per joint).

    level multiplier = (1 + cfg·sin(q − q_cfg)) · (1 + payload_gain·payload) · (1 ± asym)
    with + for positive velocity (or applied torque at rest). cfg: dimensionless, q_cfg [rad],
    payload_gain [1/kg], asym: dimensionless.
    """

    cfg: np.ndarray
    q_cfg: np.ndarray
    payload_gain: np.ndarray
    asym: np.ndarray

    def as_array(self) -> np.ndarray:
        """Packed for the numba kernels: shape (n, 4)."""
        return _columns(self.cfg, self.q_cfg, self.payload_gain, self.asym)


@dataclass(frozen=True)
class GravityResidual:
    """Residual torque of the imperfect gravity-compensation (GC) system, per joint [N·m].

    τ_gc = offset + slope·(q − q_support) − hysteresis·h, where h ∈ [−1, 1] is a play-type
    memory of the last motion direction (it reaches ±1 after moving ``play`` rad): the GC
    pulleys/servo drag behind the motion and keep pulling after it stops, so the residual
    torque after N1→N2 differs from the one after N2→N1. Joint 1 (active GC in x-y) gets small
    values, joints 2–3 (passive counterweight in z) larger ones.
    """

    offset: np.ndarray
    slope: np.ndarray
    q_support: np.ndarray
    hysteresis: np.ndarray
    play: np.ndarray

    def as_array(self) -> np.ndarray:
        """Packed for the numba kernels: shape (n, 5)."""
        return _columns(self.offset, self.slope, self.q_support, self.hysteresis, self.play)


def sm2_friction(model: str = "lugre", peak=SM2_PEAK_TORQUE, static_ratio: float = 0.30,
                 presliding: float = 2e-4, inertia=(6.9, 7.3, 2.85)) -> FrictionParams:
    """SPEC §3.1 defaults: Fs = 30 % of peak torque, Fc = 0.7·Fs, vs = 0.01 rad/s,
    b = 0.05·peak per rad/s, Tustin δ = 1. LuGre: σ0 = Fs/presliding [rad], σ1 = √(σ0·J)
    (bristle damping ratio 0.5 with inertia J [kg·m²]); Karnopp band 1e-4 rad/s."""
    peak = np.asarray(peak, dtype=float)
    fs = static_ratio * peak
    sigma0 = fs / presliding
    return FrictionParams(fc=0.7 * fs, fs=fs, vs=np.full_like(peak, 0.01), b=0.05 * peak,
                          sigma0=sigma0, sigma1=np.sqrt(sigma0 * np.asarray(inertia, float)),
                          delta=np.ones_like(peak), dv=np.full_like(peak, 1e-4), model=model)


def sm2_variation(n: int = 3, on: bool = True) -> Variation:
    """Default dependence: ±20 % with configuration, +4 %/kg payload, ±10 % by direction."""
    k = 1.0 if on else 0.0
    return Variation(cfg=np.full(n, 0.2 * k), q_cfg=np.zeros(n),
                     payload_gain=np.full(n, 0.04 * k), asym=np.full(n, 0.1 * k))


def sm2_gravity_residual(n: int = 3, on: bool = True) -> GravityResidual:
    """Default residual GC torque [N·m]: small on joint 1 (active x-y), larger on 2–3 (z).

    The GC is taken as balanced at the zero pose (q_support = 0, links stretched horizontally),
    so the slope term grows with the bend of joints 2–3 (about −5 N·m on joint 3 at the nodes).
    """
    k = 1.0 if on else 0.0
    base = np.array([0.3, 0.8, 0.8, 0.5, 0.3, 0.3, 0.1])[:n]
    return GravityResidual(offset=k * base, slope=k * np.array([2.0, 4.0, 4.0, 1, 1, 1, 1])[:n],
                           q_support=np.zeros(n), hysteresis=k * 2.0 * base,
                           play=np.full(n, 0.02))


# ---------------------------------------------------------------- steady-state curves (NumPy)

def stribeck_curve(v, p: FrictionParams):
    """Stribeck magnitude g(v) = Fc + (Fs − Fc)·exp(−(|v|/vs)^δ) [N·m], shape broadcast (…, n)."""
    v = np.asarray(v, dtype=float)
    return p.fc + (p.fs - p.fc) * np.exp(-((np.abs(v) / p.vs) ** p.delta))


def steady_friction(v, p: FrictionParams):
    """Sliding friction torque at constant velocity v [rad/s] for ``p.model`` [N·m].

    Coulomb: Fc·sgn(v) + b·v; the others (including LuGre at steady state): g(v)·sgn(v) + b·v.
    sgn(0) = 0 (the force at rest is set by the stick condition, not by this curve).
    """
    v = np.asarray(v, dtype=float)
    level = p.fc if p.model == "coulomb" else stribeck_curve(v, p)
    return np.sign(v) * level + p.b * v


def lugre_bristle_update(z, v, h, p: FrictionParams):
    """Closed-form bristle state after ``h`` seconds at constant velocity ``v``.

    ż = v − σ0|v|z/g(v) is linear in z for fixed v, so
    z(h) = z_ss + (z − z_ss)·exp(−σ0|v|h/g(v)), z_ss = sgn(v)·g(v)/σ0  (|z| ≤ Fs/σ0 kept).
    """
    z, v = np.asarray(z, dtype=float), np.asarray(v, dtype=float)
    g = stribeck_curve(v, p)
    z_ss = np.sign(v) * g / p.sigma0
    return z_ss + (z - z_ss) * np.exp(-p.sigma0 * np.abs(v) * h / g)


# ---------------------------------------------------------------- numba step kernel

@njit(cache=True)
def _decay(fp, v):
    """exp(−(|v|/vs)^δ), with the common exponents 1 and 2 without a pow call."""
    x = abs(v) / fp[2]
    if fp[6] == 1.0:
        return np.exp(-x)
    if fp[6] == 2.0:
        return np.exp(-x * x)
    return np.exp(-(x ** fp[6]))


@njit(cache=True)
def _sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(cache=True)
def _alpha(z, v, z_ba, z_max):
    """Elasto-plastic weight of the bristle's plastic flow (Dupont et al. 2002): 0 while the
    bristle is inside its elastic range or unloading, 1 beyond z_max, a sine blend between."""
    if z_ba <= 0.0:
        return 1.0
    if z * v <= 0.0:
        return 0.0
    a = abs(z)
    if a <= z_ba:
        return 0.0
    if a >= z_max:
        return 1.0
    return 0.5 * np.sin(np.pi * (a - 0.5 * (z_max + z_ba)) / (z_max - z_ba)) + 0.5


@njit(cache=True)
def _bristle(fp, fc, fs, s0, v, z, h):
    """Bristle state [rad] after h [s] at constant velocity v [rad/s] (levels fc, fs [N·m] and
    stiffness s0 [N·m/rad] already scaled). Classic LuGre (``elastic`` = 0): the closed form of
    :func:`lugre_bristle_update`. Elasto-plastic: dz/ds = 1 − α(z)·z/z_ss along the
    displacement s = v·t, exact through the elastic range, RK4 beyond it."""
    g = fc + (fs - fc) * _decay(fp, v)
    z_ss = _sign(v) * g / s0
    z_ba = fp[8] * fc / s0
    if z_ba <= 0.0:
        return z_ss + (z - z_ss) * np.exp(-s0 * abs(v) * h / g)
    ds = v * h
    if z * v <= 0.0 or abs(z) < z_ba:  # elastic until |z| reaches z_ba in the motion's sign
        reach = _sign(v) * z_ba - z
        if abs(ds) <= abs(reach):
            return z + ds
        z = _sign(v) * z_ba
        ds -= reach
    z_max = g / s0
    n = 4
    step = ds / n
    for _ in range(n):
        k1 = 1.0 - _alpha(z, v, z_ba, z_max) * z / z_ss
        z2 = z + 0.5 * step * k1
        k2 = 1.0 - _alpha(z2, v, z_ba, z_max) * z2 / z_ss
        z3 = z + 0.5 * step * k2
        k3 = 1.0 - _alpha(z3, v, z_ba, z_max) * z3 / z_ss
        z4 = z + step * k3
        k4 = 1.0 - _alpha(z4, v, z_ba, z_max) * z4 / z_ss
        z += step * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    return z


@njit(cache=True)
def load_multiplier(var, q, payload):
    """Configuration × payload factor of the friction levels (see :class:`Variation`)."""
    return (1.0 + var[0] * np.sin(q - var[1])) * (1.0 + var[2] * payload)


@njit(cache=True)
def direction_multiplier(var, v, tau):
    """Direction factor 1 ± asym by the sign of v (of the applied torque tau at rest)."""
    return 1.0 + var[3] * _sign(v if v != 0.0 else tau)


@njit(cache=True)
def friction_step(model, fp, load, direction, inertia, v, z, tau, h):
    """Advance one joint's velocity and bristle state by ``h`` seconds under friction.

    model: 0 coulomb, 1 stribeck, 2 karnopp, 3 lugre; fp: packed FrictionParams row (9,);
    load, direction: multipliers of the friction levels (:func:`load_multiplier`,
    :func:`direction_multiplier`); the LuGre bristles' stiffness and damping follow the load
    only, so no force jumps when the motion reverses (a direction-dependent stiffness made the
    presliding vibration ratchet the joint, a creep that shrank with the step size);
    inertia [kg·m²]; v [rad/s]; z bristle [rad]; tau: every other torque on the joint [N·m].
    Returns (v_new, z_new, friction torque [N·m] acting against motion over the step, i.e.
    J·(v_new − v)/h = tau − F, and the mean velocity over the step [rad/s] for the position
    update). The set-valued models stop exactly where the velocity reaches zero inside the
    step (the rest of the step stuck, or sliding back if the torque breaks away); LuGre's
    position follows v_new (implicit).
    """
    mult = load * direction
    fc, fs, b = fp[0] * mult, fp[1] * mult, fp[3] * mult
    if fs <= 0.0 or (model == 3 and fp[4] * load <= 0.0):  # friction switched off
        v_new = (inertia * v + h * tau) / (inertia + h * b)
        return v_new, 0.0, b * v_new, 0.5 * (v + v_new)
    if model == 3:
        s0, s1 = fp[4] * load, fp[5] * np.sqrt(load)
        g = fc + (fs - fc) * _decay(fp, v)
        # linearised ż ≈ a·v around the current state, then implicit in v_new
        a = 1.0 - _alpha(z, v, fp[8] * fc / s0, g / s0) * s0 * z * _sign(v) / g
        if a < 0.0:
            a = 0.0
        v_new = (inertia * v + h * (tau - s0 * z)) / (inertia + h * (s1 * a + b) + h * h * s0 * a)
        z_new = _bristle(fp, fc, fs, s0, v_new, z, h)
        zdot = (z_new - z) / h
        force = s0 * z_new + s1 * zdot + b * v_new
        return v_new, z_new, force, v_new
    # set-valued models: the sliding level evaluated at the current speed
    level = fc if model == 0 else fc + (fs - fc) * _decay(fp, v)
    breakaway = fc if model == 0 else fs
    band = fp[7] if model == 2 else 0.0
    if v == 0.0 or abs(v) <= band:
        if abs(tau) <= breakaway:  # stick: friction balances the torque and absorbs momentum
            return 0.0, 0.0, tau + inertia * v / h, 0.0
        st = _sign(tau)
        v_new = (inertia * v + h * (tau - breakaway * st)) / (inertia + h * b)
        return v_new, 0.0, tau - inertia * (v_new - v) / h, 0.5 * (v + v_new)
    sv = _sign(v)
    v_new = (inertia * v + h * (tau - level * sv)) / (inertia + h * b)
    if v_new * sv >= 0.0:
        return v_new, 0.0, tau - inertia * (v_new - v) / h, 0.5 * (v + v_new)
    # friction cannot reverse the motion: the joint stops at t* inside the step
    t_stop = h * v / (v - v_new)
    travel = 0.5 * v * t_stop
    rest = h - t_stop
    if abs(tau) <= breakaway or rest <= 0.0:  # stuck for the rest of the step
        return 0.0, 0.0, tau + inertia * v / h, travel / h
    st = _sign(tau)  # breaks away the other way for the rest of the step
    v_new = rest * (tau - breakaway * st) / (inertia + rest * b)
    return v_new, 0.0, tau - inertia * (v_new - v) / h, (travel + 0.5 * v_new * rest) / h


@njit(cache=True)
def lugre_force(fp, load, direction, v, z, h):
    """Explicit LuGre torque for an external integrator (e.g. MuJoCo) at velocity v [rad/s].

    The bristle state moves by the closed-form update over h [s]; returns (z_new, F [N·m]).
    Levels follow ``load × direction``, the bristles' stiffness and damping ``load`` only
    (see :func:`friction_step`).
    """
    mult = load * direction
    fc, fs, b = fp[0] * mult, fp[1] * mult, fp[3] * mult
    s0, s1 = fp[4] * load, fp[5] * np.sqrt(load)
    if fs <= 0.0 or s0 <= 0.0:  # friction switched off
        return 0.0, b * v
    z_new = _bristle(fp, fc, fs, s0, v, z, h)
    return z_new, s0 * z_new + s1 * (z_new - z) / h + b * v


def model_code(name: str) -> int:
    """Integer code of a model name for the numba kernels."""
    if name not in MODEL_CODE:
        raise DefinitionError(f"friction model {name!r}; valid: {', '.join(MODELS)}")
    return MODEL_CODE[name]


@dataclass(frozen=True)
class JointFriction:
    """Everything that makes a joint's friction: levels, their variation, and the GC residual."""

    params: FrictionParams = field(default_factory=sm2_friction)
    variation: Variation = field(default_factory=sm2_variation)
    gravity: GravityResidual = field(default_factory=sm2_gravity_residual)
