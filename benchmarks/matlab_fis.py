"""``.fis`` files MATLAB users wrote and published, read by ``load`` and evaluated against
MATLAB's documented semantics (``matlab_reference.py``, an independent naive evaluator).

The files stay where they are (their repositories' licences vary: they are read, never copied
into this repository); ``matlab_fis_corpus.txt`` lists the ones measured (repository, commit,
path). For every ``.fis`` file under ``DIR`` this loads it (MATLAB semantics, the default), and
evaluates it and the reference on the same seeded inputs: 180 points inside the input ranges
and 20 up to 10 % outside them (MATLAB evaluates those as given). A row agrees when every
output is within 1e-9 × the output range of the reference::

    python benchmarks/matlab_fis.py DIR
    python benchmarks/matlab_fis.py --manifest benchmarks/matlab_fis_corpus.txt [--cache DIR]

``--manifest`` downloads the listed files (raw.githubusercontent.com, at their commits) into
``--cache`` (default ``~/.cache/fuzzyarm/matlab-fis``) unless they are there, and measures them.

Prints one line per file (``load``: refused, with the reason; ``rows``: rows off) and the
totals: files that load, and rows that agree among the files the reference evaluates.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fuzzyarm.fuzzy import load
from fuzzyarm.infra.errors import FuzzyarmError
from matlab_reference import UnsupportedFis, evaluate

TOLERANCE = 1e-9  # × the output's range width
POINTS = 200


@dataclass(frozen=True)
class Outcome:
    """One file's result (``error``: why it was refused; ``reference``: why the reference
    could not evaluate it)."""

    path: str
    loaded: bool
    rows: int = 0
    bad_rows: int = 0
    error: str = ""
    reference: str = ""


def inputs(ctl, seed: int = 0) -> np.ndarray:
    """Seeded input rows (POINTS, inputs): 90 % inside each range, 10 % up to 10 % outside."""
    rng = np.random.default_rng(seed)
    cols = []
    for var in ctl.inputs:
        lo, hi = var.range
        inside = rng.uniform(lo, hi, POINTS - POINTS // 10)
        width = hi - lo
        outside = np.concatenate([rng.uniform(lo - 0.1 * width, lo, POINTS // 20),
                                  rng.uniform(hi, hi + 0.1 * width, POINTS // 20)])  # fmt: skip
        cols.append(np.concatenate([inside, outside]))
    return np.column_stack(cols)


def check(path: Path, root: Path) -> Outcome:
    """Load ``path``, evaluate it and the reference, count the rows off."""
    name = str(path.relative_to(root))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ctl = load(path)
    except FuzzyarmError as exc:
        return Outcome(name, False, error=str(exc).replace(str(path), "").lstrip(":"))
    rows = inputs(ctl)
    try:
        ref = evaluate(path.read_bytes().decode("utf-8", "replace"), rows)
    except UnsupportedFis as exc:
        return Outcome(name, True, reference=str(exc))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = ctl.evaluate({v.name: rows[:, i] for i, v in enumerate(ctl.inputs)})
    bad = np.zeros(len(rows), dtype=bool)
    for j, var in enumerate(ctl.outputs):
        width = var.range[1] - var.range[0] or 1.0
        bad |= ~(np.abs(np.asarray(got[var.name]) - ref[:, j]) <= TOLERANCE * width)
    return Outcome(name, True, len(rows), int(bad.sum()))


def run(root: Path) -> list[Outcome]:
    """Every ``.fis`` file under ``root``, in path order."""
    return [check(p, root) for p in sorted(root.rglob("*.fis")) if p.is_file()]


def fetch(manifest: Path, cache: Path) -> Path:
    """The files ``manifest`` lists (``repo commit path`` lines), downloaded into ``cache``
    as ``owner+name/path`` unless present."""
    import urllib.parse
    import urllib.request

    for line in manifest.read_text(encoding="utf-8").splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        repo, commit, path = line.split(" ", 2)
        target = cache / repo.replace("/", "+") / path
        if not target.exists():
            url = f"https://raw.githubusercontent.com/{repo}/{commit}/{urllib.parse.quote(path)}"
            target.parent.mkdir(parents=True, exist_ok=True)
            with urllib.request.urlopen(url, timeout=60) as response:
                target.write_bytes(response.read())
    return cache


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", type=Path, nargs="?", help="a folder of published .fis files")
    parser.add_argument("--manifest", type=Path, help="download the files this list names")
    parser.add_argument("--cache", type=Path, default=Path.home() / ".cache/fuzzyarm/matlab-fis")
    args = parser.parse_args(argv)
    if (args.root is None) == (args.manifest is None):
        parser.error("give a folder or --manifest")
    outcomes = run(args.root or fetch(args.manifest, args.cache))
    for o in outcomes:
        if not o.loaded:
            status, detail = "LOAD", o.error
        elif o.reference:
            status, detail = "ok", f"(reference: {o.reference})"
        else:
            status = "ROWS" if o.bad_rows else "ok"
            detail = f"{o.bad_rows}/{o.rows} rows off" if o.bad_rows else ""
        print(f"{status:4} {o.path}  {detail}")
    loaded = [o for o in outcomes if o.loaded]
    rows = sum(o.rows for o in loaded)
    good = rows - sum(o.bad_rows for o in loaded)
    compared = sum(1 for o in loaded if o.rows)
    print(
        f"{len(loaded)}/{len(outcomes)} load; {good}/{rows} rows agree with MATLAB's semantics "
        f"({100.0 * good / max(rows, 1):.2f} %) over {compared} files"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
