"""A friction-study joint controller as C99: the whole control law with its tuned gains.

``export_law("fuzzy-e", joint=1)`` translates :func:`fuzzyarm.friction.controllers.control_law`
for one controller and joint — PD (or PID) + FLC (or constant compensation) + the
inverse-dynamics feed-forward, the gains of the committed tuning baked in as constants — into

- ``NAME.h``/``NAME.c``: ``NAME_reset(state)`` and ``tau = NAME_step(state, e, v, v_ref, a_ref,
  dt)`` (torque [N·m] from error [rad], measured and reference velocity [rad/s], reference
  acceleration [rad/s²], cycle time [s]; ``double state[NAME_STATE_SIZE]`` is the caller's:
  no global mutable state), not saturated (the drive saturates, as in the plant);
- ``NAME_flc.h``/``NAME_flc.c``: the FLC, exported by :func:`fuzzyarm.deploy.export_controller`
  (double, exact table) — fuzzy controllers only;
- ``NAME_main.c``: a driver reading ``e v v_ref a_ref dt`` per line and printing τ (state kept
  from line to line).

The C evaluates the same floating-point operations in the same order as the numba law (no
contraction into FMA in ISO C mode), so on the same machine it gives the same torques — the
stated bound is 0. :func:`load_law` builds it as a shared library (ctypes) and
:func:`numba_law` wraps it for the plant: ``simulate_joint(..., law=numba_law(lib))`` runs the
closed loop on the compiled C in place of the numba law.
"""

from __future__ import annotations

import ctypes
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fuzzyarm.deploy.c_code import comment, describe
from fuzzyarm.deploy.export import Export, from_table
from fuzzyarm.deploy.table import check_name, export_table
from fuzzyarm.deploy.verify import build
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError

_KIND_NAMES = {0: "PD + constant friction compensation", 1: "PID + constant friction "
               "compensation", 2: "PD + K * FLC(e)", 3: "PD + K * FLC(e, second / v_max)",
               4: "fuzzy-tuned PD: (1 - r) * kp(|e|) * e + r * kv * sgn(edot) * (c + |edot|)",
               5: "PID + K * FLC(e)"}
_SECOND = {0.0: "v_ref", 1.0: "v", 2.0: "edot"}


@dataclass(frozen=True, eq=False)
class LawExport:
    """Generated C of one joint's control law: ``files`` (name → text), ``name``,
    ``controller``, ``joint`` (1-based), ``config`` (its ControllerConfig), ``flc`` (the FLC's
    Export, None for pd/pid); ``max_error_bound`` [N·m] is 0 (same operations)."""

    name: str
    controller: str
    joint: int
    config: object
    flc: Export | None
    files: dict[str, str] = field(default_factory=dict)
    max_error_bound: float = 0.0

    def write(self, folder: str | Path) -> list[Path]:
        """Write the files into ``folder`` (created); InputError if it cannot be written."""
        from fuzzyarm.infra.files import atomic_write

        folder = Path(folder)
        try:
            folder.mkdir(parents=True, exist_ok=True)
            return [atomic_write(folder / f, text) for f, text in self.files.items()]
        except OSError as exc:
            raise InputError(f"`out` {folder}: cannot write there "
                             f"({exc.strerror or exc})") from None

    def summary(self, paths: list[Path] | None = None) -> dict:
        """The ``--json`` object of ``fuzzyarm friction export``."""
        out = {"files": [str(p) for p in (paths or self.files)], "controller": self.controller,
               "joint": self.joint, "gains": dict(self.config.gains),
               "max_error_bound": {"tau": self.max_error_bound}}
        if self.flc is not None:
            out["flc"] = {"strategy": self.flc.strategy, "exact": self.flc.table.exact,
                          "max_error_bound": self.flc.max_error_bound}
        return out


def _real(x: float) -> str:
    return repr(float(x))


def export_law(controller: str, joint: int = 1, name: str | None = None,
               tuned: dict | None = None) -> LawExport:
    """The C law of the tuned ``controller`` (``fuzzyarm.friction.CONTROLLERS``) of ``joint``
    (1–3); ``tuned``: a tuning (default: the committed ``tuned.json``)."""
    from fuzzyarm.friction.controllers import CONTROLLERS, FCL_FILES, KIND
    from fuzzyarm.fuzzy import load
    from fuzzyarm.plants.gains import tuned_configs

    if controller not in CONTROLLERS:
        raise InputError(f"`controller` {controller!r}: valid: {', '.join(CONTROLLERS)}")
    if joint not in (1, 2, 3):
        raise InputError(f"`joint` must be 1, 2 or 3, got {joint!r}")
    name = check_name(name) if name is not None else f"{controller.replace('-', '_')}_j{joint}"
    config = tuned_configs(controller, tuned=tuned)[joint - 1]
    kind = KIND[config.name]
    flc = None
    if kind >= 2:
        fcl = shipped.controller_file(config.fcl) if config.fcl else FCL_FILES[config.name]
        flc = from_table(export_table(load(fcl)), "c99", f"{name}_flc")
        outputs = ("kp", "r") if kind == 4 else ("u",)
        if tuple(flc.table.outputs[:len(outputs)]) != outputs:
            raise InputError(f"{fcl}: the law needs outputs {', '.join(outputs)}, the FLC has "
                             f"{', '.join(flc.table.outputs)}")
    files = {f"{name}.h": _law_header(name, config, kind, joint, flc),
             f"{name}.c": _law_source(name, config, kind, flc)}
    if flc is not None:
        files.update((f, t) for f, t in flc.files.items() if not f.endswith("_main.c"))
    files[f"{name}_main.c"] = _law_driver(name)
    return LawExport(name, controller, joint, config, flc, files)


def _law_header(name: str, config, kind: int, joint: int, flc: Export | None) -> str:
    up = name.upper()
    gains = ", ".join(f"{k} = {v:.6g}" for k, v in sorted(config.gains.items()))
    lines = [f"Joint {joint} controller {config.name!r} of the friction study, exported by "
             "fuzzyarm (C99 double): the whole control law with the committed tuning.",
             "",
             f"Law: tau = J_nom * a_ref + {_KIND_NAMES[kind]}.",
             f"Tuned gains: {gains}; J_nom = {config.inertia:.6g} kg m^2"
             + (f"; K = {config.k_fuzzy * config.gains.get('k_scale', 1.0):.6g} N m"
                if kind in (2, 3, 5) else "")
             + (f"; v_max = {config.v_max:.6g} rad/s" if kind in (3, 4) else "") + ".",
             "Units: e [rad] (reference - measured), v and v_ref [rad/s], a_ref [rad/s^2], dt "
             f"[s], tau [N m], not saturated. state: {up}_STATE_SIZE doubles owned by the caller "
             f"(the PID integral); {name}_reset clears it.",
             "Same floating-point operations in the same order as fuzzyarm's numba law "
             "(fuzzyarm.friction.controllers.control_law): the same torques, bound 0."]
    if flc is not None:
        lines += ["", f"FLC ({name}_flc.h):"]
        lines += [line for line in describe(flc.table) if line.startswith("Strategy")]
    return (comment(lines)
            + f"#ifndef {up}_H\n#define {up}_H\n\n#define {up}_STATE_SIZE 1\n\n"
            f"void {name}_reset(double state[{up}_STATE_SIZE]);\n"
            f"double {name}_step(double state[{up}_STATE_SIZE], double e, double v, "
            "double v_ref, double a_ref, double dt);\n\n#endif\n")


def _law_source(name: str, config, kind: int, flc: Export | None) -> str:
    p = config.packed()
    up = name.upper()
    consts = {"J_NOM": p[2], "KP": p[0]}
    if kind != 4:
        consts["KD"] = p[1]
    if kind <= 1:
        consts.update(TAU0=p[3], EPS=p[4])
        if kind == 1:
            consts["KI"] = p[5]
    elif kind in (2, 3, 5):
        consts["K"] = p[6]
        if kind == 3:
            consts["V_MAX"] = p[7]
        if kind == 5:
            consts["KI"] = p[5]
    else:
        consts.update(TAU0=p[3], E1=p[4], KV=p[6], V_MAX=p[7], C_V=p[9])
    parts = [f"/* {name}.c: see {name}.h. Generated by fuzzyarm; do not edit. */\n"
             f'#include "{name}.h"\n']
    if flc is not None:
        parts.append(f'#include "{name}_flc.h"\n')
    parts.append("\n#include <math.h>\n\n")
    parts.extend(f"static const double {k} = {_real(v)};\n" for k, v in consts.items())
    if kind in (0, 1, 4):
        parts.append("\nstatic double sgn(double x)\n{\n    return x > 0.0 ? 1.0 : (x < 0.0 ? "
                     "-1.0 : 0.0);\n}\n")
    parts.append(f"\nvoid {name}_reset(double state[{up}_STATE_SIZE])\n{{\n    state[0] = 0.0;\n}}"
                 f"\n\ndouble {name}_step(double state[{up}_STATE_SIZE], double e, double v, "
                 "double v_ref, double a_ref, double dt)\n{\n"
                 "    double edot = v_ref - v;\n    double tau = J_NOM * a_ref;\n")
    flc_eval = f"{name}_flc_evaluate"
    if kind <= 1:
        if p[10] == 1.0:
            parts.append("    tau += KP * e + KD * edot + TAU0 * sgn(v_ref);\n")
        else:
            parts.append("    tau += KP * e + KD * edot + (fabs(e) > EPS ? TAU0 * sgn(e) : "
                         "TAU0 * e / EPS);\n")
        if kind == 1:
            parts.append("    state[0] += e * dt;\n    tau += KI * state[0];\n")
        else:
            parts.append("    (void)state;\n    (void)dt;\n")
    elif kind == 2:
        parts.append(f"    double u;\n    (void)state;\n    (void)dt;\n    {flc_eval}(e, &u);\n"
                     "    tau += KP * e + KD * edot + K * u;\n")
    elif kind == 5:
        parts.append(f"    double u;\n    {flc_eval}(e, &u);\n"
                     "    tau += KP * e + KD * edot + K * u;\n"
                     "    state[0] += e * dt;\n    tau += KI * state[0];\n")
    elif kind == 3:
        second = _SECOND[float(p[8])]
        parts.append(f"    double u;\n    (void)state;\n    (void)dt;\n"
                     f"    {flc_eval}(e, {second} / V_MAX, &u);\n"
                     "    tau += KP * e + KD * edot + K * u;\n")
    else:
        parts.append("    double kp, r, gain;\n    (void)state;\n    (void)dt;\n"
                     f"    {flc_eval}(fabs(e), fabs(v_ref) / V_MAX, &kp, &r);\n"
                     "    gain = TAU0 / E1 * kp;\n    if (!(gain > KP))\n        gain = KP;\n"
                     "    tau += (1.0 - r) * gain * e + r * KV * sgn(edot) * (C_V + fabs(edot));\n")
    parts.append("    return tau;\n}\n")
    return "".join(parts)


def _law_driver(name: str) -> str:
    up = name.upper()
    return (f"/* {name}_main.c: test driver. Each stdin line: e v v_ref a_ref dt; prints tau "
            "(the state carries over). Generated by fuzzyarm. */\n"
            "#include <stdio.h>\n\n"
            f'#include "{name}.h"\n\n'
            "int main(void)\n{\n"
            f"    double state[{up}_STATE_SIZE];\n    double e, v, v_ref, a_ref, dt;\n"
            "    long row = 0;\n    int got;\n"
            f"    {name}_reset(state);\n"
            '    while ((got = scanf("%lf %lf %lf %lf %lf", &e, &v, &v_ref, &a_ref, &dt)) == 5) '
            "{\n        ++row;\n"
            f'        printf("%.17g\\n", {name}_step(state, e, v, v_ref, a_ref, dt));\n'
            "    }\n"
            "    if (got != EOF) {\n"
            f'        fprintf(stderr, "{name}_main: row %ld: expected 5 numbers\\n", row + 1);\n'
            "        return 1;\n    }\n    return 0;\n}\n")


# ------------------------------------------------------------------ running the C law


@dataclass(frozen=True, eq=False)
class CompiledLaw:
    """A law built as a shared library: ``step(state, e, v, v_ref, a_ref, dt)`` (ctypes,
    ``state`` a float64 array) and ``reset(state)``; ``folder`` keeps the library alive."""

    export: LawExport
    library: ctypes.CDLL
    folder: tempfile.TemporaryDirectory

    @property
    def step(self):
        return getattr(self.library, f"{self.export.name}_step")

    def __call__(self, state: np.ndarray, e: float, v: float, v_ref: float, a_ref: float,
                 dt: float) -> float:
        """One cycle from Python (``state``: float64 array, updated in place) [N·m]."""
        return self.step(state.ctypes.data, e, v, v_ref, a_ref, dt)


def load_law(export: LawExport) -> CompiledLaw:
    """Compile ``export`` (``cc -O2``, strict warnings) into a shared library and load it."""
    from fuzzyarm.deploy.verify import CFLAGS

    folder = tempfile.TemporaryDirectory(prefix="fuzzyarm-law-")
    export.write(folder.name)
    sources = [f for f in export.files if f.endswith(".c") and not f.endswith("_main.c")]
    lib = build(Path(folder.name), sources, f"lib{export.name}.so",
                (*CFLAGS, "-fPIC", "-shared"))
    library = ctypes.CDLL(str(lib))
    step = getattr(library, f"{export.name}_step")
    step.restype = ctypes.c_double
    step.argtypes = [ctypes.c_void_p] + [ctypes.c_double] * 5
    return CompiledLaw(export, library, folder)


def numba_law(law: CompiledLaw):
    """An njit function with :func:`~fuzzyarm.friction.controllers.control_law`'s signature
    that calls the compiled C (for ``simulate_joint(..., law=...)``)."""
    from numba import njit

    step = law.step

    @njit
    def c_law(kind, p, g0, g1, tab, state, e, v, v_ref, a_ref, dt):
        return step(state.ctypes, e, v, v_ref, a_ref, dt)

    return c_law


def compare_steps(law: CompiledLaw, n: int = 1000, seed: int = 0) -> dict:
    """The C law against the numba law on ``n`` seeded cycles (random e, v, v_ref, a_ref
    within a few times the study's scales, one state carried through): the largest |Δτ| [N·m]
    and the torque scale."""
    from fuzzyarm.friction.controllers import JointController

    if not isinstance(n, int) or n < 1:
        raise InputError(f"`verify` needs a number of cycles >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    ref = JointController(law.export.config)
    v_max = law.export.config.v_max
    state = np.zeros(1)
    worst, scale = 0.0, 0.0
    for _ in range(n):
        e = rng.choice([rng.normal(0, 2e-3), rng.normal(0, 0.1)])
        v, v_ref = rng.normal(0, 1.5 * v_max, 2)
        a_ref, dt = rng.normal(0, 0.5), 0.002
        want = ref.step(e, v, v_ref, a_ref, dt)
        got = law(state, e, v, v_ref, a_ref, dt)
        worst = max(worst, abs(got - want) if math.isfinite(got) else math.inf)
        scale = max(scale, abs(want))
    return {"cycles": n, "max_abs_difference": worst, "max_abs_torque": scale}


def compare_experiment(law: CompiledLaw, duration: float = 5.0) -> dict:
    """The standard experiment (both directions, nominal joint plant) for the law's joint, run
    with the numba law and with the compiled C in its place: per direction the largest
    |Δe(t)| [rad] and |Δτ(t)| [N·m], and the largest difference of any metric."""
    from fuzzyarm.friction.experiment import DIRECTIONS, run_joint
    from fuzzyarm.plants.joint import JointPlant

    plant, joint, config = JointPlant(), law.export.joint - 1, law.export.config
    c_law = numba_law(law)
    rows = []
    for direction in DIRECTIONS:
        ref = run_joint(plant, joint, config, direction, duration, keep_log=True)
        got = run_joint(plant, joint, config, direction, duration, keep_log=True, law=c_law)
        metrics = [k for k, v in ref.items() if isinstance(v, float) and k != "duration"]
        rows.append({"direction": direction,
                     "max_abs_error_difference": float(np.max(np.abs(got["e"] - ref["e"]))),
                     "max_abs_torque_difference": float(np.max(np.abs(got["tau"] - ref["tau"]))),
                     "max_metric_difference": max(abs(got[k] - ref[k]) for k in metrics
                                                  if math.isfinite(ref[k])),
                     "steady_state_error_deg": [ref["steady_state_error_deg"],
                                                got["steady_state_error_deg"]],
                     "dynamic_error": [ref["dynamic_error"], got["dynamic_error"]]})
    return {"duration": duration, "runs": rows}
