"""The friction study as one command: :func:`run_set` at one parameter set, :func:`run_all`
at the default set and at the map's most consistent set, each claim named with its set.

Every controller is tuned by the same procedure and budget on the nominal 5-s experiment
(:mod:`fuzzyarm.friction.tuning`), then run in both directions and both durations on the
nominal joint plant, and on a seeded ±30 % friction/payload sweep. The report's values are
stored as data (:mod:`.data`, SPEC §3.6, with a data-integrity check); each claim gets a
verdict from a stated criterion (:mod:`.verdicts`). The simulation is reported as it is:
where it disagrees with the report, the verdict says so and the measurement says why.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from fuzzyarm.experiments.friction import document
from fuzzyarm.experiments.friction import map as fmap
from fuzzyarm.experiments.friction.data import REPORT_TABLES, integrity_check
from fuzzyarm.experiments.friction.runs import (
    LONG_HOLD,
    STUDY_NAMES,
    ablation,
    alternative_outputs,
    evaluate,
    fit_from_log,
    limit_rows,
    long_hold,
    plant_summary,
    robustness,
    sensitivity,
    tunability,
)
from fuzzyarm.experiments.friction.verdicts import claims
from fuzzyarm.experiments.results import StudyResult
from fuzzyarm.friction.controllers import CONTROLLERS

if TYPE_CHECKING:
    from fuzzyarm.infra.executor import Executor
    from fuzzyarm.plants.joint import JointPlant

#: the parameter sets of :func:`run_all`: name → the suffix of its claims' ids
SETS = {"default": "default", "most consistent": "consistent", "report": "report"}
#: the K-held fuzzy schemes whose limits the report sets leave unenforced (cost table)
K_HELD = ("fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-pid")


def run_set(out_dir: str | os.PathLike, quick: bool = False, progress: bool = True,
            jobs: int | Executor | None = None, hold: float = 15.0,
            plant: JointPlant | None = None, label: str = "the default set",
            tuned: dict | None = None, name: str = "default", params: str = "default",
            reuse: dict | None = None) -> StudyResult:
    """Tune, evaluate, sweep, compare on one parameter set; write CSV/JSON/Markdown/PNG into
    ``out_dir``.

    quick: tuning budget 16 (8 Sobol) instead of 48 (32 Sobol) evaluations and a 4-sample
    sweep instead of 12. jobs: worker processes (None: one per CPU; 1: all in this process)
    or an open :class:`~fuzzyarm.infra.executor.Executor`; the results do not depend on it.
    hold [s]: end of every run, the tuner's too (15 s, the report's protocol; longer holds let
    slow hunting show and rule it out; the errors are still read up to 15 s). plant: the
    set's nominal plant (default: the default :class:`~fuzzyarm.plants.joint.JointPlant`),
    named ``label`` in the outputs; ``name`` (a key of :data:`SETS`) names its claims
    ("default set", ids ``…@default``). tuned: gains to use instead of tuning (the stored
    ``tuned.json`` format; its setup is kept in the outputs). params: the parameter set the
    tuner follows (:mod:`fuzzyarm.friction.params`: which values it holds and which limits
    it enforces); reuse: a default-set tuning whose entries it copies for the controllers
    that set tunes alike (:func:`~fuzzyarm.friction.tuning.tune_all`). At a set other than
    ``default`` every claim's ``depends_on`` also names the limits its controllers break.
    Returns the set's result (claims, tables; ``data``: the discussion; ``config``: the set,
    plant, hold, tuning setup and executor); ``summary.json`` holds its JSON form.
    """
    import time

    from tqdm import tqdm

    from fuzzyarm.friction.experiment import checked_hold
    from fuzzyarm.friction.tuning import VARIANTS, TuningSetup, executor, tune_all
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.plants.joint import JointPlant
    from fuzzyarm.report.friction_figures import plot_error_histories, plot_steady_state

    start = time.perf_counter()
    hold = checked_hold(hold)
    plant = JointPlant() if plant is None else plant
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    setup = TuningSetup(budget=16, sobol=8, hold=hold) if quick else TuningSetup(hold=hold)
    names = (*CONTROLLERS, *VARIANTS)
    bar = tqdm(total=len(names) * 3 + 3, desc=f"friction study ({label})", unit="step",
               disable=not progress)
    with executor(jobs) as workers:
        if tuned is None:
            tuned = tune_all(names, plant=plant, setup=setup,
                             progress=lambda name, j: bar.update(1), jobs=workers,
                             params=params, reuse=reuse)
            bar.update(len(names) * 3 - bar.n)  # the copied entries
        else:
            tuned = {**tuned, "controllers": dict(tuned["controllers"])}
            setup = TuningSetup(**tuned["setup"])
            bar.update(len(names) * 3)
        fitted, _ = fit_from_log(tuned, out, plant)
        tuned["controllers"].update(fitted["controllers"])
        tuned["controllers"].update(alternative_outputs(tuned)["controllers"])
        atomic_write(out / "tuned.json", dumps_json(tuned, indent=1))
        rows = [r for runs in workers.map(evaluate, [(n, tuned, plant, (5.0, 10.0), False, hold)
                                                     for n in STUDY_NAMES])
                for r in runs]
        bar.update(1)
        sweep = robustness(tuned, CONTROLLERS, samples=4 if quick else 12, jobs=workers,
                           plant=plant)
        bar.update(1)
        logged = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-tune")
        logs = dict(zip(logged, workers.map(evaluate, [(c, tuned, plant, (5.0,), True, hold)
                                                       for c in logged]), strict=True))
        sensitive = sensitivity(tuned, jobs=workers, plant=plant, params=params)
        ablated = ablation(tuned, jobs=workers, plant=plant)
        held = long_hold(tuned, jobs=workers, plant=plant, hold=max(hold, LONG_HOLD))
    integrity = integrity_check()
    tunable = tunability(tuned)
    slug = SETS.get(name, name.replace(" ", "-"))
    limits = limit_rows(rows, plant)
    note = "" if params == "default" else document.limits_note(limits, params)
    verdicts = [replace(c, depends_on=f"{c.depends_on} {note}".strip()).at(f"{name} set", slug)
                for c in claims(rows, sweep, integrity, tunable, sensitive, plant, params)]
    files = [out / "tuned.json"]
    files.append(atomic_write(out / "runs.json", dumps_json(rows)))
    files.append(atomic_write(out / "sweep.json", dumps_json(sweep)))
    files.append(atomic_write(out / "tunability.json",
                              dumps_json({"random_settings": tunable, "sensitivity": sensitive})))
    files.append(atomic_write(out / "runs.csv", document.csv_text(rows)))
    files.append(atomic_write(out / "ablation.json", dumps_json(ablated)))
    files.append(atomic_write(out / "long_hold.json", dumps_json(held)))
    figures = [plot_steady_state(rows, REPORT_TABLES, out / "friction_steady_state.png"),
               plot_error_histories(logs, out / "friction_errors.png")]
    notes = document.discussion(rows, tuned, ablated, plant, held)
    tables = {"table3": document.format_table(rows, 5.0),
              "table4": document.format_table(rows, 10.0),
              "table5": document.format_ratios(rows, 5.0),
              "table6": document.format_ratios(rows, 10.0),
              "all": document.format_all(rows, sweep),
              "tuning": document.format_tuning(tunable, sensitive),
              "ablation": document.format_ablation(ablated),
              "limits": document.format_limits(limits)}
    result = StudyResult(
        "friction", verdicts, tables, figures, [*files, *figures],
        seconds=round(time.perf_counter() - start, 2),
        config={"set": label, "plant": plant_summary(plant), "hold": hold, "quick": quick,
                "tuning": setup.__dict__, "executor": workers.kind, "jobs": workers.workers,
                "params": params},
        data={"discussion": notes, "limits": limits})
    atomic_write(out / "summary.json", dumps_json(result.to_json(), indent=1))
    atomic_write(out / "friction_study.md", document.markdown(result))
    bar.update(1)
    bar.close()
    return result


def run_all(out_dir: str | os.PathLike, quick: bool = False, progress: bool = True,
            jobs: int | Executor | None = None, hold: float = 15.0,
            map_path: str | os.PathLike | None = None,
            consistent: bool | None = None) -> StudyResult:
    """The whole friction study: :func:`run_set` at the default parameter set into
    ``out_dir``, the map of unmeasured parameters (:mod:`fuzzyarm.experiments.friction.map`,
    read from ``map_path`` or the committed map, not recomputed) into ``out_dir/map``, and —
    if ``consistent`` (default: unless ``quick``) — :func:`run_set` again at the map's most
    consistent set into ``out_dir/consistent``, and at the report's parameter set
    (:data:`fuzzyarm.friction.params.REPORT`: K_j, Figure 9 and Table 1 held) into
    ``out_dir/report``, with the table of what each limit costs. Every claim names the set
    it was judged on (``parameters``; ids ``…@default``, ``…@consistent``, ``…@report``).
    ``quick`` (with the report's 15-s hold) uses the stored tunings (``tuned.json``,
    ``tuned_report*.json``, made by the full tuner) instead of re-tuning.

    Writes ``out_dir/friction_study.md`` and ``summary.json`` covering them all; returns
    the result: every claim, the default set's tables, ``config["sets"]`` (name → set) and
    ``data``: the default set's discussion, the map's summary and per set
    (``by_set[name]``) its tables, discussion, plant and folder; ``limit_costs``: the
    Markdown of what each limit costs.
    """
    import time

    from fuzzyarm.friction.tuning import executor
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.plants.gains import load_tuned

    start = time.perf_counter()
    consistent = not quick if consistent is None else consistent
    if quick and jobs is None and not consistent:
        jobs = 1  # starting workers costs more than the quick study's few runs
    out = Path(out_dir)
    mapped = fmap.write_report(fmap.load_map(map_path), out / "map")
    best = mapped["best"]["set"]
    runs: dict[str, StudyResult] = {}
    with executor(jobs) as workers:
        runs["default"] = run_set(out, quick, progress, workers, hold,
                                  fmap.plant_of(fmap.DEFAULT_SET),
                                  f"the default set ({fmap.describe(fmap.DEFAULT_SET)})",
                                  tuned=load_tuned() if quick and hold == 15.0 else None)
        if consistent:
            runs["most consistent"] = run_set(
                out / "consistent", quick, progress, workers, hold, fmap.plant_of(best),
                f"the most consistent set ({fmap.describe(best)})", name="most consistent")
        runs["report"], costs = _report_sets(out, quick, progress, workers, hold,
                                             runs["default"])
    default = runs["default"]
    folders = {"default": out, "most consistent": out / "consistent", "report": out / "report"}
    table = document.side_by_side(runs) + "\n" + costs
    result = StudyResult(
        "friction", [c for r in runs.values() for c in r.claims], default.tables,
        [f for r in runs.values() for f in r.figures] + [f for f in mapped["files"]
                                                          if f.endswith(".png")],
        [*default.files, *mapped["files"],
         *(runs["most consistent"].files if consistent else []), *runs["report"].files],
        [mapped["markdown"], table], round(time.perf_counter() - start, 2),
        config={**default.config,
                "sets": {"default": fmap.DEFAULT_SET, "most consistent": best,
                         "report": fmap.DEFAULT_SET}},
        data={"discussion": default.data["discussion"],
              "map": {k: v for k, v in mapped.items() if k not in ("verdicts", "markdown")},
              "by_set": {name: {"claims": {c.id: c.to_json() for c in r.claims},
                                "tables": dict(r.tables), "discussion": r.data["discussion"],
                                "plant": r.config["plant"], "out_dir": str(folders[name])}
                         for name, r in runs.items()},
              "limit_costs": costs})
    atomic_write(out / "summary.json", dumps_json(result.to_json(), indent=1))
    text = document.markdown(default) + "\n" + mapped["markdown"] + "\n" + table
    atomic_write(out / "friction_study.md", text)
    return result


def _report_sets(out: Path, quick: bool, progress: bool, workers: Executor, hold: float,
                 default: StudyResult) -> tuple[StudyResult, str]:
    """The report's parameter set: :func:`run_set` into ``out/report`` (claims ``…@report``)
    and the Markdown section "What each limit costs": the K-held fuzzy schemes at the
    default set, the report set and the report set without the ripple limit
    (``report-no-ripple``, the K-held schemes only, 5 s). With ``quick`` and the 15-s hold
    the committed tunings are used; otherwise both sets are tuned (copying the default
    set's entries where a set tunes alike)."""
    from fuzzyarm.friction.params import REPORT, REPORT_NO_RIPPLE
    from fuzzyarm.friction.tuning import TuningSetup, tune_all
    from fuzzyarm.plants.gains import load_tuned

    plant = fmap.plant_of(fmap.DEFAULT_SET)
    stored = quick and hold == 15.0
    reuse = load_tuned(out / "tuned.json")  # the default set's, as just used
    report = run_set(out / "report", quick, progress, workers, hold, plant,
                     f"the report set ({REPORT.summary})",
                     tuned=load_tuned(REPORT.tuned) if stored else None, name="report",
                     params="report", reuse=reuse)
    if stored:
        loose = load_tuned(REPORT_NO_RIPPLE.tuned)
    else:
        setup = TuningSetup(**reuse["setup"])
        loose = tune_all(K_HELD, plant=plant, setup=setup, jobs=workers,
                         params="report-no-ripple")
    loose_rows = [r for rows in workers.map(evaluate, [(n, loose, plant, (5.0,), False, hold)
                                                       for n in K_HELD]) for r in rows]
    by_set = {"default": default.data["limits"], "report": report.data["limits"],
              "report-no-ripple": limit_rows(loose_rows, plant)}
    text = "\n".join([
        "## What each limit costs (5 s; ss [deg] / worst ripple [N·m] / rest stiffness × "
        "its limit; **R**, **S**, **H**: ripple, stiffness, hunting limit broken)", "",
        "The default set meets every limit by tuning the output scale down (k_scale ≈ "
        "0.03–0.08 × K_j); the report set holds K_j = 4500/2800/2800 and meets the ripple "
        "limit where kp and kd can, the stiffness limit nowhere (K_j alone exceeds it); "
        "report-no-ripple drops the ripple limit too (hunting only). Default → report: what "
        "the stiffness limit costs; report → report-no-ripple: what the ripple limit costs. "
        "PD, PID and fuzzy-tuning PD are tuned alike in every set (their errors and limits: "
        "each set's table \"Errors beside the feasibility limits\").", "",
        document.format_limit_costs(by_set), ""])
    return report, text
