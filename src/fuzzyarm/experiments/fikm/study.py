"""The FIKM study as commands: :func:`run` one part (or "all") of the study into a folder,
:func:`run_all` the whole study for the reproduction (the SPEC reconstruction, the parameter
recovery's outcome and the claims again under the recovered set).

``run(name, out_dir)`` / ``run_all(out_dir)`` write CSV/JSON/PNG atomically.
"""

from __future__ import annotations

import time
from pathlib import Path

from fuzzyarm.experiments.fikm import recovery as rec
from fuzzyarm.experiments.fikm.data import (
    BENCHMARKS,
    SPATIAL_TARGETS,
    STEADY_TOL,
    UNREACHABLE,
    benchmarks,
)
from fuzzyarm.experiments.fikm.document import (
    report_table,
    table_11_beside_ours,
    write_file,
)
from fuzzyarm.experiments.fikm.runs import (
    aligned_links,
    baselines,
    jdn_study,
    link_compensation,
    p12_workspace,
    paired_rows,
    parity,
    parity_pairs,
    simulate_benchmark,
    spatial,
    steady_state,
    tables_10_11,
    tables_12_13,
    thresholds,
)
from fuzzyarm.experiments.fikm.verdicts import study_verdicts, verdicts
from fuzzyarm.experiments.results import StudyResult
from fuzzyarm.infra.errors import InputError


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
               "link-compensation", "spatial", "threshold", "p12", "all")
_NEEDS = {
    "tables-10-11": ("tables_10_11",), "steady-state": ("tables_10_11",),
    "parity": ("tables_10_11",), "tables-12-13": ("tables_12_13",), "jdn": ("jdn",),
    "baselines": ("baselines",), "link-compensation": ("link_compensation",),
    "spatial": ("spatial",), "threshold": ("thresholds",), "p12": ("p12",),
}


def plan_size(name: str, quick: bool = False) -> int:
    """Number of simulation runs a study performs (for a progress bar)."""
    nb = len(benchmarks(quick=quick))
    sizes = {"tables_10_11": 3 * nb, "tables_12_13": 6 * nb, "jdn": 2 if quick else 3,
             "baselines": 5 * (nb + len(UNREACHABLE)),
             "link_compensation": 2 * len(benchmarks("planar3", quick=quick)),
             "spatial": 8 * (2 if quick else len(SPATIAL_TARGETS)),
             "thresholds": 6 * nb, "p12": 0}
    parts = set(sizes) if name == "all" else set(_NEEDS[name])
    return sum(sizes[p] for p in parts)


def run(name: str, out_dir, quick: bool = False, progress: bool = False,
        params: dict | None = None) -> StudyResult:
    """Run one study (or "all") into ``out_dir``, with a tqdm bar counting simulation runs
    when ``progress``; ``params``: FIKM parameters (``FIKMConfig`` names, e.g. a parameter
    set of :mod:`fuzzyarm.ik.params`) for every FIKM run. Returns the files and claims
    (``claims.json``: the claims keyed by id)."""
    from tqdm import tqdm

    if name not in STUDY_NAMES:
        raise InputError(f"unknown FIKM study {name!r}; valid: {', '.join(STUDY_NAMES)}")
    with tqdm(total=plan_size(name, quick), desc=f"fikm {name}", unit="run",
              disable=not progress) as bar:
        return _run(name, Path(out_dir), quick, bar, params or {})


def _run(name: str, out: Path, quick: bool, bar, params: dict) -> StudyResult:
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
            files += [write_file(out, "tables_10_11.csv", t10), write_file(
                out, "tables_10_11.md",
                "Table 10 (max error, in)\n\n" + report_table(t10, "max_error")
                + "\nTable 11 (integral error, in·s)\n\n" + report_table(t10, "integral_error")
                + "\n" + table_11_beside_ours(t10))]
            files += figs.scheme_tables(data["tables_10_11"], out / "fikm_tables_10_11.png")
            runs = _example_results(out, params, quick)
            files += runs + figs.example_figures(runs, out)
        if name in ("all", "steady-state"):
            files += [write_file(out, "steady_state.csv", data["steady_state"])]
            files += figs.steady_state_figure(data["steady_state"],
                                              out / "fikm_steady_state.png", STEADY_TOL)
        if name in ("all", "parity"):
            files += [write_file(out, "parity.csv", data["parity"])]
            files += figs.paired_figure(
                parity_pairs(data["tables_10_11"]), ("2-link", "3-link"),
                "2-link vs 3-link, schemes 1-3, 40 Hz (§5.6.3 parity)", out / "fikm_parity.png")
        data["aligned"] = aligned_links(params)
    if "tables_12_13" in needs:
        data["tables_12_13"] = tables_12_13(quick, bar, params=params)
        t12 = data["tables_12_13"]
        files += [write_file(out, "tables_12_13.csv", t12), write_file(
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
        files += [write_file(out, "jdn.csv", rows), write_file(out, "jdn_summary.json",
                                                       data["jdn"]["summary"])]
        files += figs.jdn_figure(data["jdn"]["series"], out / "fikm_jdn_ratio.png")
    if "baselines" in needs:
        data["baselines"] = baselines(quick, bar, params)
        files += [write_file(out, "baselines.csv", data["baselines"])]
        files += figs.baseline_figure(data["baselines"], out / "fikm_baselines.png")
    if "link_compensation" in needs:
        data["link_compensation"] = link_compensation(quick, bar, params)
        files += [write_file(out, "link_compensation.csv", data["link_compensation"])]
        files += figs.paired_figure(
            paired_rows(data["link_compensation"], False, True, field="compensate_links"),
            ("l_max normalisation", "per-link compensation"),
            "3-link, scheme 3: per-link compensation (§4.3.1)",
            out / "fikm_link_compensation.png")
    if "spatial" in needs:
        data["spatial"] = spatial(quick, bar, fikm_options=params)
        files += [write_file(out, "spatial.csv", data["spatial"])]
        files += figs.spatial_figure(data["spatial"], out / "fikm_spatial.png")
    if "thresholds" in needs:
        data["thresholds"] = thresholds(quick, bar, params)
        files += [write_file(out, "thresholds.csv", data["thresholds"])]
    if "p12" in needs:
        data["p12"] = p12_workspace()
        files += [write_file(out, "p12.csv", data["p12"])]
    claims = verdicts(data) + study_verdicts(data)
    files.append(write_file(out, "claims.json", {c.id: c.to_json() for c in claims}))
    return StudyResult("fikm", claims, figures=[f for f in files if f.suffix == ".png"],
                       files=files, config={"study": name, "quick": quick, "params": params})


def run_all(out_dir, quick: bool = False, progress: bool = True) -> StudyResult:
    """Every FIKM study into ``out_dir`` (CSV, JSON, PNG) with the SPEC reconstruction, then
    the parameter recovery's outcome (:mod:`fuzzyarm.experiments.fikm.recovery`, from the
    committed search, into ``out_dir/recovery``) and — unless ``quick`` — every claim judged
    again with the recovered parameter set ``report-fit`` (parameters "report-fit
    parameters", ids ``…@report-fit``).
    Returns files, claim verdicts and the recovery's Markdown section."""
    from fuzzyarm.ik.params import load_params

    start = time.perf_counter()
    out = Path(out_dir)
    result = run("all", out, quick=quick, progress=progress)
    recovered = rec.write_report(rec.load_rows(), out / "recovery")
    claims = list(result.claims)
    if not quick:
        fitted, _ = rec.claims_at(load_params("report-fit"), quick)
        claims += [c.at("report-fit parameters", "report-fit") for c in fitted]
    result = StudyResult(
        "fikm", claims, figures=[*result.figures, *(f for f in recovered["files"]
                                                    if f.endswith(".png"))],
        files=[*result.files, *recovered["files"]], sections=[recovered["markdown"]],
        seconds=round(time.perf_counter() - start, 2),
        config={"quick": quick, "params": "spec" if quick else "spec, report-fit"})
    write_file(out, "claims.json", {c.id: c.to_json() for c in result.claims})
    write_file(out, "summary.json", result.to_json())
    return result
