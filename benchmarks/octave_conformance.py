"""fuzzyarm against GNU Octave's fuzzy-logic-toolkit (a MATLAB-compatible engine with known
departures of its own), on the project's ``.fis`` files and generated ones.

Every file is evaluated on the same seeded inputs by fuzzyarm (MATLAB semantics), by
``matlab_reference.py`` as MATLAB computes it, and by Octave (one ``octave-cli`` run for all
files; ``pkg load fuzzy-logic-toolkit``). fuzzyarm must equal the MATLAB reference; every row
where Octave differs from fuzzyarm is put in the class of the one known Octave departure that
reproduces it (``matlab_reference.OCTAVE``), or "unexplained"; a row where Octave stops with an
error (a Sugeno output no rule reaches) is an "Octave error". A file Octave's reader refuses
(stricter than MATLAB's: ``trimf``/``trapmf`` with equal feet, ``gbellmf`` with a non-integer
b, the ``Default=`` key, ``probor``) counts as "refused by Octave"::

    python benchmarks/octave_conformance.py [--generated N]

Prints per file the rows equal, the rows per class, and the totals. Needs ``octave-cli`` and
the toolkit (Debian: ``apt-get install octave octave-fuzzy-logic-toolkit``).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fuzzyarm.fuzzy import dumps_fis, load, loads_fis
from fuzzyarm.infra import shipped
from matlab_reference import OCTAVE, evaluate

ROOT = Path(__file__).resolve().parents[1]
TOLERANCE = 1e-9  # × the output range
POINTS = 60
SHAPES = {  # the generator's MATLAB shapes (parameters Octave accepts), by name
    "trimf": lambda r, lo, w: sorted(r.uniform(lo, lo + w, 3)),
    "trapmf": lambda r, lo, w: sorted(r.uniform(lo, lo + w, 4)),
    "gaussmf": lambda r, lo, w: [r.uniform(0.1, 0.4) * w, r.uniform(lo, lo + w)],
    "gbellmf": lambda r, lo, w: [
        r.uniform(0.1, 0.3) * w,
        int(r.integers(1, 4)),
        r.uniform(lo, lo + w),
    ],
    "sigmf": lambda r, lo, w: [r.choice([-1, 1]) * r.uniform(2, 10) / w, r.uniform(lo, lo + w)],
}


def available() -> str:
    """ "" if Octave and the toolkit run here, else why not."""
    if shutil.which("octave-cli") is None:
        return "octave-cli is not installed"
    done = subprocess.run(
        ["octave-cli", "-q", "--eval", "pkg load fuzzy-logic-toolkit; disp(42)"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    return "" if "42" in done.stdout else "the fuzzy-logic-toolkit package does not load"


def generated(n: int, seed: int = 7) -> list[tuple[str, str]]:
    """``n`` seeded random ``.fis`` files (Mamdani and Sugeno, 1–3 inputs, every defuzzifier
    and method Octave and MATLAB share)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        sugeno = k % 3 == 2
        n_in = int(rng.integers(1, 4))
        lines = ["[System]", f"Name='gen{k}'", f"Type='{'sugeno' if sugeno else 'mamdani'}'",
                 "Version=2.0", f"NumInputs={n_in}", "NumOutputs=1"]  # fmt: skip
        methods = {
            "AndMethod": rng.choice(["min", "prod"]),
            "OrMethod": "max",
            "ImpMethod": rng.choice(["min", "prod"]),
            "AggMethod": "sum" if sugeno else rng.choice(["max", "sum"]),
            "DefuzzMethod": rng.choice(["wtaver", "wtsum"]) if sugeno
            else rng.choice(["centroid", "centroid", "bisector", "mom", "som", "lom"]),
        }  # fmt: skip
        body, sizes = [], []
        for i in range(n_in):
            lo, w = float(rng.uniform(-5, 5)), float(rng.uniform(1, 10))
            m = int(rng.integers(2, 4))
            sizes.append(m)
            body += ["", f"[Input{i + 1}]", f"Name='x{i}'", f"Range=[{lo!r} {lo + w!r}]",
                     f"NumMFs={m}"]  # fmt: skip
            for j in range(m):
                kind = rng.choice(list(SHAPES))
                params = " ".join(repr(float(v)) for v in SHAPES[kind](rng, lo, w))
                body.append(f"MF{j + 1}='m{j}':'{kind}',[{params}]")
        lo, w = float(rng.uniform(-5, 5)), float(rng.uniform(1, 10))
        body += ["", "[Output1]", "Name='y'", f"Range=[{lo!r} {lo + w!r}]", "NumMFs=3"]
        for j in range(3):
            if sugeno:
                coefs = [repr(float(v)) for v in rng.uniform(-1, 1, n_in + 1)]
                kind, params = ("constant", coefs[-1]) if j == 0 else ("linear", " ".join(coefs))
            else:
                kind = rng.choice(["trimf", "trapmf", "gaussmf"])
                params = " ".join(repr(float(v)) for v in SHAPES[kind](rng, lo, w))
            body.append(f"MF{j + 1}='o{j}':'{kind}',[{params}]")
        rules = []
        for _ in range(int(rng.integers(2, 7))):
            ante = [int(rng.integers(-1, m + 1)) if rng.random() < 0.8 else 0 for m in sizes]
            if not any(ante):
                ante[0] = 1
            weight = float(rng.choice([1.0, 0.5, 0.8]))
            rules.append(f"{' '.join(map(str, ante))}, {int(rng.integers(1, 4))} ({weight}) : "
                         f"{int(rng.integers(1, 3))}")  # fmt: skip
        lines += [f"NumRules={len(rules)}", *(f"{k}='{v}'" for k, v in methods.items())]
        out.append((f"generated/gen{k}.fis", "\n".join([*lines, *body, "", "[Rules]", *rules])))
    return out


def own() -> list[tuple[str, str]]:
    """The project's ``.fis`` test files and its shipped controllers written as ``.fis``."""
    files = [(f"tests/fuzzy/data/{p.name}", p.read_text())
             for p in sorted((ROOT / "tests/fuzzy/data").glob("*.fis"))]  # fmt: skip
    for name in ("joint1_error_only", "fikm_element", "amplification", "speed"):
        files.append((f"shipped/{name}.fis", dumps_fis(load(shipped.controller(name)))))
    return files


def inputs(text: str, seed: int = 0) -> np.ndarray:
    """Seeded input rows (POINTS, inputs) inside the ranges of ``text``'s inputs."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ctl = loads_fis(text)
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(*v.range, POINTS) for v in ctl.inputs])


def octave(files: list[tuple[str, str, np.ndarray]]) -> dict[str, tuple]:
    """Octave's (outputs, or None if its reader refused the file; the last error it gave) for
    each (name, text, rows); Inf marks a row it stopped on."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        script = ["pkg load fuzzy-logic-toolkit;"]
        for k, (_, text, rows) in enumerate(files):
            (folder / f"f{k}.fis").write_text(text, encoding="utf-8")
            np.savetxt(folder / f"x{k}.txt", rows, fmt="%.17g")
            script.append(  # row by row: an error on one row (Inf there) spares the others
                f"try, fis = readfis('{folder}/f{k}.fis'); x = dlmread('{folder}/x{k}.txt');"
                " y = zeros(rows(x), columns(fis.output)); for i = 1:rows(x), try,"
                " y(i, :) = evalfis(x(i, :), fis); catch err, y(i, :) = Inf; last = err.message;"
                " end, end;"
                f" dlmwrite('{folder}/y{k}.txt', y, 'precision', '%.17g');"
                f" if any(isinf(y(:))), f = fopen('{folder}/e{k}.txt', 'w'); fputs(f, last);"
                " fclose(f); end;"
                f" catch err, f = fopen('{folder}/e{k}.txt', 'w'); fputs(f, err.message);"
                " fclose(f); end"
            )
        (folder / "run.m").write_text("\n".join(script) + "\n")
        subprocess.run(["octave-cli", "-q", str(folder / "run.m")], capture_output=True,
                       text=True, timeout=1800)  # fmt: skip
        out: dict[str, tuple[np.ndarray | None, str]] = {}
        for k, (name, _, rows) in enumerate(files):
            y, e = folder / f"y{k}.txt", folder / f"e{k}.txt"
            values = (
                np.loadtxt(y, delimiter=",", ndmin=2).reshape(len(rows), -1) if y.exists() else None
            )
            out[name] = (values, e.read_text().strip() if e.exists() else "")
        return out


def _close(a: np.ndarray, b: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Rows where ``a`` and ``b`` agree (NaN with NaN) in every output."""
    same = (np.abs(a - b) <= TOLERANCE * width) | (np.isnan(a) & np.isnan(b))
    return same.all(axis=1)


def compare(name: str, text: str, rows: np.ndarray, octave_result: tuple) -> dict:
    """Per file: rows fuzzyarm leaves the MATLAB reference ("fuzzyarm off"), and the rows
    Octave agrees with fuzzyarm on or differs by each class."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ctl = loads_fis(text, file=name)
        ours = np.column_stack([np.asarray(ctl.evaluate(
            {v.name: rows[:, i] for i, v in enumerate(ctl.inputs)})[o], float)
            for o in ctl.output_names])  # fmt: skip
    width = np.array([v.range[1] - v.range[0] for v in ctl.outputs])
    result = {"fuzzyarm off": int((~_close(ours, evaluate(text, rows), width)).sum())}
    got_octave, error = octave_result
    if error:
        result["reason"] = error.splitlines()[0]
    if got_octave is None:
        result["refused by Octave"] = len(rows)
        return result
    failed = np.isinf(got_octave).any(axis=1)  # Octave stopped with an error on these rows
    equal = _close(got_octave, ours, width) & ~failed
    result["equal"] = int(equal.sum())
    if failed.any():
        result["Octave error"] = int(failed.sum())
    left = ~equal & ~failed
    for departure in OCTAVE:
        hit = left & _close(got_octave, evaluate(text, rows, departures=(departure,)), width)
        if hit.any():
            result[departure] = int(hit.sum())
        left &= ~hit
    together = left & _close(got_octave, evaluate(text, rows, departures=OCTAVE), width)
    if together.any():
        result["several"] = int(together.sum())
    if (left & ~together).any():
        result["unexplained"] = int((left & ~together).sum())
    return result


def run(n_generated: int = 30) -> list[tuple[str, dict]]:
    """Every file's comparison (Octave must be available)."""
    files = [(name, text, inputs(text)) for name, text in own() + generated(n_generated)]
    results = octave(files)
    return [(name, compare(name, text, rows, results[name])) for name, text, rows in files]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--generated", type=int, default=30, help="generated files (30)")
    args = parser.parse_args(argv)
    why = available()
    if why:
        print(f"skipped: {why}")
        return 0
    totals: Counter = Counter()
    for name, result in run(args.generated):
        counts = {k: v for k, v in result.items() if k != "reason"}
        totals.update(counts)
        reason = f"  ({result['reason']})" if result.get("reason") else ""
        print(f"{name:42} " + ", ".join(f"{k} {v}" for k, v in counts.items()) + reason)
    print("total: " + ", ".join(f"{k} {v}" for k, v in totals.items()))
    return 1 if totals["fuzzyarm off"] or totals["unexplained"] else 0


if __name__ == "__main__":
    sys.exit(main())
