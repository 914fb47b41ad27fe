"""The report's FIKM simulation study (SPEC §5.6, §4.7), re-run on the reconstruction.

Studies (each returns tidy rows, list of dicts; units: inches, in·s, seconds, rad/s):

- ``tables_10_11``: max and integral error of schemes 1/2/3 on the fixed benchmark set
  (``BENCHMARKS``: 8 trajectories per arm, 2-link and 3-link, 40 Hz, t_set 5 s, t_end 7 s),
  with the oscillation marks ``*`` / ``+`` / ``-`` of SPEC §5.5.
- ``tables_12_13``: the same at 40, 60, 80 Hz for scheme 2 (dx filter off) and 3 (on).
- ``steady_state``: final error and settling time after t_set (scheme 3, 40 Hz).
- ``parity``: 3-link / 2-link error ratios on the same Cartesian paths.
- ``jdn_study``: error / Jacobian-difference-norm ratio over time on seeded random
  trajectories (Figures 44–46) and how well the JDN predicts the error.
- ``baselines``: FIKM against pseudo-inverse, DLS, SDLS and Jacobian transpose (tracking,
  steady state, joint-speed peaks near singularities and for unreachable targets, µs/step).
- ``link_compensation``: the per-link normalisation option against the default (§4.3.1).
- ``spatial``: the SM² 7-DOF arm with 6-D targets at 15 and 40 Hz (§6.4), FIKM vs DLS.

``verdicts(data)`` states for each claim of SPEC §5.6.3 / §4.7 whether this run reproduces it;
``run(name, out_dir)`` / ``run_all(out_dir)`` write CSV/JSON/PNG atomically.
"""

from __future__ import annotations

import csv
import io
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import InputError

T_SET, T_END, RATE = 5.0, 7.0, 40.0
STEADY_TOL = 1e-3
"""Zero steady-state acceptance: final error below 1e-3 in at t_end (SPEC §4.7.4)."""
SETTLE_TOL = 0.01
"""Error band [in] for the settling time after t_set."""


#: why a claim may not reproduce: (regex on the claim, what it depends on); read by the
#: reproduction report (:mod:`fuzzyarm.experiments.reproduce`)
CLAIM_REASONS = (
    (r"^Scheme 3 improves", "Reconstructed FIKM parameters (SPEC §8 items 1–6); no set within "
     "the recovery's bounds makes it hold (see the recovery section)."),
    (r"^Integral error ordering", "Reconstructed FIKM parameters (SPEC §8 items 1–6); the "
     "recovered report-fit set changes it (see the recovery section)."),
    (r"^Convergence takes about", "The speed of convergence is set by the reconstructed ρ "
     "partition and filter (SPEC §8 items 3, 5); the report judged it from lost plots."),
    (r"^No significant relation", "Depends on the reconstructed error partition and ρ cells "
     "(SPEC §8 items 3–4)."),
    (r"^The 7-DOF robot", "The EQ 3-22 weighting on 6 rows has a small per-cycle gain "
     "(λ_min 0.04–0.13 under the reconstruction): 30 cycles at 15 Hz are too few "
     "(docs/fikm.md, 'Why 6-D convergence is slow')."),
    (r".", "Depends on the reconstructed FIKM parameters (SPEC §8 items 1–6)."),
)


@dataclass(frozen=True)
class Benchmark:
    """One benchmark run: robot preset, start joint angles q0 [rad], Cartesian target [in].

    ``via`` set → three-point trajectory (two quarter ellipses, SPEC §5.3), else a straight
    line with velocity profile. Both reach the target at t_set.
    """

    number: int
    name: str
    robot: str
    q0: tuple[float, ...]
    target: tuple[float, float]
    via: tuple[float, float] | None = None

    @property
    def label(self) -> str:
        return f"#{self.number} {self.name}"

    def trajectory(self, robot, t_set: float = T_SET):
        from fuzzyarm.sim import ellipse3, linear_profile

        x0 = robot.fk(np.asarray(self.q0, dtype=float))
        if self.via is None:
            return linear_profile(x0, self.target, t_set)
        return ellipse3(x0, self.via, self.target, t_set)


# Start tips (30,-20), (45,10), (77,-12), (15,-10), (60,-40), (-50,-30) in; the 3-link wrist
# link points 0.5 rad left of the radial direction. #7 is the report's legible Example 3,
# #8 passes the fully stretched-out singularity (via point on the reach circle).
_PATHS = (
    ("easy", (20.0, 45.0), None),
    ("short", (50.0, 25.0), None),
    ("stretched pass", (77.0, 12.0), None),
    ("near the base", (-10.0, 15.0), None),
    ("long diagonal", (-30.0, 60.0), None),
    ("sweep below", (50.0, -30.0), None),
    ("example 3 (3-point)", (30.0, 30.0), (60.0, 0.0)),
    ("through stretched-out", (30.0, 30.0), "reach"),
)
_Q0 = {
    "planar2": ((-1.6913, 2.2065), (-0.738, 1.9134), (-0.3826, 0.456), (-1.9315, 2.687),
                (-1.0358, 0.8957), (-3.3553, 1.5083), (-2.0, 2.2), (-2.0, 2.2)),
    "planar3": ((-1.7929, 2.274, -0.5691), (-0.8198, 1.9735, -0.435), (-0.4401, 0.512, 0.2735),
                (-2.1261, 2.7679, -0.7298), (-1.0905, 0.9409, 0.0615),
                (-3.4212, 1.5599, -0.2398), (-2.0, 2.2, 0.0), (-2.0, 2.2, 0.0)),
}
_REACH = {"planar2": 80.0, "planar3": 81.01}
BENCHMARKS: tuple[Benchmark, ...] = tuple(
    Benchmark(k + 1, name, robot, q0, target,
              (_REACH[robot], 0.0) if via == "reach" else via)
    for robot, starts in _Q0.items()
    for k, ((name, target, via), q0) in enumerate(zip(_PATHS, starts, strict=True))
)
ROBOTS = tuple(_Q0)


def benchmarks(robot: str | None = None, quick: bool = False) -> list[Benchmark]:
    """The fixed benchmark set (optionally one robot; ``quick``: #1, #3, #7, #8 only)."""
    keep = {1, 3, 7, 8} if quick else None
    return [b for b in BENCHMARKS
            if (robot is None or b.robot == robot) and (keep is None or b.number in keep)]


def simulate_benchmark(bench: Benchmark, method: str = "fikm", rate: float = RATE,
                       t_end: float = T_END, **options):
    """Run one benchmark with an IK method (``make_solver`` options) → ``SimResult``."""
    from fuzzyarm.ik import make_solver
    from fuzzyarm.kinematics import preset
    from fuzzyarm.sim import simulate

    robot = preset(bench.robot)
    solver = make_solver(method, robot, **options)
    return simulate(robot, solver, bench.trajectory(robot), np.asarray(bench.q0, float),
                    rate=rate, t_set=T_SET, t_end=t_end)


def _row(bench: Benchmark, result, **extra) -> dict:
    m = result.metrics(tol=SETTLE_TOL)
    rate = float(result.config["rate"])
    peak = float(np.abs(result.dq).max() * rate) if len(result.dq) else 0.0
    return {
        "robot": bench.robot, "trajectory": bench.number, "name": bench.name, **extra,
        "max_error": m["max_error"], "integral_error": m["integral_error"],
        "final_error": m["final_error"], "settling_time": m["settling_time"],
        "oscillation": m["oscillation"], "status": m["status"],
        "peak_joint_speed": peak, "step_us": m["step_us"],
    }


def _tick(bar) -> None:
    if bar is not None:
        bar.update(1)


# ---- studies ---------------------------------------------------------------------------------
def tables_10_11(quick: bool = False, bar=None, params: dict | None = None) -> list[dict]:
    """Schemes 1/2/3 on every benchmark at 40 Hz (Tables 10 and 11); ``params``: FIKM
    parameters (``FIKMConfig`` names) for every run (default: the SPEC reconstruction)."""
    rows = []
    for bench in benchmarks(quick=quick):
        for scheme in (1, 2, 3):
            result = simulate_benchmark(bench, scheme=scheme, **(params or {}))
            rows.append(_row(bench, result, scheme=scheme))
            _tick(bar)
    return rows


def tables_12_13(quick: bool = False, bar=None, rates=(40.0, 60.0, 80.0),
                 params: dict | None = None) -> list[dict]:
    """Schemes 2 (dx filter off) and 3 (on) at 40/60/80 Hz (Tables 12 and 13)."""
    rows = []
    for bench in benchmarks(quick=quick):
        for scheme in (2, 3):
            for rate in rates:
                result = simulate_benchmark(bench, rate=rate, scheme=scheme, **(params or {}))
                rows.append(_row(bench, result, scheme=scheme, rate=rate))
                _tick(bar)
    return rows


def steady_state(rows_10_11: list[dict]) -> list[dict]:
    """Scheme 3 rows: final error, zero-steady-state verdict and settling time after t_set."""
    return [
        {"robot": r["robot"], "trajectory": r["trajectory"], "name": r["name"],
         "final_error": r["final_error"], "zero_steady_state": r["final_error"] < STEADY_TOL,
         "settling_time": r["settling_time"]}
        for r in rows_10_11 if r["scheme"] == 3
    ]


def parity(rows_10_11: list[dict]) -> list[dict]:
    """3-link / 2-link error ratios per trajectory and scheme (same Cartesian paths)."""
    return [
        {"trajectory": r["trajectory"], "name": r["name"], "scheme": r["scheme"],
         "max_error_2link": base["max_error"], "max_error_3link": r["max_error"],
         "integral_error_2link": base["integral_error"],
         "integral_error_3link": r["integral_error"],
         "max_ratio": r["max_error"] / base["max_error"],
         "integral_ratio": r["integral_error"] / base["integral_error"]}
        for base, r in _parity_pairs(rows_10_11)
    ]


def _parity_pairs(rows_10_11: list[dict]) -> list[tuple[dict, dict]]:
    """(2-link row, 3-link row) per trajectory and scheme, in the 3-link rows' order."""
    two = {(r["trajectory"], r["scheme"]): r for r in rows_10_11 if r["robot"] == "planar2"}
    return [(two[(r["trajectory"], r["scheme"])], r) for r in rows_10_11
            if r["robot"] == "planar3" and (r["trajectory"], r["scheme"]) in two]


class _Recorder:
    """Pass-through solver that keeps the displacement each FIKM step actually mapped."""

    def __init__(self, solver):
        self.solver, self.name, self.applied = solver, solver.name, []

    @property
    def diagnostics(self):
        return self.solver.diagnostics

    def reset(self, q0):
        self.applied = []
        self.solver.reset(q0)

    def step(self, q, dx):
        dq = self.solver.step(q, dx)
        self.applied.append(self.solver.applied_dx)
        return dq


def random_trajectories(count: int = 3, seed: int = 44) -> list[Benchmark]:
    """Seeded random 2-link linear-with-profile trajectories (start and target radii 20–72 in)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        q0 = (float(rng.uniform(-np.pi, np.pi)), float(rng.uniform(0.4, 2.6)))
        radius, angle = rng.uniform(20.0, 72.0), rng.uniform(-np.pi, np.pi)
        target = (float(radius * np.cos(angle)), float(radius * np.sin(angle)))
        out.append(Benchmark(k + 1, f"random {k + 1}", "planar2", q0, target))
    return out


def jdn_study(count: int = 3, seed: int = 44, bar=None, params: dict | None = None) -> dict:
    """Error / JDN over time on random trajectories (Figures 44–46), scheme 3 at 40 Hz.

    Returns {"series": [per trajectory: t, error, jdn, ratio, q], "summary": {...}} with the
    Pearson and Spearman correlation of error and JDN over all cycles and the R² of the best
    linear predictor of the error from the JDN.
    """
    from fuzzyarm.ik.analysis import effective_inverse, effective_jacobian, jdn
    from fuzzyarm.ik.fikm import FIKM
    from fuzzyarm.kinematics import preset
    from fuzzyarm.sim import simulate

    robot = preset("planar2")
    series, all_e, all_j = [], [], []
    for bench in random_trajectories(count, seed):
        rec = _Recorder(FIKM(robot, scheme=3, **(params or {})))
        res = simulate(robot, rec, bench.trajectory(robot), np.asarray(bench.q0), rate=RATE,
                       t_set=T_SET, t_end=T_END)
        q = res.q[:-1]
        J = robot.jacobian(q)
        F = effective_inverse(J, np.asarray(rec.applied), rec.solver.element_mapping,
                              robot.l_max)
        norms = jdn(J, effective_jacobian(F))
        err = np.linalg.norm(res.error[:-1], axis=1)
        ratio = np.divide(err, norms, out=np.full_like(err, np.nan), where=norms > 0)
        series.append({"trajectory": bench.number, "q0": bench.q0, "target": bench.target,
                       "t": res.t[:-1], "error": err, "jdn": norms, "ratio": ratio, "q": q})
        all_e.append(err[1:])
        all_j.append(norms[1:])
        _tick(bar)
    e, j = np.concatenate(all_e), np.concatenate(all_j)
    pearson = float(np.corrcoef(e, j)[0, 1]) if e.std() > 0 and j.std() > 0 else 0.0
    rank_e, rank_j = np.argsort(np.argsort(e)), np.argsort(np.argsort(j))
    spearman = float(np.corrcoef(rank_e, rank_j)[0, 1])
    worst = []
    for s in series:
        k_e, k_j = int(np.argmax(s["error"])), int(np.argmax(s["jdn"]))
        valid = np.where(np.isfinite(s["ratio"]) & (s["t"] > 0))[0]
        k_lo = int(valid[np.argmin(s["ratio"][valid])])
        k_hi = int(valid[np.argmax(s["ratio"][valid])])
        worst.append({"trajectory": s["trajectory"], "t_max_error": float(s["t"][k_e]),
                      "t_max_jdn": float(s["t"][k_j]), "t_min_ratio": float(s["t"][k_lo]),
                      "t_max_ratio": float(s["t"][k_hi]),
                      "q_max_error": s["q"][k_e].tolist(), "q_max_jdn": s["q"][k_j].tolist(),
                      "q_min_ratio": s["q"][k_lo].tolist(), "q_max_ratio": s["q"][k_hi].tolist()})
    ratio = e / np.where(j > 0, j, np.nan)
    summary = {"cycles": int(e.size), "pearson": pearson, "spearman": spearman,
               "r2": pearson**2, "median_ratio": float(np.nanmedian(ratio)), "worst": worst}
    return {"series": series, "summary": summary}


UNREACHABLE = {"planar2": (90.0, 10.0), "planar3": (90.0, 10.0)}
"""Targets beyond reach [in] (reach 80 and 81.01 in) for the baseline comparison."""
BASELINE_METHODS: dict[str, dict] = {
    "fikm": {"scheme": 3}, "pinv": {}, "dls": {}, "sdls": {}, "transpose": {},
}


def baselines(quick: bool = False, bar=None, params: dict | None = None) -> list[dict]:
    """FIKM (scheme 3) against the baseline solvers on the benchmarks and unreachable targets."""
    cases = list(benchmarks(quick=quick))
    for robot, target in UNREACHABLE.items():
        start = next(b for b in BENCHMARKS if b.robot == robot and b.number == 1)
        cases.append(Benchmark(9, "unreachable target", robot, start.q0, target))
    rows = []
    for bench in cases:
        for method, options in BASELINE_METHODS.items():
            options = {**options, **(params or {})} if method == "fikm" else options
            rows.append(_row(bench, simulate_benchmark(bench, method, **options), method=method))
            _tick(bar)
    return rows


def link_compensation(quick: bool = False, bar=None, params: dict | None = None) -> list[dict]:
    """3-link benchmarks with the per-link normalisation (§4.3.1) against the default."""
    rows = []
    for bench in benchmarks("planar3", quick=quick):
        for on in (False, True):
            result = simulate_benchmark(bench, scheme=3, **{**(params or {}),
                                                            "compensate_links": on})
            rows.append(_row(bench, result, compensate_links=on))
            _tick(bar)
    return rows


SPATIAL_TARGETS: tuple[tuple[float, ...], ...] = (
    (0.3, 0.2, -0.3, 0.1, 0.0, 0.2, 0.0),
    (-0.4, -0.2, 0.4, -0.2, 0.1, -0.3, 0.5),
    (0.6, 0.35, -0.2, 0.3, -0.2, 0.4, -0.6),
    (0.0, -0.3, 0.6, 0.0, 0.0, 0.0, 0.0),
)
"""SM² 7-DOF targets as joint offsets [rad] from ``q_home``; the task target is f(q_home + offset)
(position and orientation α, β, γ), reached by a straight task-space line with profile."""


ORIENTATION_TOL = 1e-3
"""rad: orientation tolerance of a reached 6-D target (with ``SETTLE_TOL`` in for position)."""
T_END_LONG = 25.0
"""s: extended hold of the 15/40-Hz scheme-3 spatial runs, to time convergence past t_end."""


def cycle_gain(robot, q, probe=(0.05, 1e-3), **params) -> np.ndarray:
    """Per-cycle task-space gain G (m, m) of the bare FIKM mapping (scheme 0) at ``q`` [rad].

    Column i is (f(q + dθ) − f(q)) / δ_i for the desired displacement δ_i·e_i, with δ_i =
    ``probe[0]`` in on position rows and ``probe[1]`` rad on orientation rows (inside the
    linear part of the element mapping). Near a target the closed loop shrinks the error by
    about (I − ρ̄·G) per cycle, so the smallest eigenvalue of G sets the convergence rate.
    """
    from fuzzyarm.ik.fikm import FIKM

    q = np.asarray(q, dtype=float)
    x0 = robot.fk(q)
    pos = set(int(i) for i in robot.position_rows)
    G = np.zeros((robot.m, robot.m))
    for i in range(robot.m):
        dx = np.zeros(robot.m)
        dx[i] = probe[0] if i in pos else probe[1]
        G[:, i] = (robot.fk(q + FIKM(robot, scheme=0, **params).step(q, dx)) - x0) / dx[i]
    return G


def _reached_after(res) -> float | None:
    """s after t_set from which position ≤ SETTLE_TOL in and orientation ≤ ORIENTATION_TOL."""
    from fuzzyarm.sim.metrics import settling_time

    err = res.x_ref - res.x
    pos = list(res.position_rows)
    ori = [i for i in range(err.shape[1]) if i not in pos]
    worst = np.maximum(np.linalg.norm(err[:, pos], axis=1) / SETTLE_TOL,
                       np.abs(err[:, ori]).max(axis=1) / ORIENTATION_TOL)
    return settling_time(res.t, worst, T_SET, 1.0)


def spatial(quick: bool = False, bar=None, rates=(15.0, 40.0),
            fikm_options: dict | None = None) -> list[dict]:
    """FIKM schemes 1/2/3 and DLS on the SM² 7-DOF arm with 6-D targets (SPEC §6.4).

    ``fikm_options``: FIKM parameters (``FIKMConfig`` names) for every FIKM run (ablations).

    FIKM rows also give the convergence mechanism: ``gain_min``/``gain_max`` (extreme real
    eigenvalues of ``cycle_gain`` at the final configuration), ``cycles_after_t_set``,
    ``detected_after_t_set`` (cycles with the oscillation detector on) and ``rho_after_t_set``
    (mean ρ̄); scheme-3 rows ``reached_after`` [s after t_set] in a run held to T_END_LONG.
    """
    from fuzzyarm.ik import make_solver
    from fuzzyarm.kinematics import preset
    from fuzzyarm.sim import linear_profile, simulate

    robot = preset("sm2")
    q0 = robot.q_home.copy()
    rows = []
    for k, offset in enumerate(SPATIAL_TARGETS[:2] if quick else SPATIAL_TARGETS, start=1):
        traj = linear_profile(robot.fk(q0), robot.fk(q0 + np.asarray(offset)), T_SET)
        for rate in rates:
            extra = dict(fikm_options or {})
            for method, options in (("fikm", {"scheme": 1, **extra}),
                                    ("fikm", {"scheme": 2, **extra}),
                                    ("fikm", {"scheme": 3, **extra}), ("dls", {})):
                res = simulate(robot, make_solver(method, robot, **options), traj, q0,
                               rate=rate, t_set=T_SET, t_end=T_END)
                m = res.metrics(tol=SETTLE_TOL)
                row = {
                    "robot": "sm2", "target": k, "rate": rate, "method": method,
                    "scheme": options.get("scheme"), "max_error": m["max_error"],
                    "final_error": m["final_error"],
                    "max_orientation_error": m["max_orientation_error"],
                    "final_orientation_error": m["final_orientation_error"],
                    "status": m["status"], "step_us": m["step_us"],
                    "gain_min": None, "gain_max": None, "cycles_after_t_set": None,
                    "detected_after_t_set": None, "rho_after_t_set": None,
                    "reached_after": None,
                }
                if method == "fikm":
                    eig = np.linalg.eigvals(cycle_gain(robot, res.q[-1], **extra)).real
                    after = res.t[:-1] >= T_SET - 1e-9  # cycles commanded from t_set on
                    diag = res.diagnostics
                    row |= {"gain_min": float(eig.min()), "gain_max": float(eig.max()),
                            "cycles_after_t_set": int(after.sum()),
                            "detected_after_t_set": int(np.sum(diag["oscillating"][after])),
                            "rho_after_t_set": float(np.mean(diag["rho_filtered"][after]))}
                if options.get("scheme") == 3:
                    long = simulate(robot, make_solver(method, robot, **options), traj, q0,
                                    rate=rate, t_set=T_SET, t_end=T_END_LONG)
                    row["reached_after"] = _reached_after(long)
                rows.append(row)
                _tick(bar)
    return rows


# ---- verdicts ---------------------------------------------------------------------------------
def _pairs(rows, key_a, key_b, field="scheme"):
    """Per (robot, trajectory): rows with field == key_a and == key_b."""
    table = {}
    for r in rows:
        table.setdefault((r["robot"], r["trajectory"]), {})[r[field]] = r
    return [(v[key_a], v[key_b]) for v in table.values() if key_a in v and key_b in v]


def _share(flags: Iterable[bool]) -> tuple[int, int]:
    flags = list(flags)
    return sum(flags), len(flags)


def _verdict(claim: str, ok: bool, detail: str, margin: float) -> dict:
    """A claim's verdict; ``margin``: how far it is from flipping, > 0 when it holds and
    < 0 when not (a share above its threshold, a log ratio to its bound, …; see
    :func:`verdicts`), for the parameter recovery's objective."""
    margin = float(margin) if math.isfinite(margin) else (1.0 if ok else -1.0)
    return {"claim": claim, "reproduced": bool(ok), "detail": detail, "margin": margin}


def _log_margin(value: float, bound: float, below: bool = True) -> float:
    """log10(bound / value) when ``value`` must stay below ``bound`` (else the reverse);
    non-positive or non-finite values count as a decade on the wrong side."""
    if not (math.isfinite(value) and value > 0):
        return -1.0 if below else 1.0
    return math.log10(bound / value) if below else math.log10(value / bound)


def verdicts(data: dict) -> list[dict]:
    """One verdict per report claim that the studies in ``data`` can judge."""
    out = []
    t10 = data.get("tables_10_11") or []
    if t10:
        s31 = _pairs(t10, 3, 1)
        big = sorted(s31, key=lambda p: -p[0]["integral_error"])[: max(1, len(s31) // 2)]
        k, n = _share(b["max_error"] < a["max_error"] and b["integral_error"]
                      < a["integral_error"] for a, b in s31)
        kb, nb = _share(b["integral_error"] < 0.5 * a["integral_error"] for a, b in big)
        out.append(_verdict(
            "Scheme 3 improves results considerably for most trajectories, especially those "
            "with large error (§5.6.3)", k > n / 2 and kb > nb / 2,
            f"scheme 3 lowers max and integral error vs scheme 1 on {k}/{n} runs; halves the "
            f"integral error on {kb}/{nb} of the larger-error half",
            min(k / n - 0.5, kb / nb - 0.5)))
        s21 = _pairs(t10, 1, 2)
        for key, word, claim in (
            ("max_error", "increases", "Oscillation detection without the dx filter increases "
                                       "the maximum error (§5.6.3)"),
            ("integral_error", "decreases", "Oscillation detection decreases the integral error "
                                            "for most trajectories (§5.6.3)"),
        ):
            # runs where detection never acted give identical errors: judged on the others
            acted = [(a, b) for a, b in s21 if not math.isclose(a[key], b[key], rel_tol=1e-6)]
            k, n = _share((b[key] > a[key]) == (word == "increases") for a, b in acted)
            out.append(_verdict(claim, n > 0 and k > n / 2,
                                f"scheme 2 {word} the {key.replace('_', ' ')} vs scheme 1 on "
                                f"{k}/{n} runs where detection changed the result "
                                f"({len(s21) - n} unchanged)", k / n - 0.5 if n else -0.5))
        s32 = _pairs(t10, 2, 3)
        k, n = _share(b["max_error"] < a["max_error"] and b["integral_error"]
                      < a["integral_error"] for a, b in s32)
        out.append(_verdict(
            "dx low-pass filtering decreases both maximum and integral error for most "
            "trajectories (§5.6.3)", k > n / 2,
            f"scheme 3 < scheme 2 in both errors on {k}/{n} runs", k / n - 0.5))
        k, n = _share(a["integral_error"] > b["integral_error"] > c["integral_error"]
                      for (a, b), (_, c) in zip(_pairs(t10, 1, 2), _pairs(t10, 2, 3),
                                                strict=True))
        out.append(_verdict(
            "Integral error ordering scheme 1 > 2 > 3 as in the legible Table 11 column "
            "(26.88, 14.03, 5.26 in·s)", k > n / 2, f"ordering holds on {k}/{n} runs",
            k / n - 0.5))
    ss = data.get("steady_state")
    if ss:
        bad = [f"{r['robot']} #{r['trajectory']}" for r in ss if not r["zero_steady_state"]]
        out.append(_verdict(
            "Zero steady-state error (final error < 1e-3 in at t_end = 7 s, §4.7.4)", not bad,
            f"{len(ss) - len(bad)}/{len(ss)} scheme-3 runs below 1e-3 in"
            + (f"; not: {', '.join(bad)}" if bad else "")
            + f"; largest {max(r['final_error'] for r in ss):.2e} in",
            _log_margin(max(r["final_error"] for r in ss), STEADY_TOL)))
        settle = [r["settling_time"] for r in ss if r["settling_time"] is not None]
        med = float(np.median(settle)) if settle else math.inf
        out.append(_verdict(
            "Convergence takes about 0.5 s after t_set at 40 Hz (§4.7.4)", 0.25 <= med <= 1.0,
            f"median settling time into {SETTLE_TOL} in: {med:.3f} s "
            f"(range {min(settle):.3f}–{max(settle):.3f} s)" if settle else "never settled",
            min(_log_margin(med, 0.25, below=False), _log_margin(med, 1.0))))
    t12 = data.get("tables_12_13")
    if t12:
        def rate_steps(scheme):
            table = {}
            for r in t12:
                if r["scheme"] == scheme:
                    table.setdefault((r["robot"], r["trajectory"]), {})[r["rate"]] = r
            steps = []
            for by_rate in table.values():
                rates = sorted(by_rate)
                steps += [(by_rate[a], by_rate[b]) for a, b in itertools.pairwise(rates)]
            return steps
        both = {s: [b["max_error"] < a["max_error"] and b["integral_error"] < a["integral_error"]
                    for a, b in rate_steps(s)] for s in (2, 3)}
        k3, n3 = _share(both[3])
        out.append(_verdict(
            "Full scheme: errors decrease with higher f_c (40 → 60 → 80 Hz) (§5.6.3)",
            k3 >= 0.75 * n3, f"both errors fall on {k3}/{n3} frequency increases (scheme 3)",
            k3 / n3 - 0.75 + 1e-9))
        rise = [not (b["max_error"] <= a["max_error"] and b["integral_error"]
                     <= a["integral_error"]) for a, b in rate_steps(2)]
        kr, nr = _share(rise)
        out.append(_verdict(
            "Oscillation detection alone: at higher frequencies errors rise for some "
            "trajectories (§5.6.3)", kr > 0,
            f"max or integral error rises on {kr}/{nr} frequency increases (scheme 2)",
            kr / nr if kr else -0.5 / nr))
        k2, n2 = _share(both[2])
        out.append(_verdict(
            "Only the dx-filtered scheme improves both errors for almost every frequency "
            "increase (§5.6.3)", k3 >= 0.75 * n3 and k3 / max(n3, 1) > k2 / max(n2, 1),
            f"both errors fall on {k3}/{n3} increases with the filter, {k2}/{n2} without",
            min(k3 / n3 - 0.75 + 1e-9, k3 / max(n3, 1) - k2 / max(n2, 1))))
    par = data.get("parity")
    if par:
        ratios = np.array([[p["max_ratio"], p["integral_ratio"]] for p in par])
        med = np.median(ratios, axis=0)
        out.append(_verdict(
            "2-link and 3-link errors are of the same magnitude (§5.6.3)",
            bool(np.all((med > 0.5) & (med < 2.0))),
            f"median 3-link/2-link ratio: max error {med[0]:.2f}, integral {med[1]:.2f} "
            f"(range {ratios.min():.2f}–{ratios.max():.2f})",
            min(min(_log_margin(m, 0.5, below=False), _log_margin(m, 2.0)) for m in med)))
    s3 = [r for r in t10 if r["scheme"] == 3]
    sing = [r for r in s3 if r["name"] == "through stretched-out"]
    if sing:
        rest = float(np.median([r["max_error"] for r in s3 if r not in sing]))
        ok = all(r["status"] != "nan" and r["final_error"] < STEADY_TOL
                 and r["max_error"] > 3 * rest for r in sing)
        out.append(_verdict(
            "Near singular positions performance degrades (large errors locally) but there is "
            "no total failure (§4.7.1)", ok,
            "singular pass max error " + ", ".join(f"{r['max_error']:.2f}" for r in sing)
            + f" in vs median {rest:.2f} in elsewhere; final errors "
            + ", ".join(f"{r['final_error']:.1e}" for r in sing),
            min((-1.0 if r["status"] == "nan" else
                 min(_log_margin(r["final_error"], STEADY_TOL),
                     _log_margin(r["max_error"], 3 * rest, below=False))) for r in sing)))
    aligned = data.get("aligned")
    if aligned:
        out.append(_verdict(
            "All links aligned and dx along the links: no motion (§4.7.2)",
            aligned["dq_norm"] == 0.0 and aligned["dq_norm_dither"] > 0.0,
            f"|dq| = {aligned['dq_norm']:.1e} rad; with the dithering option "
            f"{aligned['dq_norm_dither']:.1e} rad",
            1.0 if aligned["dq_norm"] == 0.0 and aligned["dq_norm_dither"] > 0.0 else -1.0))
    base = data.get("baselines")
    if base:
        near = [r for r in base if r["name"] in ("through stretched-out", "unreachable target")]
        pairs = _pairs(near, "fikm", "pinv", field="method")
        k, n = _share(a["peak_joint_speed"] < b["peak_joint_speed"] for a, b in pairs)
        out.append(_verdict(
            "Near the stretched-out position the FIKM moves much more smoothly than "
            "conventional IK (§6.5)", n > 0 and k == n,
            f"FIKM peak joint speed below the pseudo-inverse's on {k}/{n} singular-pass and "
            "unreachable-target runs (rad/s: "
            + ", ".join(f"{a['peak_joint_speed']:.3g} vs {b['peak_joint_speed']:.3g}"
                        for a, b in pairs) + ")",
            min((_log_margin(a["peak_joint_speed"], b["peak_joint_speed"]) for a, b in pairs),
                default=-1.0)))
    comp = data.get("link_compensation")
    if comp:
        pairs = _pairs(comp, False, True, field="compensate_links")
        change = np.array([b["integral_error"] / a["integral_error"] - 1 for a, b in pairs])
        worse = int(np.sum(change > 0))
        out.append(_verdict(
            "Per-link compensation: no significant difference, sometimes worse (§4.3.1)",
            bool(np.median(np.abs(change)) < 0.25 and worse > 0),
            f"median |Δ integral error| {np.median(np.abs(change)):.0%}; worse on "
            f"{worse}/{len(pairs)} 3-link runs",
            min(_log_margin(float(np.median(np.abs(change))), 0.25),
                worse / len(pairs) if worse else -0.5 / len(pairs))))
    sp = data.get("spatial")
    if sp:
        out.append(_spatial_verdict(sp))
    jd = data.get("jdn")
    if jd:
        s = jd["summary"]
        out.append(_verdict(
            "No significant relation between error and JDN that would predict the error "
            "(§4.7.5)", s["r2"] < 0.25,
            f"R² = {s['r2']:.3f} (Pearson {s['pearson']:.2f}, Spearman {s['spearman']:.2f}) "
            f"over {s['cycles']} cycles", 0.25 - s["r2"]))
    return out


def _spatial_verdict(rows: list[dict]) -> dict:
    """§6.4 verdict at 15 Hz, with the convergence mechanism measured by ``spatial``."""
    def span(values, fmt):
        values = [v for v in values if v is not None]
        lo, hi = min(values), max(values)
        return format(lo, fmt) if format(lo, fmt) == format(hi, fmt) else \
            f"{format(lo, fmt)}–{format(hi, fmt)}"

    s3 = {rate: [r for r in rows if r["method"] == "fikm" and r["scheme"] == 3
                 and r["rate"] == rate] for rate in (15.0, 40.0)}
    runs, fast = s3[15.0], s3[40.0]
    good = [r for r in runs if r["final_error"] < SETTLE_TOL
            and r["final_orientation_error"] < ORIENTATION_TOL]
    detail = (f"{len(good)}/{len(runs)} targets; final position errors "
              + ", ".join(f"{r['final_error']:.1e}" for r in runs) + " in")
    if runs:
        reached = [r["reached_after"] for r in runs]
        detail += (
            f". Mechanism (inherent in the reconstructed scheme): the EQ 3-22 mapping's per-cycle "
            f"gain on the 6×7 task has smallest eigenvalue λ_min = "
            f"{span([r['gain_min'] for r in runs], '.3f')} (largest "
            f"{span([r['gain_max'] for r in runs], '.2f')}), so near the target the error "
            f"shrinks by only ≈ ρ̄·λ_min per cycle: time constant 1/(f·λ_min) = "
            f"{span([1.0 / (r['rate'] * r['gain_min']) for r in runs], '.2f')} s at 15 Hz "
            f"against {T_END - T_SET:g} s ({runs[0]['cycles_after_t_set']} cycles) from t_set "
            f"to t_end; the oscillation detector, tripped by sign flips of small joint steps "
            f"as the fast modes ring, was on (ρ → S, VS) for "
            + ", ".join(str(r["detected_after_t_set"]) for r in runs)
            + f" of those cycles. Zero steady-state error still holds: held to "
            f"{T_END_LONG:g} s every target is reached "
            + (span(reached, ".1f") if None not in reached else "(not all)")
            + " s after t_set")
    if fast:
        detail += (f" (40 Hz: final ≤ {max(r['final_error'] for r in fast):.0e} in, reached "
                   f"{span([r['reached_after'] for r in fast], '.2f')} s after t_set)")
    margin = min((min(_log_margin(r["final_error"], SETTLE_TOL),
                      _log_margin(r["final_orientation_error"], ORIENTATION_TOL))
                  for r in runs), default=-1.0)
    return _verdict(
        "The 7-DOF robot in 6-D space works at 15 Hz (§6.4): scheme 3 reaches 6-D targets "
        "(final error < 0.01 in, < 1e-3 rad at t_end)", len(good) == len(runs) > 0, detail,
        margin)


def aligned_links(params: dict | None = None) -> dict:
    """The aligned-links case (§4.7.2): stretched 2-link arm, dx along the links."""
    from fuzzyarm.ik.fikm import FIKM
    from fuzzyarm.kinematics import preset

    robot = preset("planar2")
    q, dx = np.zeros(2), np.array([-0.5, 0.0])
    plain = FIKM(robot, **(params or {})).step(q, dx)
    dithered = FIKM(robot, **{**(params or {}), "dither": True}).step(q, dx)
    return {"dq_norm": float(np.linalg.norm(plain)),
            "dq_norm_dither": float(np.linalg.norm(dithered))}


# ---- output -----------------------------------------------------------------------------------
def _csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    if rows:
        keys = list(dict.fromkeys(k for r in rows for k in r))
        writer = csv.DictWriter(buf, fieldnames=keys, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})
    return buf.getvalue()


def report_table(rows: list[dict], key: str, columns: str = "scheme") -> str:
    """Markdown table in the report's layout: one row per ``columns`` value (scheme, or
    (scheme, rate)), one column per robot/trajectory; ``key`` values with oscillation marks."""
    def col(r):
        return (r["scheme"], r["rate"]) if columns == "rate" else r["scheme"]

    trajs = list(dict.fromkeys((r["robot"], r["trajectory"]) for r in rows))
    heads = [f"{'2L' if rb == 'planar2' else '3L'} #{t}" for rb, t in trajs]
    lines = ["| " + " | ".join(["scheme" + (" @ f_c" if columns == "rate" else ""), *heads])
             + " |", "|" + "---|" * (len(heads) + 1)]
    for c in sorted(dict.fromkeys(col(r) for r in rows)):
        label = f"{c[0]} @ {c[1]:g} Hz" if columns == "rate" else str(c)
        cells = []
        for tr in trajs:
            r = next(r for r in rows if (r["robot"], r["trajectory"]) == tr and col(r) == c)
            cells.append(f"{r[key]:.3g}{r['oscillation']}")
        lines.append("| " + " | ".join([label, *cells]) + " |")
    return "\n".join(lines) + "\n"


TABLE_11_COLUMN = (26.8828, 14.0296, 5.2561)
"""The one legible column of Table 11: integral error [in·s] of schemes 1, 2, 3 (SPEC §5.6.3;
very probably trajectory #6)."""


def table_11_beside_ours(rows: list[dict]) -> str:
    """Markdown: the legible Table 11 column beside ours for trajectory #6 of each arm and
    the median over the benchmark set, as values and as ratios to scheme 3."""
    heads = ["report (#6?)"]
    cols = [list(TABLE_11_COLUMN)]
    for robot in dict.fromkeys(r["robot"] for r in rows):
        six = {r["scheme"]: r["integral_error"] for r in rows
               if r["robot"] == robot and r["trajectory"] == 6}
        if len(six) == 3:
            heads.append(f"{'2L' if robot == 'planar2' else '3L'} #6")
            cols.append([six[k] for k in (1, 2, 3)])
    ratios = []
    for k in (1, 2, 3):
        per = [a["integral_error"] / b["integral_error"] for a in rows if a["scheme"] == k
               for b in rows if b["scheme"] == 3 and (b["robot"], b["trajectory"])
               == (a["robot"], a["trajectory"]) and b["integral_error"] > 0]
        ratios.append(float(np.median(per)) if per else float("nan"))
    lines = ["Table 11's legible column beside ours (integral error, in·s; ratio to scheme 3 "
             "in brackets)", "",
             "| scheme | " + " | ".join([*heads, "median ratio, all runs"]) + " |",
             "|" + "---|" * (len(heads) + 2)]
    for k in range(3):
        cells = [f"{c[k]:.4g} ({c[k] / c[2]:.2f})" for c in cols]
        lines.append(f"| {k + 1} | " + " | ".join([*cells, f"{ratios[k]:.2f}"]) + " |")
    return "\n".join(lines) + "\n"


def _write(out: Path, name: str, data) -> Path:
    from fuzzyarm.infra.files import atomic_write, dumps_json

    if name.endswith(".csv"):
        return atomic_write(out / name, _csv(data))
    if name.endswith(".md"):
        return atomic_write(out / name, data)
    return atomic_write(out / name, dumps_json(data, indent=2) + "\n")


def _example_results(out: Path, params: dict | None = None, quick: bool = False) -> list[Path]:
    """Save the path/error runs drawn in the figures (2-link and 3-link #3, Example 3 (#7)
    and #8; ``quick``: the 2-link Example 3 only)."""
    paths = []
    shown = [b for b in BENCHMARKS if b.number in ((7,) if quick else (3, 7, 8))
             and (b.robot == "planar2" or not quick)]
    for bench in shown:
        for scheme in (1, 3):
            result = simulate_benchmark(bench, scheme=scheme, **(params or {}))
            paths.append(result.save(out / "runs" / f"{bench.robot}_{bench.number}_s{scheme}.npz"))
    return paths


STUDY_NAMES = ("tables-10-11", "tables-12-13", "steady-state", "parity", "jdn", "baselines",
               "link-compensation", "spatial", "all")
_NEEDS = {
    "tables-10-11": ("tables_10_11",), "steady-state": ("tables_10_11",),
    "parity": ("tables_10_11",), "tables-12-13": ("tables_12_13",), "jdn": ("jdn",),
    "baselines": ("baselines",), "link-compensation": ("link_compensation",),
    "spatial": ("spatial",),
}


def plan_size(name: str, quick: bool = False) -> int:
    """Number of simulation runs a study performs (for a progress bar)."""
    nb = len(benchmarks(quick=quick))
    sizes = {"tables_10_11": 3 * nb, "tables_12_13": 6 * nb, "jdn": 2 if quick else 3,
             "baselines": 5 * (nb + len(UNREACHABLE)),
             "link_compensation": 2 * len(benchmarks("planar3", quick=quick)),
             "spatial": 8 * (2 if quick else len(SPATIAL_TARGETS))}
    parts = set(sizes) if name == "all" else set(_NEEDS[name])
    return sum(sizes[p] for p in parts)


def run(name: str, out_dir, quick: bool = False, progress: bool = False,
        params: dict | None = None) -> dict:
    """Run one study (or "all") into ``out_dir``, with a tqdm bar counting simulation runs
    when ``progress``; ``params``: FIKM parameters (``FIKMConfig`` names, e.g. a parameter
    set of :mod:`fuzzyarm.ik.params`) for every FIKM run. Returns {"files", "claims"}."""
    from tqdm import tqdm

    if name not in STUDY_NAMES:
        raise InputError(f"unknown FIKM study {name!r}; valid: {', '.join(STUDY_NAMES)}")
    with tqdm(total=plan_size(name, quick), desc=f"fikm {name}", unit="run",
              disable=not progress) as bar:
        return _run(name, Path(out_dir), quick, bar, params or {})


def _run(name: str, out: Path, quick: bool, bar, params: dict) -> dict:
    from fuzzyarm.report import fikm_figures as figs

    parts = set(_NEEDS) if name == "all" else {name}
    needs = {p for part in parts for p in _NEEDS[part]}
    data: dict = {}
    files: list[Path] = []
    if "tables_10_11" in needs:
        data["tables_10_11"] = tables_10_11(quick, bar, params)
        data["steady_state"] = steady_state(data["tables_10_11"])
        data["parity"] = parity(data["tables_10_11"])
        if name in ("all", "tables-10-11"):
            t10 = data["tables_10_11"]
            files += [_write(out, "tables_10_11.csv", t10), _write(
                out, "tables_10_11.md",
                "Table 10 (max error, in)\n\n" + report_table(t10, "max_error")
                + "\nTable 11 (integral error, in·s)\n\n" + report_table(t10, "integral_error")
                + "\n" + table_11_beside_ours(t10))]
            files += figs.scheme_tables(data["tables_10_11"], out / "fikm_tables_10_11.png")
            runs = _example_results(out, params, quick)
            files += runs + figs.example_figures(runs, out)
        if name in ("all", "steady-state"):
            files += [_write(out, "steady_state.csv", data["steady_state"])]
            files += figs.steady_state_figure(data["steady_state"],
                                              out / "fikm_steady_state.png", STEADY_TOL)
        if name in ("all", "parity"):
            files += [_write(out, "parity.csv", data["parity"])]
            files += figs.paired_figure(
                _parity_pairs(data["tables_10_11"]), ("2-link", "3-link"),
                "2-link vs 3-link, schemes 1-3, 40 Hz (§5.6.3 parity)", out / "fikm_parity.png")
        data["aligned"] = aligned_links(params)
    if "tables_12_13" in needs:
        data["tables_12_13"] = tables_12_13(quick, bar, params=params)
        t12 = data["tables_12_13"]
        files += [_write(out, "tables_12_13.csv", t12), _write(
            out, "tables_12_13.md",
            "Table 12 (max error, in)\n\n" + report_table(t12, "max_error", "rate")
            + "\nTable 13 (integral error, in·s)\n\n"
            + report_table(t12, "integral_error", "rate"))]
        files += figs.frequency_figure(data["tables_12_13"], out / "fikm_tables_12_13.png")
    if "jdn" in needs:
        data["jdn"] = jdn_study(count=2 if quick else 3, bar=bar, params=params)
        rows = [{"trajectory": s["trajectory"], "t": t, "error": e, "jdn": j, "ratio": r}
                for s in data["jdn"]["series"]
                for t, e, j, r in zip(s["t"], s["error"], s["jdn"], s["ratio"], strict=True)]
        files += [_write(out, "jdn.csv", rows), _write(out, "jdn_summary.json",
                                                       data["jdn"]["summary"])]
        files += figs.jdn_figure(data["jdn"]["series"], out / "fikm_jdn_ratio.png")
    if "baselines" in needs:
        data["baselines"] = baselines(quick, bar, params)
        files += [_write(out, "baselines.csv", data["baselines"])]
        files += figs.baseline_figure(data["baselines"], out / "fikm_baselines.png")
    if "link_compensation" in needs:
        data["link_compensation"] = link_compensation(quick, bar, params)
        files += [_write(out, "link_compensation.csv", data["link_compensation"])]
        files += figs.paired_figure(
            _pairs(data["link_compensation"], False, True, field="compensate_links"),
            ("l_max normalisation", "per-link compensation"),
            "3-link, scheme 3: per-link compensation (§4.3.1)",
            out / "fikm_link_compensation.png")
    if "spatial" in needs:
        data["spatial"] = spatial(quick, bar, fikm_options=params)
        files += [_write(out, "spatial.csv", data["spatial"])]
        files += figs.spatial_figure(data["spatial"], out / "fikm_spatial.png")
    claims = verdicts(data)
    files.append(_write(out, "claims.json", claims))
    return {"files": [str(f) for f in files], "claims": claims}


def run_all(out_dir, quick: bool = False, progress: bool = True) -> dict:
    """Every FIKM study into ``out_dir`` (CSV, JSON, PNG) with the SPEC reconstruction, then
    the parameter recovery's outcome (:mod:`fuzzyarm.experiments.fikm_recovery`, from the
    committed search, into ``out_dir/recovery``) and — unless ``quick`` — every claim judged
    again with the recovered parameter set ``report-fit`` (claims tagged with the set and
    their half).
    Returns files, claim verdicts and the recovery's Markdown section."""
    from fuzzyarm.experiments import fikm_recovery as rec
    from fuzzyarm.ik.params import load_params

    out = Path(out_dir)
    result = run("all", out, quick=quick, progress=progress)
    recovered = rec.write_report(rec.load_rows(), out / "recovery")
    if not quick:
        fitted, _ = rec.claims_at(load_params("report-fit"), quick)
        result["claims"] = [*result["claims"],
                            *({**c, "claim": f"{c['claim']} [report-fit parameters, "
                                             f"{rec.half(c['claim'])} half]"} for c in fitted)]
    result["files"] += recovered["files"]
    result["sections"] = [recovered["markdown"]]
    _write(out, "claims.json", result["claims"])
    _write(out, "summary.json", result)
    return result
