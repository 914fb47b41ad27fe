"""Joint controllers of the friction study, each a small object with ``reset()``/``step()``.

All torques in N·m, angles in rad, time in s. Every controller adds the inverse-dynamics
feed-forward ``τ_ID = J_nom·q̈_ref`` (nominal inertia, the SM² arms move in zero g).

=============  =====================================================================  ========
name           law                                                                    SPEC
=============  =====================================================================  ========
``pd``         kp·e + kd·ė + τ_ID + τ_FC(e)                                            §3.2
``pid``        kp·e + ki·∫e + kd·ė + τ_ID + τ_FC(e)                                     §3.2
``fuzzy-e``    kp·e + kd·ė + τ_ID + K·FLC(e)             (joint1_error_only.fcl)       §3.3.1
``fuzzy-evd``  … + K·FLC(e, v_ref/v_max)                 (friction/….fcl)                 §3.3.2
``fuzzy-ev``   … + K·FLC(e, v/v_max)                     measured velocity               §3.3.2
``fuzzy-ee``   … + K·FLC(e, ė/v_max)                     velocity error                  §3.3.2
``fuzzy-tune`` (1 − r)·kp(|e|)·e + r·kv·sgn(ė)·(c + |ė|) + τ_ID, kp and r from an FLC   §3.4
``fuzzy-pid``  kp·e + ki·∫e + kd·ė + τ_ID + K·FLC(e)     (joint1_error_only.fcl)       §3.3
=============  =====================================================================  ========

``fuzzy-pid`` is the combination §3.3 says "was investigated, but led to weaker performance,
especially as far as the steady state error is concerned": the error-only FLC added to PID
(without the constant compensation) instead of PD.

τ_FC is the constant compensation torque, two parameters τ0 [N·m] and ε [rad]:
τ0·sgn(e) for |e| > ε, τ0·e/ε inside the band (SPEC §3.2); with ``compensation="reference"``
it is τ0·sgn(v_ref) instead (the SPEC's variant: zero once the reference stops).

Fuzzy-tuning PD: the FLC gives a gain factor f(|e|) (10 / 3.162 / 1 at e0, √(e0·e1), e1) and
the rate r(|v_ref|/v_max); kp(|e|) = max(kp0, (τ_min/e1)·f(|e|)), so kp is constant for
|e| ≥ e1 and |kp·e| ≈ τ_min (a tuned minimum torque, parameter ``tau0``) for e0 ≤ |e| < e1:
"kp constant for large values and increased for small", |kp·e| kept above a minimum until
|e| < e0, as the report describes.

The fuzzy output u ∈ [−1, 1] is scaled by K_j [N·m]; the report's 4500/2800/2800 command
units are 45/28/28 N·m (:data:`fuzzyarm.friction.models.COMMAND_UNIT` = 0.01 N·m per unit),
i.e. full scale = peak torque. Joints 2 and 3 use joint 1's membership functions (SPEC
§3.3.1: "same structure, slightly different values", values not given); a per-joint FCL
file can be set with ``ControllerConfig.fcl``.

The control law is one numba function (:func:`control_law`) shared by the Python objects and
by the compiled closed loop in :mod:`fuzzyarm.plants.joint`, so both run the same code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from fuzzyarm.fuzzy.kernels import interp1, interp2
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.infra.jitcache import guard

CONTROLLERS = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-tune",
               "fuzzy-pid")
KIND = {"pd": 0, "pid": 1, "fuzzy-e": 2, "fuzzy-evd": 3, "fuzzy-ev": 3, "fuzzy-ee": 3,
        "fuzzy-tune": 4, "fuzzy-pid": 5}
#: number of FLC inputs each fuzzy controller needs (a file given with ``fcl`` is checked)
FLC_INPUTS = {"fuzzy-e": 1, "fuzzy-evd": 2, "fuzzy-ev": 2, "fuzzy-ee": 2, "fuzzy-tune": 2,
              "fuzzy-pid": 1}
#: second FLC input of the 2-input hybrid schemes: 0 reference velocity, 1 measured, 2 error
SECOND_INPUT = {"fuzzy-evd": 0.0, "fuzzy-ev": 1.0, "fuzzy-ee": 2.0}
#: tunable parameters of each controller (the search space is in fuzzyarm.friction.tuning)
TUNABLE: dict[str, tuple[str, ...]] = {
    "pd": ("kp", "kd", "tau0", "eps"),
    "pid": ("kp", "kd", "tau0", "eps", "ki"),
    "fuzzy-e": ("kp", "kd", "k_scale"),
    "fuzzy-evd": ("kp", "kd", "k_scale"),
    "fuzzy-ev": ("kp", "kd", "k_scale"),
    "fuzzy-ee": ("kp", "kd", "k_scale"),
    "fuzzy-tune": ("kp", "kv", "tau0"),
    "fuzzy-pid": ("kp", "kd", "ki", "k_scale"),
}

#: shipped FCL files of the fuzzy parts (:mod:`fuzzyarm.infra.shipped`)
FCL_FILES = {
    "fuzzy-e": shipped.controller("joint1_error_only"),
    "fuzzy-evd": shipped.controller("friction/error_velocity"),
    "fuzzy-ev": shipped.controller("friction/error_velocity"),
    "fuzzy-ee": shipped.controller("friction/error_velocity_error"),
    "fuzzy-tune": shipped.controller("friction/pd_tuning"),
    "fuzzy-pid": shipped.controller("joint1_error_only"),
}
#: number of words of controller state: [∫e dt] (only PID integrates; the rest are static)
STATE_SIZE = 1


@njit(cache=True)
def _sgn(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(cache=True)
def control_law(kind, p, g0, g1, tab, state, e, v, v_ref, a_ref, dt):
    """One control cycle: torque [N·m] from error e [rad], measured velocity v, reference
    velocity v_ref [rad/s] and acceleration a_ref [rad/s²]; ``state`` is updated in place.

    p (see :meth:`ControllerConfig.packed`): [kp, kd, J_nom, tau0, eps (e1 for fuzzy-tune),
    ki, K (kv for fuzzy-tune), v_max, second input, c_v, compensation (1 = sgn(v_ref))].
    g0, g1, tab: compiled FLC grids and tables (tab shape (outputs, n0, n1); 1-input FLCs
    use n1 = 1). state: [∫e dt [rad·s]] (pid, fuzzy-pid).
    """
    kp, kd, j_nom = p[0], p[1], p[2]
    edot = v_ref - v
    tau = j_nom * a_ref
    if kind == 0 or kind == 1:
        tau0, eps = p[3], p[4]
        if p[10] == 1.0:
            tau += kp * e + kd * edot + tau0 * _sgn(v_ref)
        else:
            tau += kp * e + kd * edot + (tau0 * _sgn(e) if abs(e) > eps else tau0 * e / eps)
        if kind == 1:
            state[0] += e * dt
            tau += p[5] * state[0]
    elif kind == 2 or kind == 5:
        tau += kp * e + kd * edot + p[6] * interp1(g0, tab[0, :, 0], e)
        if kind == 5:
            state[0] += e * dt
            tau += p[5] * state[0]
    elif kind == 3:
        second = v_ref if p[8] == 0.0 else (v if p[8] == 1.0 else edot)
        tau += kp * e + kd * edot + p[6] * interp2(g0, g1, tab[0], e, second / p[7])
    elif kind == 4:
        ae, vn = abs(e), abs(v_ref) / p[7]
        gain = max(kp, p[3] / p[4] * interp2(g0, g1, tab[0], ae, vn))
        r = interp2(g0, g1, tab[1], ae, vn)
        tau += (1.0 - r) * gain * e + r * p[6] * _sgn(edot) * (p[9] + abs(edot))
    return tau


guard(control_law, [Path(__file__).resolve().parents[1] / "fuzzy" / "kernels.py"])


@dataclass(frozen=True)
class FuzzyTables:
    """A compiled FLC for the numba loop: ascending grids, tables of shape (outputs, n0, n1)."""

    grid0: np.ndarray
    grid1: np.ndarray
    tables: np.ndarray


#: Figure 9's asymmetric breakpoint as read (−0.0025 rad) and its mirror (SPEC §3.3.1)
AS_READ, MIRRORED = "-0.0025", "-0.0026"


def symmetric_text(text: str, source: str) -> str:
    """FCL ``text`` with Figure 9's breakpoints made symmetric: every −0.0025 rad breakpoint
    becomes −0.0026 (±0.0026 rad, SPEC §3.3.1 ``symmetric``); InputError if it has none."""
    import re

    pattern = r"(?<![\d.])" + re.escape(AS_READ) + r"(?![\d])"
    out, count = re.subn(pattern, MIRRORED, text)
    if not count:
        raise InputError(f"`symmetric`: {source} has no Figure 9 breakpoint {AS_READ} to "
                         "mirror")
    return out


def _compile_fcl(path: Path, outputs: tuple[str, ...], resolution: int = 201,
                 inputs: int | None = None, symmetric: bool = False) -> FuzzyTables:
    from fuzzyarm.fuzzy import load, loads_fcl

    if not path.exists():
        raise DefinitionError(f"{path}: fuzzy controller file not found")
    if symmetric:
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: cannot read as FCL text ({exc})") from None
        controller = loads_fcl(symmetric_text(text, str(path)), str(path))
    else:
        controller = load(path)
    compiled = controller.compile(resolution=resolution)
    grids = compiled.grids
    if inputs is not None and len(grids) != inputs:
        raise DefinitionError(f"{path}: this controller needs a {inputs}-input FLC, the file "
                              f"has {len(grids)} input(s)")
    missing = [name for name in outputs if name not in compiled.tables]
    if missing:
        raise DefinitionError(f"{path}: output {missing[0]!r} not defined")
    stacked = np.stack([np.asarray(compiled.tables[name], dtype=float) for name in outputs])
    if len(grids) == 1:
        return FuzzyTables(np.asarray(grids[0], float), np.zeros(1), stacked[:, :, None])
    if len(grids) != 2:
        raise DefinitionError(f"{path}: expected 1 or 2 inputs, found {len(grids)}")
    return FuzzyTables(np.asarray(grids[0], float), np.asarray(grids[1], float), stacked)


_TABLE_CACHE: dict[tuple[str, tuple[str, ...], bool, int], FuzzyTables] = {}


def fuzzy_tables(name: str, path: Path | str | None = None,
                 symmetric: bool = False) -> FuzzyTables:
    """Compiled tables of a controller's FLC (``path`` overrides the default FCL file: a file
    or a shipped controller name; ``symmetric``: Figure 9's breakpoints at ±0.0026 rad)."""
    outputs = ("kp", "r") if name == "fuzzy-tune" else ("u",)
    path = FCL_FILES[name] if path is None else shipped.controller_file(str(path))
    key = (str(path), outputs, symmetric, FLC_INPUTS[name])
    if key not in _TABLE_CACHE:
        _TABLE_CACHE[key] = _compile_fcl(path, outputs, inputs=FLC_INPUTS[name],
                                         symmetric=symmetric)
    return _TABLE_CACHE[key]


_EMPTY = FuzzyTables(np.zeros(1), np.zeros(1), np.zeros((1, 1, 1)))


@dataclass(frozen=True)
class ControllerConfig:
    """A controller for one joint: its name, gains and fixed context.

    gains: name → value (kp [N·m/rad], kd [N·m·s/rad], tau0 [N·m], eps [rad],
    ki [N·m/(rad·s)], k_scale (× the report's K_j), kv [N·m·s/rad]); inertia: nominal joint
    inertia for the feed-forward [kg·m²]; k_fuzzy: the report's output scale K_j [N·m];
    v_max: normalisation of the FLC velocity input [rad/s]; c_v: the constant of
    kv·sgn(ė)·(c + |ė|) [rad/s] (the report's "2", units unstated; 2 deg/s here);
    e1: fuzzy-tune's large-error threshold [rad] (the FCL's L peak); compensation:
    "error" (τ0·sgn(e) with band ε) or "reference" (τ0·sgn(v_ref)) for pd/pid; fcl: the
    FLC file (or shipped controller name) instead of the default one; symmetric: Figure 9's
    breakpoints at ±0.0026 rad instead of −0.0025/+0.0026 as read (SPEC §3.3.1).
    """

    name: str
    gains: dict = field(default_factory=dict)
    inertia: float = 1.0
    k_fuzzy: float = 45.0
    v_max: float = 0.1
    c_v: float = float(np.deg2rad(2.0))
    fcl: str | None = None
    e1: float = 0.005
    compensation: str = "error"
    symmetric: bool = False

    def __post_init__(self):
        if self.compensation not in ("error", "reference"):
            raise InputError(f"compensation {self.compensation!r}; valid: error, reference")
        if self.name not in CONTROLLERS:
            raise InputError(f"controller {self.name!r}; valid: {', '.join(CONTROLLERS)}")
        allowed = set(TUNABLE[self.name])
        unknown = set(self.gains) - allowed
        if unknown:
            raise InputError(f"controller {self.name}: unknown gain {sorted(unknown)[0]!r}; "
                             f"valid: {', '.join(sorted(allowed))}")
        for key, value in self.gains.items():
            if not np.isfinite(value) or value < 0:
                raise InputError(f"controller {self.name}: gain {key} must be finite and >= 0")
        if not (self.v_max > 0 and self.inertia > 0):
            raise InputError(f"controller {self.name}: v_max and inertia must be > 0")

    def packed(self) -> np.ndarray:
        """Parameter vector of :func:`control_law`."""
        g = self.gains
        kv_or_k = (g.get("kv", 0.0) if self.name == "fuzzy-tune"
                   else g.get("k_scale", 1.0) * self.k_fuzzy)
        band = self.e1 if self.name == "fuzzy-tune" else max(g.get("eps", 1e-3), 1e-9)
        return np.array([g.get("kp", 0.0), g.get("kd", 0.0), self.inertia, g.get("tau0", 0.0),
                         band, g.get("ki", 0.0), kv_or_k, self.v_max,
                         SECOND_INPUT.get(self.name, 0.0), self.c_v,
                         1.0 if self.compensation == "reference" else 0.0])

    def tables(self) -> FuzzyTables:
        """The compiled FLC of a fuzzy controller (empty tables for pd/pid)."""
        if not self.name.startswith("fuzzy"):
            return _EMPTY
        return fuzzy_tables(self.name, self.fcl, self.symmetric)


class JointController:
    """A runnable controller: ``reset()``, then ``step(e, v, v_ref, a_ref, dt) -> τ`` [N·m].

    ``state`` (ndarray, length :data:`STATE_SIZE`) is the whole memory: [∫e dt [rad·s]].
    """

    def __init__(self, config: ControllerConfig):
        self.config = config
        self.kind = KIND[config.name]
        self.params = config.packed()
        t = config.tables()
        self.grid0, self.grid1, self.table = t.grid0, t.grid1, t.tables
        self.state = np.zeros(STATE_SIZE)

    def reset(self) -> None:
        """Clear the memory (the integral of e)."""
        self.state[:] = 0.0

    def step(self, e: float, v: float, v_ref: float, a_ref: float, dt: float) -> float:
        """Torque [N·m] for error e [rad], measured and reference velocity [rad/s],
        reference acceleration [rad/s²] and cycle time dt [s]; NaN/inf → InputError."""
        values = (e, v, v_ref, a_ref, dt)
        if not all(map(math.isfinite, values)):
            raise InputError(f"controller {self.config.name}: non-finite input {values}")
        return float(control_law(self.kind, self.params, self.grid0, self.grid1, self.table,
                                 self.state, float(e), float(v), float(v_ref), float(a_ref),
                                 float(dt)))
