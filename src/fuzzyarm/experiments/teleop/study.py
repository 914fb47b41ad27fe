"""The teleoperation study as one command: :func:`run_all` runs every session of
:mod:`.runs` (the real-time ones first, alone), judges them (:mod:`.verdicts`) and writes the
CSV tables, session logs, figures and ``teleop_study.md`` (:mod:`.document`).
"""

from __future__ import annotations

from pathlib import Path

from fuzzyarm.experiments.results import StudyResult
from fuzzyarm.experiments.teleop.data import STRETCH_NEAR
from fuzzyarm.experiments.teleop.document import csv_text, markdown
from fuzzyarm.experiments.teleop.runs import PARTS, plan, realtime, study_task, warm_up
from fuzzyarm.experiments.teleop.verdicts import verdicts


def _jobs(jobs, quick: bool):
    return 1 if jobs is None and quick else jobs


def run_all(out_dir, quick: bool = False, progress: bool = True, jobs=None,
            params: dict | None = None, realtime_rows: list[dict] | None = None) -> StudyResult:
    """Every part into ``out_dir`` (CSV, NPZ logs, PNG, Markdown); returns the claims and
    files (``claims.json``: the claims keyed by id; ``summary.json``: the result).

    The real-time runs go first, alone in this process; the simulated sessions then run on
    ``jobs`` (worker processes, None: one per CPU, 1: here; or an open executor) with the
    same results whatever it is (``quick``: here, unless ``jobs`` says otherwise — starting
    workers costs more than its few runs). ``params``: FIKM parameters (a parameter set of
    :mod:`fuzzyarm.ik.params`) for every FIKM session (default: the SPEC reconstruction)."""
    import time

    from tqdm import tqdm

    from fuzzyarm.infra.executor import executor_of
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.report import teleop_figures as figs

    start = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tasks = plan(quick)
    if realtime_rows is None:  # first, alone in this process
        realtime_rows = realtime(quick, fikm_params=params)
    data: dict = {"realtime": realtime_rows}
    with tqdm(total=len(tasks), desc="teleop study", unit="run",
              disable=not progress) as bar, executor_of(_jobs(jobs, quick)) as ex:
        if ex.kind != "serial":
            warm_up()
        results = ex.map(study_task, [(part, kw, params) for part, kw in tasks],
                         done=lambda i, r: bar.update(1))
    logs, traces = {}, {}
    for name in PARTS:
        data[name] = [r["row"] for (part, _), r in zip(tasks, results, strict=True)
                      if part == name]
    for (part, kw), r in zip(tasks, results, strict=True):
        if r.get("log") is not None:
            key = (f"planar_{kw['arm']}" if part == "planar"
                   else f"spatial{kw['example']}_{kw['arm']}")
            logs[key] = r["log"]
        if r.get("trace") is not None:
            label = (kw["method"] if part == "stretched"
                     else f"{kw['fraction']:.0%} of reach")
            traces.setdefault(part, {})[label] = r["trace"]
    data["stretched"] = {"rows": data["stretched"], "traces": traces.get("stretched", {})}
    data["full_stretch"] = {"rows": data["full_stretch"],
                            "traces": traces.get("full_stretch", {})}
    files = []
    for name in ("planar", "spatial", "seeded", "rates", "realtime"):
        if data[name]:
            files.append(atomic_write(out / f"{name}.csv", csv_text(data[name])))
    for name in ("stretched", "full_stretch"):
        if data[name]["rows"]:
            files.append(atomic_write(out / f"{name}.csv", csv_text(data[name]["rows"])))
    titles = {"planar": "Figures 50/51: 3-link teleoperation at 30 Hz",
              "spatial1": "Figure 52: 7-DOF teleoperation at 15 Hz, Example 1",
              "spatial2": "Figure 53: 7-DOF teleoperation at 15 Hz, Example 2"}
    for key, log in logs.items():
        files.append(log.save(out / "logs" / f"{key}.npz"))
        kind, arm = key.split("_")
        files.append(figs.session_figure(log, out / f"teleop_{key}.png",
                                         f"{titles[kind]} ({arm} arm)"))
    if data["stretched"]["traces"]:
        files.append(figs.smoothness_figure(
            data["stretched"]["traces"], 1.0, out / "teleop_stretched.png",
            f"Noisy bird to {STRETCH_NEAR:.0%} of the reach, 30 Hz: commanded joint speed"))
    if data["full_stretch"]["traces"]:
        files.append(figs.vibration_figure(
            data["full_stretch"]["traces"], out / "teleop_full_stretch.png",
            "Dynamic arm, FIKM at 30 Hz: boom deflection at the tip"))
    if data["rates"]:
        files.append(figs.rate_figure(data["rates"], out / "teleop_rates.png"))
    if data["realtime"]:
        files.append(figs.sustained_rate_figure(data["realtime"],
                                                out / "teleop_realtime.png"))
    claims = verdicts(data)
    files.append(atomic_write(out / "claims.json",
                              dumps_json({c.id: c.to_json() for c in claims}, indent=2) + "\n"))
    files.append(atomic_write(out / "teleop_study.md", markdown(claims, data)))
    result = StudyResult("teleop", claims, figures=[f for f in files if Path(f).suffix == ".png"],
                         files=files, seconds=round(time.perf_counter() - start, 2),
                         config={"quick": quick, "params": dict(params or {})})
    atomic_write(out / "summary.json", dumps_json(result.to_json(), indent=2) + "\n")
    return result
