"""How fast it all runs, against the tools one already uses: ratios measured in one process.

The reproduction's performance section. Three measurements, each as ratios against a
baseline timed in the same run (absolute times drift on shared machines):

- the FLC engine: one call of two of the report's controllers (the joint-1 error-only FLC,
  1 input / 7 rules; the FIKM element mapping, 2 inputs / 45 rules), fuzzyarm compiled
  against its own interpreter and every installed peer (pyfuzzylite, simpful,
  scikit-fuzzy; :mod:`fuzzyarm.experiments.flc_peers`; ``quick``: the interpreter only —
  importing and building the peers alone takes seconds);
- one FIKM cycle on the 7-DOF SM² (scheme 3) against a damped-least-squares cycle, and the
  cycle rate against the report's 15 Hz;
- the friction plant (5 kHz physics, 500 Hz servo, LuGre friction): simulated seconds per
  wall-clock second;
- the report's §6.5 proposal: the same two controllers exported as a C table
  (:mod:`fuzzyarm.deploy`, ``cc -O2``) against direct rule evaluation written in C and
  against fuzzyarm's compiled call from Python (left out without a C compiler ``cc``).

``run_all`` writes ``performance.csv`` and ``performance.md``; it judges no report claim.
"""

from __future__ import annotations

import contextlib
import io
import os
import platform
import time
import warnings
from pathlib import Path

import numpy as np

from fuzzyarm.experiments.results import StudyResult

CONTROLLERS = (("joint-1 error-only FLC (SPEC §3.3.1)", "joint1_error_only.fcl"),
               ("FIKM element mapping (SPEC §4.3)", "fikm_element.fcl"))
REPORT_RATE = 15.0
"""The report's FIKM rate on the 7-DOF arm [Hz] (§6.4)."""


def flc_rows(quick: bool) -> list[dict]:
    """Per controller and evaluator: µs per single call, and fuzzyarm's speed-up over it."""
    from fuzzyarm.experiments.flc_peers import PEERS, per_call, spec_of
    from fuzzyarm.fuzzy import load
    from fuzzyarm.infra import shipped

    rows = []
    budget = 0.05 if quick else 0.3
    for label, file in CONTROLLERS:
        ctl = load(shipped.DATA / "controllers" / file)
        spec = spec_of(ctl)
        names = list(spec["inputs"])
        rng = np.random.default_rng(0)
        singles = [tuple(float(rng.uniform(spec["inputs"][n][1][0], spec["inputs"][n][1][-1]))
                         for n in names) for _ in range(200)]
        compiled = ctl.compile()
        ours = per_call(compiled, singles, budget, rounds=3, min_calls=1)
        timed = {"fuzzyarm interpreter": per_call(
            lambda *x, c=ctl, n=names: c.evaluate(dict(zip(n, x, strict=True))), singles,
            budget, rounds=3, min_calls=1)}
        for peer, build in ({} if quick else PEERS).items():
            # peers print banners and notes: keep them out of fuzzyarm's output
            with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
                warnings.simplefilter("ignore")
                try:
                    single, _ = build(spec)
                except ImportError:
                    continue
                timed[peer] = per_call(single, singles, budget, rounds=3, min_calls=1)
        rows += [{"measure": f"FLC call, {label}", "ours": "fuzzyarm compiled",
                  "ours_us": ours * 1e6, "baseline": name, "baseline_us": t * 1e6,
                  "ratio": t / ours} for name, t in timed.items()]
    return rows


def per_cycle_us(solvers: dict, q: np.ndarray, dx: np.ndarray, calls: int = 2000,
                 repeats: int = 7, fewer: frozenset = frozenset()) -> dict[str, float]:
    """Best-of-``repeats`` mean time of one ``step(q, dx)`` per solver [µs], measured
    interleaved so that load from other processes affects every solver alike, after one
    discarded round (lazy compilation, caches); solvers named in ``fewer`` (slow
    references) take a twentieth of the ``calls``, at least 50."""
    best = dict.fromkeys(solvers, np.inf)
    for round_ in range(repeats + 1):
        for name, solver in solvers.items():
            n = max(calls // 20, 50) if name in fewer else calls
            start = time.perf_counter()
            for _ in range(n):
                solver.step(q, dx)
            if round_:
                best[name] = min(best[name], (time.perf_counter() - start) / n)
    return {name: t * 1e6 for name, t in best.items()}


def fikm_rows(quick: bool) -> list[dict]:
    """One SM² FIKM cycle (scheme 3) against one DLS cycle, interleaved best-of rounds."""
    from fuzzyarm.ik import make_solver
    from fuzzyarm.ik.fikm import FIKM
    from fuzzyarm.kinematics import preset

    robot = preset("sm2")
    q, dx = robot.q_home.copy(), np.zeros(robot.m)
    dx[list(robot.position_rows)] = 0.3
    solvers = {"fikm": FIKM(robot), "dls": make_solver("dls", robot)}
    t = per_cycle_us(solvers, q, dx, calls=300 if quick else 2000, repeats=3 if quick else 7)
    fikm_us, dls_us = t["fikm"], t["dls"]
    return [{"measure": "7-DOF IK cycle (SM², 6-D task)", "ours": "FIKM scheme 3",
             "ours_us": fikm_us, "baseline": "damped least squares (NumPy)",
             "baseline_us": dls_us, "ratio": dls_us / fikm_us},
            {"measure": "7-DOF FIKM cycle rate", "ours": "FIKM scheme 3", "ours_us": fikm_us,
             "baseline": f"the report's {REPORT_RATE:g} Hz", "baseline_us": 1e6 / REPORT_RATE,
             "ratio": 1e6 / REPORT_RATE / fikm_us}]


def friction_rows(quick: bool) -> list[dict]:
    """The compiled single-joint plant with the fuzzy error-only FLC: real-time factor."""
    from fuzzyarm.friction.controllers import JointController
    from fuzzyarm.friction.experiment import reference
    from fuzzyarm.plants.gains import tuned_configs
    from fuzzyarm.plants.joint import JointPlant, simulate_joint

    plant = JointPlant()
    duration = 2.0 if quick else 5.0
    ref = reference("N1->N2", duration, plant.control_rate)
    controller = JointController(tuned_configs("fuzzy-e")[0])
    q, v, a = ref.q[:, 0], ref.v[:, 0], ref.a[:, 0]
    simulate_joint(plant, 0, controller, q, v, a)  # compile
    wall = np.inf
    for _ in range(2 if quick else 3):
        start = time.perf_counter()
        simulate_joint(plant, 0, controller, q, v, a)
        wall = min(wall, time.perf_counter() - start)
    simulated = float(ref.t[-1])
    return [{"measure": f"friction joint plant ({plant.physics_rate:g} Hz physics, "
                        f"{plant.control_rate:g} Hz servo)", "ours": "fuzzyarm compiled",
             "ours_us": wall * 1e6, "baseline": f"real time ({simulated:g} s simulated)",
             "baseline_us": simulated * 1e6, "ratio": simulated / wall}]


def c_export_rows(quick: bool) -> list[dict]:
    """ns per call of the exported C table against direct rules in C and a Python call."""
    import shutil

    from fuzzyarm.deploy import export_controller
    from fuzzyarm.deploy.measure import export_ns, rules_ns
    from fuzzyarm.experiments.flc_peers import per_call
    from fuzzyarm.fuzzy import load
    from fuzzyarm.infra import shipped

    if shutil.which("cc") is None:
        return []
    reps = 4 if quick else 40
    rows = []
    for label, file in CONTROLLERS:
        ctl = load(shipped.DATA / "controllers" / file)
        ours = export_ns(export_controller(ctl, "c99", name="flc"), reps) * 1e-3
        rng = np.random.default_rng(0)
        singles = [tuple(float(rng.uniform(*v.range)) for v in ctl.inputs) for _ in range(200)]
        timed = {"direct rule evaluation in C (cc -O2)": rules_ns(ctl, reps) * 1e-3,
                 "fuzzyarm compiled, Python call": per_call(
                     ctl.compile(), singles, 0.05 if quick else 0.3, rounds=3,
                     min_calls=1) * 1e6}
        rows += [{"measure": f"FLC call in C, {label}", "ours": "exported C table (cc -O2)",
                  "ours_us": ours, "baseline": name, "baseline_us": t, "ratio": t / ours}
                 for name, t in timed.items()]
    return rows


def machine() -> dict:
    """The machine and the versions the results were computed with."""
    from importlib.metadata import PackageNotFoundError, version

    import fuzzyarm

    info = {"fuzzyarm": fuzzyarm.__version__, "python": platform.python_version(),
            "platform": platform.platform(), "processor": platform.processor()
            or platform.machine(), "cpus": os.cpu_count()}
    for package in ("numpy", "scipy", "numba", "matplotlib", "mujoco", "simpful",
                    "scikit-fuzzy", "pyfuzzylite"):
        try:
            info[package] = version(package)
        except PackageNotFoundError:
            pass
    return info


def markdown(rows: list[dict], info: dict) -> str:
    """The measurements as a Markdown table (ratio > 1: fuzzyarm is faster)."""
    lines = ["# Performance", "",
             f"Measured in one process on {info['cpus']} CPUs ({info['processor']}, Python "
             f"{info['python']}, NumPy {info['numpy']}, numba {info['numba']}). Ratio = "
             "baseline time / ours (above 1: fuzzyarm is faster). Peers that are not "
             "installed are left out" + (" (quick run: no peers)." if info.get("quick") else "."),
             "",
             "| measure | ours | time [µs] | baseline | baseline [µs] | ratio |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['measure']} | {r['ours']} | {r['ours_us']:.3g} | {r['baseline']} | "
                     f"{r['baseline_us']:.3g} | {r['ratio']:.3g}× |")
    return "\n".join(lines) + "\n"


def run_all(out_dir: str | os.PathLike, quick: bool = False,
            progress: bool = True) -> StudyResult:
    """Every measurement into ``out_dir`` (``performance.csv``, ``performance.md``); no
    claims (``data``: the rows and the machine)."""
    from fuzzyarm.infra.files import atomic_write
    from fuzzyarm.infra.tables import write_rows

    out = Path(out_dir)
    rows = [*flc_rows(quick), *fikm_rows(quick), *friction_rows(quick), *c_export_rows(quick)]
    info = {**machine(), "quick": quick}
    text = markdown(rows, info)
    files = [write_rows(rows, out / "performance.csv"),
             atomic_write(out / "performance.md", text)]
    return StudyResult("performance", files=files, data={"rows": rows, "machine": info})
