"""fuzzylite's own FCL and FIS exports of its example controllers, checked against the
``.fld`` tables fuzzylite computed for them.

The fuzzylite C++ repository (github.com/fuzzylite/fuzzylite, GPL: read in place, never
copied into this repository) ships each example as ``.fll``, ``.fcl``, ``.fis`` and ``.fld``.
For each of its 39 examples this reads the ``.fcl`` with ``loads_fcl`` and the ``.fis`` with
``loads_fis(semantics="fuzzylite")`` (the tables are fuzzylite's), restores what neither
format stores from the ``.fll`` (each output's resolution and integration rule, the
out-of-range policy) and compares every ``.fld`` row (|got − ref| ≤ 1e-6 · max(1, |ref|), as
``fuzzylite_conformance.py``).

fuzzylite writes these files with three decimals, so some tables cannot be reproduced from
any of them: the ``.fll`` beside them, read by fuzzylite's own engine (pyfuzzylite 8.0.6),
misses the same rows (docs/fuzzy-interchange.md). A row off the ``.fld`` but equal to the
example's ``.fll`` read by ``loads_fll`` (the same rounded numbers; pyfuzzylite's full-precision
examples all reproduce through it) counts as *rounded*: the export's loss, not the reader's.
Rows that agree are those equal to the ``.fld`` or rounded::

    python benchmarks/fuzzylite_exports.py [--repo DIR] [--cache DIR]

``--repo``: a clone (or bare git directory) of the fuzzylite repository; without it the
repository is cloned (``git clone --depth 1``, at ``COMMIT``) into ``--cache`` (default
``~/.cache/fuzzyarm/fuzzylite-cpp``). Prints one line per example and format and the totals:
files that load, and rows that agree among the files that load.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

from fuzzyarm.fuzzy import loads_fcl, loads_fis, loads_fll
from fuzzylite_conformance import fld_table, restore, rows_off

URL = "https://github.com/fuzzylite/fuzzylite"
COMMIT = "13b3122f5c353c0389ed4e66041d548c44ec9df6"  # 2025-03-01


@dataclass(frozen=True)
class Outcome:
    """One export's result: ``error`` is why it did not load ("" if it did)."""

    name: str
    fmt: str
    rows: int = 0
    bad_rows: int = 0  # off the .fld
    rounded: int = 0  # of those, equal to the rounded .fll
    error: str = ""

    @property
    def loaded(self) -> bool:
        return not self.error


class Repo:
    """Files of a fuzzylite checkout or bare git directory, by path."""

    def __init__(self, path: Path):
        self.path = path
        self.bare = not (path / "examples").is_dir()

    def names(self) -> list[str]:
        """Every example (path below ``examples/`` without extension) with all four files."""
        if self.bare:
            listing = subprocess.run(
                ["git", "-C", str(self.path), "ls-tree", "-r", "--name-only", "HEAD", "examples"],
                check=True, capture_output=True, text=True,
            ).stdout.split()  # fmt: skip
        else:
            listing = [str(p.relative_to(self.path)) for p in (self.path / "examples").rglob("*")]
        files = set(listing)
        stems = sorted(f[len("examples/") : -4] for f in files if f.endswith(".fld"))
        return [
            s for s in stems if all(f"examples/{s}.{e}" in files for e in ("fll", "fcl", "fis"))
        ]

    def text(self, name: str, ext: str) -> str:
        rel = f"examples/{name}.{ext}"
        if self.bare:
            data = subprocess.run(
                ["git", "-C", str(self.path), "show", f"HEAD:{rel}"],
                check=True,
                capture_output=True,
            ).stdout
        else:
            data = (self.path / rel).read_bytes()
        return data.decode("utf-8")


def clone(cache: Path) -> Path:
    """The fuzzylite repository at ``COMMIT`` in ``cache`` (cloned if absent)."""
    target = cache / COMMIT[:12]
    if not (target / "examples").is_dir():
        cache.mkdir(parents=True, exist_ok=True)
        subprocess.run(["git", "clone", "--quiet", URL, str(target)], check=True)
        subprocess.run(["git", "-C", str(target), "checkout", "--quiet", COMMIT], check=True)
    return target


def check(repo: Repo, name: str) -> list[Outcome]:
    """The FCL and FIS outcomes of example ``name``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a repeated term (juggler) warns
        ref = loads_fll(repo.text(name, "fll"), file=f"{name}.fll")
    head, rows = fld_table(repo.text(name, "fld"))
    out = []
    readers = {
        "fcl": lambda text, file: loads_fcl(text, file=file),
        "fis": lambda text, file: loads_fis(text, file=file, semantics="fuzzylite"),
    }
    for fmt, read in readers.items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ctl = restore(read(repo.text(name, fmt), f"{name}.{fmt}"), ref)
                off = rows_off(ctl, head, rows)[0]
                same = off & ~rows_off(ctl, head, _as_table(ref, head, rows))[0]
        except Exception as exc:  # report any failure as the reason
            out.append(Outcome(name, fmt, len(rows), error=f"{type(exc).__name__}: {exc}"))
            continue
        out.append(Outcome(name, fmt, len(rows), int(off.sum()), int(same.sum())))
    return out


def _as_table(ref, head: list[str], rows: np.ndarray) -> np.ndarray:
    """The table ``rows`` with its outputs recomputed by controller ``ref``."""
    n = len(ref.inputs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = ref.evaluate({v: rows[:, i] for i, v in enumerate(head[:n])})
    return np.column_stack([rows[:, :n], *(np.asarray(got[o], float) for o in head[n:])])


def run(repo: Repo) -> list[Outcome]:
    """Every example's outcomes."""
    return [o for name in repo.names() for o in check(repo, name)]


@dataclass(frozen=True)
class Totals:
    """One format's totals: files, and rows among the files that load."""

    loaded: int
    files: int
    exact: int  # rows equal to the .fld
    rounded: int  # rows off the .fld only as the rounded .fll is
    rows: int

    @property
    def agree(self) -> int:
        return self.exact + self.rounded


def totals(outcomes: list[Outcome], fmt: str) -> Totals:
    """The totals of format ``fmt``."""
    mine = [o for o in outcomes if o.fmt == fmt]
    loaded = [o for o in mine if o.loaded]
    rows = sum(o.rows for o in loaded)
    exact = rows - sum(o.bad_rows for o in loaded)
    return Totals(len(loaded), len(mine), exact, sum(o.rounded for o in loaded), rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repo", type=Path, help="a fuzzylite clone or bare git directory")
    parser.add_argument("--cache", type=Path, default=Path.home() / ".cache/fuzzyarm/fuzzylite-cpp")
    args = parser.parse_args(argv)
    outcomes = run(Repo(args.repo or clone(args.cache)))
    for o in outcomes:
        off = o.bad_rows - o.rounded
        status = "LOAD" if not o.loaded else ("ok" if not off else "ROWS")
        detail = o.error or (f"{off}/{o.rows} rows off" if off else "")
        if o.rounded:
            detail = f"{detail}  ({o.rounded} rows off the .fld as the rounded .fll is)".strip()
        print(f"{status:4} {o.fmt} {o.name:42} {detail}")
    for fmt in ("fcl", "fis"):
        t = totals(outcomes, fmt)
        share = 100.0 * t.agree / t.rows if t.rows else 0.0
        print(
            f"{fmt.upper()}: {t.loaded}/{t.files} load; {t.agree}/{t.rows} rows agree "
            f"({share:.2f} %): {t.exact} equal to the .fld, {t.rounded} as the rounded .fll"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
