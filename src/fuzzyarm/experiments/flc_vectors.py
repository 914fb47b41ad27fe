"""The report's fuzzy controllers, checked against the SPEC's published test vectors.

Loads the example FCL files (``examples/*.fcl``) through the engine's reader, evaluates them
with the interpreter and the compiled evaluator, and compares with the values the report
states or the SPEC reconstructs (SPEC §2.6, §3.3.1, §4.3.3, §4.6.3).
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from fuzzyarm.errors import DefinitionError

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"

#: (example file, kind, inputs, expected value, tolerance, source)
VECTORS: list[tuple[str, str, dict[str, float], float, float, str]] = [
    ("speed.fcl", "membership:speed:slow", {"speed": 70.0}, 0.0, 1e-12, "SPEC 2.6 / EQ A 1-1"),
    ("speed.fcl", "membership:speed:medium", {"speed": 70.0}, 0.25, 1e-12, "SPEC 2.6"),
    ("speed.fcl", "membership:speed:fast", {"speed": 70.0}, 0.75, 1e-12, "SPEC 2.6"),
    ("speed.fcl", "membership:speed:medium", {"speed": 55.0}, 1.0, 1e-12, "SPEC 2.6"),
    ("speed.fcl", "membership:speed:slow", {"speed": 47.5}, 0.5, 1e-12, "SPEC 2.6"),
    ("speed.fcl", "membership:speed:fast", {"speed": 80.0}, 1.0, 1e-12, "SPEC 2.6"),
    ("joint1_error_only.fcl", "output:u", {"e": 0.0026}, 0.333, 1e-9, "SPEC 3.3.1"),
    ("joint1_error_only.fcl", "output:u", {"e": 0.001}, 0.12808, 5e-6, "SPEC 3.3.1"),
    ("joint1_error_only.fcl", "output:u", {"e": 0.01}, 0.49888, 5e-6, "SPEC 3.3.1"),
    ("joint1_error_only.fcl", "output:u", {"e": -0.05}, -0.82205, 5e-6, "SPEC 3.3.1"),
    ("joint1_error_only.fcl", "output:u", {"e": 0.2}, 1.0, 1e-12, "SPEC 3.3.1"),
    ("fikm_element.fcl", "output:dtheta", {"c": -0.3, "dx": 0.01}, -0.0291667, 5e-7, "SPEC 4.3.3"),
    ("fikm_element.fcl", "output:dtheta", {"c": 0.8, "dx": 0.005}, 0.00625, 5e-7, "SPEC 4.3.3"),
    ("fikm_element.fcl", "output:dtheta", {"c": 0.55, "dx": 0.015}, 0.0328125, 5e-7, "SPEC 4.3.3"),
    ("fikm_element.fcl", "output:dtheta", {"c": -1.0, "dx": 0.01}, -0.0145833, 5e-7, "SPEC 4.3.3"),
    ("fikm_element.fcl", "output:dtheta", {"c": 0.15, "dx": 0.01}, 0.0145833, 5e-7, "SPEC 4.3.3"),
    ("amplification.fcl", "output:rho", {"error": 0.001, "oscillation": 0}, 1.0, 1e-9, "SPEC 4.6.3"),
    ("amplification.fcl", "output:rho", {"error": 0.0125, "oscillation": 0}, 2.6, 1e-9, "SPEC 4.6.3"),
    ("amplification.fcl", "output:rho", {"error": 0.03, "oscillation": 0}, 1.76, 1e-9, "SPEC 4.6.3"),
    ("amplification.fcl", "output:rho", {"error": 0.1, "oscillation": 0}, 0.8, 1e-9, "SPEC 4.6.3"),
    ("amplification.fcl", "output:rho", {"error": 0.0125, "oscillation": 5}, 0.4, 1e-9, "SPEC 4.6.3"),
    ("amplification.fcl", "output:rho", {"error": 0.001, "oscillation": 4}, 0.1, 1e-9, "SPEC 4.6.3"),
]


def check_vectors(examples_dir: str | Path = EXAMPLES) -> list[dict]:
    """Evaluate every vector; one row per vector with interpreted and compiled values."""
    from fuzzyarm.fuzzy import load

    examples_dir = Path(examples_dir)
    if not examples_dir.is_dir():
        raise DefinitionError(f"examples folder not found: {examples_dir}")
    controllers: dict = {}
    rows = []
    for file, kind, inputs, expected, tol, source in VECTORS:
        if file not in controllers:
            ctl = load(examples_dir / file)
            controllers[file] = (ctl, ctl.compile())
        ctl, compiled = controllers[file]
        what, *names = kind.split(":")
        if what == "membership":
            variable, term = names
            var = next(v for v in ctl.inputs if v.name == variable)
            mf = next(t.mf for t in var.terms if t.name == term)
            value = compiled_value = float(mf(inputs[variable]))
        else:
            value = float(ctl.evaluate(inputs)[names[0]])
            compiled_value = float(compiled.evaluate(inputs)[names[0]])
        rows.append(
            {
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
        )
    return rows


def run_all(out_dir: str | Path, quick: bool = False, progress: bool = True) -> dict:
    """Check all vectors, write ``vectors.csv`` and return the claim verdicts."""
    from fuzzyarm.cli._util import atomic_write

    rows = check_vectors()
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(Path(out_dir) / "vectors.csv", buffer.getvalue())
    claims = []
    for file in dict.fromkeys(row["file"] for row in rows):
        mine = [row for row in rows if row["file"] == file]
        bad = [row for row in mine if not row["ok"]]
        worst = max(
            max(abs(r["interpreted"] - r["expected"]), abs(r["compiled"] - r["expected"]))
            for r in mine
        )
        claims.append(
            {
                "claim": f"{file} reproduces {mine[0]['source']}",
                "reproduced": not bad,
                "detail": f"{len(mine) - len(bad)}/{len(mine)} vectors, max deviation {worst:.2e}",
            }
        )
    return {"claims": claims, "rows": rows}
