"""The report's fuzzy controllers, checked against the SPEC's published test vectors.

Loads the shipped FCL files (:mod:`fuzzyarm.infra.shipped`) through the engine's reader, evaluates
them with the interpreter and the compiled evaluator, and compares with the values the report
states or the SPEC reconstructs (SPEC §2.6, §3.3.1, §4.3.3, §4.6.3).
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from fuzzyarm.experiments.results import Claim, StudyResult
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError

EXAMPLES = shipped.DATA / "controllers"

#: example file -> (source in the SPEC, [(quantity, inputs, expected value, tolerance), ...]);
#: quantity is "output:NAME" or "membership:VARIABLE:TERM".
VECTORS: dict[str, tuple[str, list[tuple[str, dict[str, float], float, float]]]] = {
    "speed.fcl": ("SPEC 2.6", [
        ("membership:speed:slow", {"speed": 70.0}, 0.0, 1e-12),
        ("membership:speed:medium", {"speed": 70.0}, 0.25, 1e-12),
        ("membership:speed:fast", {"speed": 70.0}, 0.75, 1e-12),
        ("membership:speed:medium", {"speed": 55.0}, 1.0, 1e-12),
        ("membership:speed:slow", {"speed": 47.5}, 0.5, 1e-12),
        ("membership:speed:fast", {"speed": 80.0}, 1.0, 1e-12),
    ]),
    "joint1_error_only.fcl": ("SPEC 3.3.1", [
        ("output:u", {"e": 0.0026}, 0.333, 1e-9),
        ("output:u", {"e": 0.001}, 0.12808, 5e-6),
        ("output:u", {"e": 0.01}, 0.49888, 5e-6),
        ("output:u", {"e": -0.05}, -0.82205, 5e-6),
        ("output:u", {"e": 0.2}, 1.0, 1e-12),
    ]),
    "fikm_element.fcl": ("SPEC 4.3.3", [
        ("output:dtheta", {"c": -0.3, "dx": 0.01}, -0.0291667, 5e-7),
        ("output:dtheta", {"c": 0.8, "dx": 0.005}, 0.00625, 5e-7),
        ("output:dtheta", {"c": 0.55, "dx": 0.015}, 0.0328125, 5e-7),
        ("output:dtheta", {"c": -1.0, "dx": 0.01}, -0.0145833, 5e-7),
        ("output:dtheta", {"c": 0.15, "dx": 0.01}, 0.0145833, 5e-7),
    ]),
    "amplification.fcl": ("SPEC 4.6.3", [
        ("output:rho", {"error": 0.001, "oscillation": 0}, 1.0, 1e-9),
        ("output:rho", {"error": 0.0125, "oscillation": 0}, 2.6, 1e-9),
        ("output:rho", {"error": 0.03, "oscillation": 0}, 1.76, 1e-9),
        ("output:rho", {"error": 0.1, "oscillation": 0}, 0.8, 1e-9),
        ("output:rho", {"error": 0.0125, "oscillation": 5}, 0.4, 1e-9),
        ("output:rho", {"error": 0.001, "oscillation": 4}, 0.1, 1e-9),
    ]),
}  # fmt: skip


#: what every claim depends on (why it may not reproduce)
DEPENDS_ON = "A legible test vector: a miss is an engine error."


def check_vectors(examples_dir: str | Path = EXAMPLES) -> list[dict]:
    """Evaluate every vector; one row per vector with interpreted and compiled values."""
    from fuzzyarm.fuzzy import load

    examples_dir = Path(examples_dir)
    if not examples_dir.is_dir():
        raise DefinitionError(f"examples folder not found: {examples_dir}")
    rows = []
    for file, (source, vectors) in VECTORS.items():
        ctl = load(examples_dir / file)
        compiled = ctl.compile()
        rows += [_check(ctl, compiled, file, source, *vector) for vector in vectors]
    return rows


def _check(ctl, compiled, file, source, kind, inputs, expected, tol) -> dict:
    """One vector: interpreted and compiled values against the expected one."""
    what, *names = kind.split(":")
    if what == "membership":
        variable, term = names
        var = next(v for v in ctl.inputs if v.name == variable)
        mf = next(t.mf for t in var.terms if t.name == term)
        value = compiled_value = float(mf(inputs[variable]))
    else:
        value = float(ctl.evaluate(inputs)[names[0]])
        compiled_value = float(compiled.evaluate(inputs)[names[0]])
    return {
        "file": file,
        "quantity": kind,
        "inputs": json.dumps(inputs),
        "expected": expected,
        "interpreted": value,
        "compiled": compiled_value,
        "tolerance": tol,
        "ok": abs(value - expected) <= tol and abs(compiled_value - expected) <= tol,
        "source": source,
    }


def markdown(rows: list[dict]) -> str:
    """Every vector: the report's (or SPEC's) value beside the interpreter's and the compiled
    evaluator's."""
    lines = ["# The report's FLC test vectors", "",
             "| controller | quantity | inputs | report | interpreted | compiled | tolerance "
             "| within | source |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        inputs = ", ".join(f"{k} = {v:g}" for k, v in json.loads(r["inputs"]).items())
        lines.append(f"| {r['file']} | {r['quantity']} | {inputs} | {r['expected']:.6g} | "
                     f"{r['interpreted']:.6g} | {r['compiled']:.6g} | {r['tolerance']:.0e} | "
                     f"{'yes' if r['ok'] else '**no**'} | {r['source']} |")
    return "\n".join(lines) + "\n"


def claims(rows: list[dict]) -> list[Claim]:
    """One claim per controller file (id ``flc.vectors.<file stem>``): all its vectors hold."""
    out = []
    for file in dict.fromkeys(row["file"] for row in rows):
        mine = [row for row in rows if row["file"] == file]
        bad = [row for row in mine if not row["ok"]]
        worst = max(
            max(abs(r["interpreted"] - r["expected"]), abs(r["compiled"] - r["expected"]))
            for r in mine
        )
        out.append(Claim(
            f"flc.vectors.{Path(file).stem}", f"{file} reproduces {mine[0]['source']}",
            f"{len(mine) - len(bad)}/{len(mine)} vectors, max deviation {worst:.2e}",
            not bad, DEPENDS_ON))
    return out


def run_all(out_dir: str | Path, quick: bool = False, progress: bool = True) -> StudyResult:
    """Check all vectors, write ``vectors.csv`` and ``vectors.md`` and return the claim
    verdicts (``data["rows"]``: every vector)."""
    from fuzzyarm.infra.files import atomic_write

    rows = check_vectors()
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    files = [atomic_write(Path(out_dir) / "vectors.csv", buffer.getvalue()),
             atomic_write(Path(out_dir) / "vectors.md", markdown(rows))]
    return StudyResult("flc", claims(rows), files=files, data={"rows": rows})
