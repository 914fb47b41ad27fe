"""Recovering the FIKM's lost parameters from the report's legible results.

The SPEC reconstruction fills in what the report lost (SPEC §8 items 1–6). The report's
legible results constrain those values: the claims of §5.6.3 (Tables 10–13) and the one
legible Table 11 column. This module searches the reconstructed/proposed values within
documented bounds (``SPACE``), fitting them on one half of the FIKM study's claims and
checking them on the other half, fixed in advance (``FIT``, ``CHECK``):

- fitting half — the simulation-results chapter, §5.6.3 and Table 11: the claims about the
  schemes, the frequencies and the 2-/3-link parity;
- checking half — the analysis chapters, §4.3.1, §4.7 and §6: steady state and convergence,
  singularities, aligned links, smoothness near the stretched-out pose, per-link
  compensation, the JDN and the 7-DOF arm.

Objective (lower is better): for each fitting claim that does not hold, 1 plus its
shortfall (−margin of :func:`fuzzyarm.experiments.fikm.verdicts.verdicts`, at most 1), plus the
Table 11 term [decades] |median log10(I1/I3) − log10(26.88/5.26)| + |median
log10(I2/I3) − log10(14.03/5.26)| over the benchmark trajectories (I = integral error of
schemes 1, 2, 3; the column's trajectory is uncertain, so the typical trajectory is asked to
show its ratios). Search: ``sobol`` scrambled-Sobol points of the unit cube, then compass
search on the continuous dimensions around the best point (each round 2 evaluations per
dimension, in parallel; the step halves when no candidate improves), plus one flip of each
choice dimension. When the step is spent, the sensitivity moves (one value to each bound, or
the other choice) are evaluated; if one of them is better, the compass search restarts from
it. All of it until ``budget`` evaluations are spent (the last sensitivity sweep may exceed
it by one sweep). Every evaluation is a task on the sweep executor (any executor gives the
same table), saved in a resumable table.

Outcome (:func:`write_report`): the fitted set beside the SPEC set, each claim's verdict
under both (halves marked), the sensitivity of each claim's margin to each parameter (the
fitted set with one value moved to each bound, or the other choice), and which misses any
evaluated set removes. The fitted set is the shipped parameter set ``report-fit``
(:mod:`fuzzyarm.ik.params`); the SPEC reconstruction stays the default.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzyarm.experiments.fikm import runs
from fuzzyarm.experiments.fikm.data import CLAIMS
from fuzzyarm.experiments.fikm.verdicts import verdicts
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError

if TYPE_CHECKING:
    from fuzzyarm.experiments.results import Claim
    from fuzzyarm.infra.executor import Executor


@dataclass(frozen=True)
class Dimension:
    """One recovered value: ``kind`` "log" or "linear" in [low, high], or "choice" among
    ``choices``; ``spec`` its SPEC value; ``source`` what the report says of it."""

    name: str
    kind: str
    spec: object
    source: str
    low: float = 0.0
    high: float = 1.0
    choices: tuple = ()

    def value(self, u: float):
        """The value at unit coordinate u ∈ [0, 1]."""
        u = min(max(float(u), 0.0), 1.0)
        if self.kind == "choice":
            return self.choices[min(int(u * len(self.choices)), len(self.choices) - 1)]
        if u in (0.0, 1.0):
            return float(self.low if u == 0.0 else self.high)
        if self.kind == "log":
            return float(math.exp(math.log(self.low) + u * (math.log(self.high)
                                                            - math.log(self.low))))
        return float(self.low + u * (self.high - self.low))

    def unit(self, value) -> float:
        """The unit coordinate of ``value`` (a choice: the middle of its cell)."""
        if self.kind == "choice":
            return (self.choices.index(value) + 0.5) / len(self.choices)
        if self.kind == "log":
            return (math.log(value) - math.log(self.low)) / (math.log(self.high)
                                                             - math.log(self.low))
        return (value - self.low) / (self.high - self.low)


SPACE: tuple[Dimension, ...] = (
    Dimension("s", "log", 0.005, "§8 item 1: Figure 19 lost; dx partition scale "
              "reconstructed as 0.005 (normalised)", 0.0015, 0.02),
    Dimension("dx_ratio", "linear", 2.0, "§8 items 1–2: geometric factor-2 spacing "
              "reconstructed (gives the report's 15 % aggregation error); singletons follow "
              "the legible centroid-ratio rule", 1.5, 3.0),
    Dimension("e1", "log", 0.0025, "§8 item 3: Figure 24 lost; error S/M boundary proposed",
              0.0005, 0.01),
    Dimension("e2_over_e1", "log", 5.0, "§8 item 3: M peak / e1 (proposed 5)", 2.0, 10.0),
    Dimension("e3_over_e2", "log", 4.0, "§8 item 3: B saturation / M peak (proposed 4)",
              2.0, 10.0),
    Dimension("c_rho", "linear", 0.4, "§8 item 5: EQ 3-32 lost; proposed first-order filter "
              "c_ρ = 0.4", 0.1, 1.0),
    Dimension("osc_ramp", "choice", False, "§8 item 3: oscillation OFF/ON proposed crisp at 4 "
              "flags (option: ramp 3…5)", choices=(False, True)),
    Dimension("table9_on", "choice", ("VS", "S", "VVS"), "§8 item 4: Table 9 ON row "
              "reconstructed (VS, S, VVS); alternative reading (VS, VS, VVS)",
              choices=(("VS", "S", "VVS"), ("VS", "VS", "VVS"))),
    Dimension("filter_first", "choice", False, "§8 item 6: order of amplification and dx "
              "filter not stated (proposed: amplify first)", choices=(False, True)),
)
"""The recovered dimensions. Fixed because the report makes them legible
(:data:`fuzzyarm.ik.params.LEGIBLE`): the c centroids 0.3/0.8, the ρ singletons, the
10-flag ring with threshold 4, the dx filter's c = 0.4, Table 9's OFF row and Table 8's NS
row; the step structure (closed-loop dx, error of the last move) stays as proposed."""
CONTINUOUS = tuple(d.name for d in SPACE if d.kind != "choice")

#: the claims the search fits (§5.6.3, Table 11) and those it only checks (§4.3.1, §4.7, §6):
#: the halves of :data:`fuzzyarm.experiments.fikm.data.CLAIMS`, fixed before any search was run
FIT = tuple(k for k, c in CLAIMS.items() if c.half == "fit")
CHECK = tuple(k for k, c in CLAIMS.items() if c.half == "check")
#: the legible Table 11 column [in·s] for schemes 1, 2, 3
TABLE_11 = (26.88, 14.03, 5.26)
CACHE = shipped.DATA / "fikm_recovery.csv"
PRESET = shipped.DATA / "fikm_params" / "report-fit.json"


def half(claim_id: str) -> str:
    """"fit" or "check": which half a claim (its id, with or without a parameter set)
    belongs to."""
    spec = CLAIMS.get(claim_id.split("@")[0])
    if spec is None:
        raise InputError(f"not a FIKM study claim: {claim_id!r}")
    return spec.half


def spec_values() -> dict:
    """The SPEC point: every dimension at its SPEC value."""
    return {d.name: d.spec for d in SPACE}


def values_at(u) -> dict:
    """The values at a point u of the unit cube (one coordinate per dimension)."""
    return {d.name: d.value(x) for d, x in zip(SPACE, u, strict=True)}


def unit_of(values: dict) -> np.ndarray:
    return np.array([d.unit(values[d.name]) for d in SPACE])


def params_of(values: dict) -> dict:
    """FIKMConfig overrides of a point: only the values that differ from the SPEC (the SPEC
    point gives {}, i.e. exactly the default FIKM)."""
    spec = spec_values()
    out = {}
    for name in ("s", "dx_ratio", "c_rho", "osc_ramp", "filter_first"):
        if values[name] != spec[name]:
            out[name] = values[name]
    if tuple(values["table9_on"]) != tuple(spec["table9_on"]):
        out["table9_on"] = tuple(values["table9_on"])
    if any(values[k] != spec[k] for k in ("e1", "e2_over_e1", "e3_over_e2")):
        e1 = float(values["e1"])
        e2 = e1 * float(values["e2_over_e1"])
        out["error_breakpoints"] = (e1, e2, e2 * float(values["e3_over_e2"]))
    return out


# ---- one evaluation ------------------------------------------------------------------------
def claims_at(params: dict, quick: bool = False) -> tuple[list[Claim], float]:
    """Every FIKM study claim (with margins) under the FIKM ``params`` and the Table 11 term
    [decades] (see the module docstring)."""
    data = {"tables_10_11": runs.tables_10_11(quick, params=params)}
    data["steady_state"] = runs.steady_state(data["tables_10_11"])
    data["parity"] = runs.parity(data["tables_10_11"])
    data["aligned"] = runs.aligned_links(params)
    data["tables_12_13"] = runs.tables_12_13(quick, params=params)
    data["jdn"] = runs.jdn_study(count=2 if quick else 3, params=params)
    data["baselines"] = runs.baselines(quick, params=params)
    data["link_compensation"] = runs.link_compensation(quick, params=params)
    data["spatial"] = runs.spatial(quick, fikm_options=params)
    return verdicts(data), table_11_term(data["tables_10_11"])


def table_11_term(rows: list[dict]) -> float:
    """|median log10(I1/I3) − log10 of the column's| + the same for I2/I3 [decades]."""
    by = {}
    for r in rows:
        by.setdefault((r["robot"], r["trajectory"]), {})[r["scheme"]] = r["integral_error"]
    logs = np.array([[math.log10(max(v[1], 1e-12) / max(v[3], 1e-12)),
                      math.log10(max(v[2], 1e-12) / max(v[3], 1e-12))]
                     for v in by.values() if {1, 2, 3} <= set(v)])
    target = np.log10([TABLE_11[0] / TABLE_11[2], TABLE_11[1] / TABLE_11[2]])
    return float(np.sum(np.abs(np.median(logs, axis=0) - target)))


def objective(claims: list[Claim], table11: float) -> float:
    """The fitting objective: 1 + the shortfall (−margin, 0…1) of each fitting claim that
    does not hold, plus the Table 11 term [decades] — the verdicts first, the column's ratios
    second (a lost claim costs more than any plausible ratio gain)."""
    short = [0.0 if c.reproduced else 1.0 + min(1.0, max(-c.margin, 0.0))
             for c in claims if half(c.id) == "fit"]
    return float(sum(short) + table11)


@dataclass(frozen=True)
class RecoverySpec:
    """The search: ``budget`` evaluations, ``sobol`` of them quasi-random, ``seed``,
    ``quick`` (the study's smaller benchmark set), ``sensitivity`` (the one-value moves from
    the fitted set; an improving move restarts the local search)."""

    budget: int = 256
    sobol: int = 128
    seed: int = 1995
    quick: bool = False
    sensitivity: bool = True

    def __post_init__(self) -> None:
        if not (isinstance(self.budget, int) and isinstance(self.sobol, int)
                and 2 <= self.sobol <= self.budget <= 100_000):
            raise InputError(f"recovery: need 2 <= sobol <= budget, got sobol={self.sobol!r}, "
                             f"budget={self.budget!r}")


def evaluate_task(spec: RecoverySpec, key: str, values_json: str) -> dict:
    """One evaluation (a task): the row of the search table."""
    values = _decode(json.loads(values_json))
    claims, table11 = claims_at(params_of(values), spec.quick)
    row = {"task": key, "phase": key.split(":")[0], **_encode(values),
           "objective": objective(claims, table11), "table11": table11,
           "fit_holds": sum(c.reproduced for c in claims if half(c.id) == "fit"),
           "check_holds": sum(c.reproduced for c in claims if half(c.id) == "check")}
    for k, c in enumerate(claims):
        row[f"claim{k + 1:02d}"] = c.reproduced
        row[f"margin{k + 1:02d}"] = c.margin
    return row


def _encode(values: dict) -> dict:
    """Values as table cells (a Table 9 row as "VS S VVS")."""
    return {k: " ".join(v) if isinstance(v, tuple) else v for k, v in values.items()}


def _decode(values: dict) -> dict:
    """The dimensions' values of a table row or a decoded task (other keys dropped)."""
    out = {d.name: values[d.name] for d in SPACE}
    if isinstance(out.get("table9_on"), str):
        out["table9_on"] = tuple(out["table9_on"].split())
    elif isinstance(out.get("table9_on"), list):
        out["table9_on"] = tuple(out["table9_on"])
    for d in SPACE:
        if d.kind == "choice" and isinstance(d.spec, bool):
            out[d.name] = bool(out[d.name])
    return out


def _task(phase: str, index: int, values: dict) -> tuple:
    return (f"{phase}:{index:04d}", json.dumps(_encode(values), sort_keys=True))


# ---- the search ----------------------------------------------------------------------------
def search(spec: RecoverySpec, executor: Executor, out_dir, resume: bool = False,
           progress: bool = True) -> list[dict]:
    """Run the search into ``out_dir`` (resumable); returns every evaluated row, the SPEC
    point first, then Sobol, refinement and sensitivity rows in task order."""
    from scipy.stats import qmc

    from fuzzyarm.experiments.sweeps import run_sweep

    rows: list[dict] = []

    def run(tasks, first=False):
        result = run_sweep(tasks, evaluate_task, spec, executor, out_dir,
                           lambda t: {"phase": t[0].split(":")[0]},
                           resume=resume or not first, progress=progress,
                           desc=f"fikm recovery ({executor.kind})")
        if result["errors"]:
            bad = result["errors"][0]
            raise InputError(f"recovery: evaluation {bad['task']} failed: {bad['error']}")
        rows[:] = result["rows"]

    u = qmc.Sobol(d=len(SPACE), scramble=True, seed=spec.seed).random(spec.sobol)
    run([_task("a-spec", 0, spec_values())]
        + [_task("b-sobol", k, values_at(x)) for k, x in enumerate(u)], first=True)
    best = _best(rows)
    spent, round_, sweep = len(rows), 0, 0
    while True:
        step = 0.125
        while spent < spec.budget and step > 1e-3:
            candidates = _compass(unit_of(_decode(best)), _decode(best), step,
                                  choices=round_ == 0)[: spec.budget - spent]
            run([_task(f"c-refine{round_:02d}", k, values_at(x))
                 for k, x in enumerate(candidates)])
            spent += len(candidates)
            new = _best(rows)
            if new["objective"] < best["objective"]:
                best = new
            else:
                step /= 2
            round_ += 1
        if not spec.sensitivity:
            return rows
        fitted = _decode(best)
        moves = [{**fitted, d.name: value} for d in SPACE for _, value in _moves(d, fitted[d.name])]
        run([_task(f"d-sens{sweep:02d}", k, v) for k, v in enumerate(moves)])
        spent += len(moves)
        new = _best(rows)
        if new["objective"] >= best["objective"] or spent >= spec.budget:
            return rows
        best, sweep = new, sweep + 1  # a move to a bound escaped: refine around it


def _best(rows: list[dict]) -> dict:
    return min(rows, key=lambda r: (r["objective"], r["task"]))


def _compass(centre: np.ndarray, values: dict, step: float, choices: bool) -> list[np.ndarray]:
    """Compass-search candidates around ``centre`` (unit cube): ±``step`` along every
    continuous dimension, and (when ``choices``) the other value of every choice."""
    out = []
    for i, d in enumerate(SPACE):
        if d.kind == "choice":
            if choices:
                x = centre.copy()
                x[i] = d.unit(next(c for c in d.choices if c != values[d.name]))
                out.append(x)
            continue
        for sign in (-1.0, 1.0):
            x = centre.copy()
            x[i] = min(max(x[i] + sign * step, 0.0), 1.0)
            out.append(x)
    return out


def _moves(d: Dimension, value) -> list[tuple[str, object]]:
    """The sensitivity moves of one dimension from ``value``: to each bound, or the other
    choice(s)."""
    if d.kind == "choice":
        return [("other", c) for c in d.choices if c != value]
    return [("low", d.value(0.0)), ("high", d.value(1.0))]


# ---- the outcome ---------------------------------------------------------------------------
def last_sensitivity(rows: list[dict]) -> list[dict]:
    """The rows of the last sensitivity sweep (moves from the fitted set), if any."""
    phases = sorted({r["phase"] for r in rows if r["phase"].startswith("d-sens")})
    return [r for r in rows if phases and r["phase"] == phases[-1]]


def fitted_row(rows: list[dict]) -> dict:
    """The fitted set: the best row before the last sensitivity sweep (that sweep is made
    around it; if one of its moves is better still, the budget ran out — see ``converged``)."""
    last = {r["task"] for r in last_sensitivity(rows)}
    return _best([r for r in rows if r["task"] not in last])


def report(rows: list[dict], ids: tuple[str, ...] = tuple(CLAIMS)) -> dict:
    """The comparison of a finished search: SPEC and fitted sets, per-claim verdicts and
    margins under both, sensitivity, the best margin any evaluated set reached; ``ids``:
    the claims of the table's claim01… columns, in order."""
    spec_row = next(r for r in rows if r["phase"] == "a-spec")
    fit_row = fitted_row(rows)
    searched = rows
    moved = last_sensitivity(rows)
    claims = []
    for k, claim_id in enumerate(ids, start=1):
        key = f"margin{k:02d}"
        best = max(searched, key=lambda r: r[key])
        claims.append({
            "id": claim_id, "claim": CLAIMS[claim_id].statement, "half": half(claim_id),
            "spec": bool(spec_row[f"claim{k:02d}"]), "spec_margin": spec_row[key],
            "fitted": bool(fit_row[f"claim{k:02d}"]), "fitted_margin": fit_row[key],
            "best_margin": best[key], "holds_in": sum(bool(r[f"claim{k:02d}"]) for r in searched),
        })
    fitted = _decode(fit_row)
    sens = []
    for r in moved:
        values = _decode(r)
        changed = [d for d in SPACE if values[d.name] != fitted[d.name]]
        if len(changed) != 1:
            continue
        d = changed[0]
        sens.append({"parameter": d.name, "value": _encode({d.name: values[d.name]})[d.name],
                     "objective": r["objective"],
                     "delta": [r[f"margin{k:02d}"] - fit_row[f"margin{k:02d}"]
                               for k in range(1, len(ids) + 1)],
                     "flips": [k for k in range(1, len(ids) + 1)
                               if bool(r[f"claim{k:02d}"]) != bool(fit_row[f"claim{k:02d}"])]})
    return {"spec": spec_values(), "fitted": fitted, "params": params_of(fitted),
            "spec_objective": spec_row["objective"], "fitted_objective": fit_row["objective"],
            "spec_table11": spec_row["table11"], "fitted_table11": fit_row["table11"],
            "evaluations": len(searched), "claims": claims, "sensitivity": sens,
            "converged": all(s["objective"] >= fit_row["objective"] for s in sens)}


def _count(claims: list[dict], which: str, h: str) -> str:
    mine = [c for c in claims if c["half"] == h]
    return f"{sum(c[which] for c in mine)}/{len(mine)}"


def markdown(result: dict) -> str:
    """The recovery's report in Markdown."""
    claims = result["claims"]
    lines = [
        "## Recovering the FIKM's lost parameters", "",
        f"{result['evaluations']} parameter sets evaluated within the bounds below; the "
        "objective fits the §5.6.3 / Table 11 half of the claims and only checks the rest.", "",
        f"- SPEC reconstruction: fitting half {_count(claims, 'spec', 'fit')}, checking half "
        f"{_count(claims, 'spec', 'check')}; objective {result['spec_objective']:.3f}, "
        f"Table 11 term {result['spec_table11']:.3f} decades",
        f"- fitted set (`--params report-fit`): fitting half "
        f"{_count(claims, 'fitted', 'fit')}, checking half {_count(claims, 'fitted', 'check')}; "
        f"objective {result['fitted_objective']:.3f}, Table 11 term "
        f"{result['fitted_table11']:.3f} decades", "",
        "| parameter | SPEC | fitted | bounds | what the report says |", "|---|---|---|---|---|"]
    for d in SPACE:
        bounds = (" / ".join(_show(c) for c in d.choices) if d.kind == "choice"
                  else f"{d.low:g} … {d.high:g} ({d.kind})")
        lines.append(f"| {d.name} | {_show(d.spec)} | {_show(result['fitted'][d.name])} | "
                     f"{bounds} | {d.source} |")
    lines += ["", "| claim | half | SPEC | fitted | best margin over all sets (sets where it "
              "holds) |", "|---|---|---|---|---|"]
    for c in claims:
        lines.append(f"| {c['claim']} | {c['half']} | {_mark(c['spec'])} "
                     f"({c['spec_margin']:+.3f}) | {_mark(c['fitted'])} "
                     f"({c['fitted_margin']:+.3f}) | {c['best_margin']:+.3f} "
                     f"({c['holds_in']}/{result['evaluations']}) |")
    lines += ["", "Reading:", ""]
    for c in claims:
        if c["spec"]:
            if not c["fitted"]:
                lines.append(f"- lost by the fitted set ({c['half']} half): {c['claim']}")
            continue
        if c["fitted"]:
            lines.append(f"- removed by the fitted set ({c['half']} half): {c['claim']}")
        elif c["holds_in"]:
            lines.append(f"- holds in {c['holds_in']} of the {result['evaluations']} sets "
                         f"but not with the fitted one ({c['half']} half): {c['claim']}")
        else:
            lines.append(f"- no evaluated set in the bounds makes it hold (best margin "
                         f"{c['best_margin']:+.3f}; {c['half']} half): {c['claim']}")
    if not result.get("converged", True):
        better = min(result["sensitivity"], key=lambda m: m["objective"])
        lines.append(f"- the budget ran out before the search converged: moving "
                     f"{better['parameter']} to {_show(better['value'])} lowers the objective "
                     f"to {better['objective']:.3f}")
    if result["sensitivity"]:
        head = ["move from the fitted set", "objective",
                *(f"C{k}" for k in range(1, len(claims) + 1))]
        lines += ["", "Sensitivity: the change of each claim's margin (C1… in the order "
                  "above) when one value moves to a bound or the other choice; ✱ = the "
                  "verdict flips.", "", "| " + " | ".join(head) + " |",
                  "|" + "---|" * len(head)]
        for s in result["sensitivity"]:
            cells = [f"{d:+.2f}{'✱' if k + 1 in s['flips'] else ''}"
                     for k, d in enumerate(s["delta"])]
            lines.append(f"| {s['parameter']} = {_show(s['value'])} | {s['objective']:.3f} | "
                         + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _show(value) -> str:
    if isinstance(value, tuple):
        return " ".join(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _mark(ok: bool) -> str:
    return "yes" if ok else "**no**"


def write_report(rows: list[dict], out_dir: str | os.PathLike) -> dict:
    """Write ``recovery.md``, ``recovery.json``, the sensitivity figure and the fitted
    parameter set ``report-fit.json`` into ``out_dir``; returns the report (+ files)."""
    from fuzzyarm.ik.params import save_params
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.report.fikm_figures import recovery_figure

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    result = report(rows)
    text = markdown(result)
    files = [atomic_write(out / "recovery.md", text),
             atomic_write(out / "recovery.json", dumps_json(result, indent=1)),
             save_params(result["params"], out / "report-fit.json", "report-fit",
                         "FIKM values recovered from the report's legible results "
                         "(fuzzyarm ik study recovery)"),
             *recovery_figure(result, out / "fikm_recovery.png")]
    return {**result, "markdown": text, "files": [str(f) for f in files]}


def load_rows(path: str | os.PathLike | None = None) -> list[dict]:
    """The rows of a recovery table (default: the committed one)."""
    from fuzzyarm.infra.tables import read_table

    path = Path(CACHE if path is None else path)
    if path.is_dir():
        path = next((p for p in (path / "results.parquet", path / "results.csv")
                     if p.exists()), path / "results.csv")
    if not path.exists():
        raise InputError(f"{path}: no recovery table; run `fuzzyarm ik study recovery`")
    rows = read_table(path)
    if not rows or "objective" not in rows[0] or not any(r["phase"] == "a-spec" for r in rows):
        raise InputError(f"{path}: not a FIKM recovery table")
    return rows


def run_recovery(out_dir: str | os.PathLike, executor: Executor,
                 spec: RecoverySpec = RecoverySpec(), resume: bool = False,
                 progress: bool = True) -> dict:
    """Search (:func:`search`) and report (:func:`write_report`) into ``out_dir``."""
    rows = search(spec, executor, out_dir, resume=resume, progress=progress)
    return write_report(rows, out_dir)


def main() -> None:
    """Regenerate the committed search table and the ``report-fit`` parameter set
    (``python -m fuzzyarm.experiments.fikm.recovery``; every CPU, resumable)."""
    import shutil

    from fuzzyarm.infra.executor import executor_of
    from fuzzyarm.infra.tables import read_table, write_rows

    folder = Path("results/fikm-recovery")
    result = run_recovery(folder, executor_of(None), resume=(folder / "parts").exists())
    table = next(p for p in (folder / "results.csv", folder / "results.parquet") if p.exists())
    write_rows(read_table(table), CACHE)
    shutil.copyfile(folder / "report-fit.json", PRESET)
    print(f"wrote {CACHE} and {PRESET}; fitted objective {result['fitted_objective']:.3f} "
          f"(SPEC {result['spec_objective']:.3f})")


if __name__ == "__main__":
    main()
