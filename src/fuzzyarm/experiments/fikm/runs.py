"""The FIKM study's runs (each returns tidy rows, list of dicts; units: inches, in·s,
seconds, rad/s):

- ``tables_10_11``: max and integral error of schemes 1/2/3 on the fixed benchmark set, with
  the oscillation marks ``*`` / ``+`` / ``-`` of SPEC §5.5.
- ``tables_12_13``: the same at 40, 60, 80 Hz for scheme 2 (dx filter off) and 3 (on).
- ``steady_state``: final error and settling time after t_set (scheme 3, 40 Hz).
- ``parity``: 3-link / 2-link error ratios on the same Cartesian paths.
- ``jdn_study``: error / Jacobian-difference-norm ratio over time on seeded random
  trajectories (Figures 44–46) and how well the JDN predicts the error.
- ``baselines``: FIKM against pseudo-inverse, DLS, SDLS and Jacobian transpose (tracking,
  steady state, joint-speed peaks near singularities and for unreachable targets, µs/step).
- ``link_compensation``: the per-link normalisation option against the default (§4.3.1).
- ``spatial``: the SM² 7-DOF arm with 6-D targets at 15 and 40 Hz (§6.4), FIKM vs DLS.
- ``aligned_links``: the aligned-links case (§4.7.2).
- ``thresholds``: schemes 2 and 3 at oscillation thresholds 3, 4, 5 (§4.6.2).
- ``p12_workspace``: the EQ 3-26 cross term p12 sampled over the 2- and 3-link workspaces.

``params``: FIKM parameters (``FIKMConfig`` names) for every FIKM run (default: the SPEC
reconstruction).
"""

from __future__ import annotations

import numpy as np

from fuzzyarm.experiments.fikm.data import (
    BASELINE_METHODS,
    BENCHMARKS,
    ORIENTATION_TOL,
    P12_SAMPLES,
    RATE,
    SETTLE_TOL,
    SPATIAL_TARGETS,
    STEADY_TOL,
    T_END,
    T_END_LONG,
    T_SET,
    THRESHOLDS,
    UNREACHABLE,
    Benchmark,
    benchmarks,
)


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
        for base, r in parity_pairs(rows_10_11)
    ]


def parity_pairs(rows_10_11: list[dict]) -> list[tuple[dict, dict]]:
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


def paired_rows(rows, key_a, key_b, field="scheme"):
    """Per (robot, trajectory): rows with field == key_a and == key_b."""
    table = {}
    for r in rows:
        table.setdefault((r["robot"], r["trajectory"]), {})[r[field]] = r
    return [(v[key_a], v[key_b]) for v in table.values() if key_a in v and key_b in v]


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


def thresholds(quick: bool = False, bar=None, params: dict | None = None) -> list[dict]:
    """Schemes 2 and 3 (detection on) on every benchmark at each oscillation threshold of
    ``THRESHOLDS`` (§4.6.2), with ``mid_count_share``: the share of cycles whose flag count
    lay in 3…5 (the report: such counts "rarely persist")."""
    rows = []
    for bench in benchmarks(quick=quick):
        for scheme in (2, 3):
            for threshold in THRESHOLDS:
                result = simulate_benchmark(bench, scheme=scheme,
                                            **{**(params or {}), "osc_threshold": threshold})
                flags = np.asarray(result.diagnostics.get("n_flags", ()), dtype=float)
                row = _row(bench, result, scheme=scheme, threshold=threshold)
                row["mid_count_share"] = (float(np.mean((flags >= 3) & (flags <= 5)))
                                          if flags.size else 0.0)
                rows.append(row)
                _tick(bar)
    return rows


def p12_workspace(samples: int = P12_SAMPLES, seed: int = 1995) -> list[dict]:
    """The EQ 3-26 cross term p12 (dx̂_1 = p11·dx_1 + p12·dx_2, ideal mapping) at joint angles
    drawn uniformly from [−π, π) for ``planar2`` and ``planar3``: one summary row per robot
    (mean, standard error, standard deviation, mean |p12|, 5th/95th percentile, share > 0;
    and p11's range, SPEC §4.5)."""
    from fuzzyarm.ik.analysis import p_matrix
    from fuzzyarm.kinematics import preset

    rng = np.random.default_rng(seed)
    rows = []
    for name in ("planar2", "planar3"):
        robot = preset(name)
        q = rng.uniform(-np.pi, np.pi, size=(samples, robot.n))
        P = p_matrix(robot.jacobian(q))
        p12, p11 = P[:, 0, 1], P[:, 0, 0]
        rows.append({
            "robot": name, "samples": samples, "p12_mean": float(p12.mean()),
            "p12_se": float(p12.std(ddof=1) / np.sqrt(samples)),
            "p12_std": float(p12.std(ddof=1)), "p12_abs_mean": float(np.abs(p12).mean()),
            "p12_p05": float(np.percentile(p12, 5)), "p12_p95": float(np.percentile(p12, 95)),
            "p12_positive": float(np.mean(p12 > 0)), "p11_min": float(p11.min()),
            "p11_max": float(p11.max()),
        })
    return rows
