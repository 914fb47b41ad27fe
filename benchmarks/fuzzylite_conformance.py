"""Conformance with fuzzylite's example suite: pyfuzzylite 8.0.6's 61 FLL controllers and the
``.fld`` tables of inputs and outputs fuzzylite computes for them.

The wheel is downloaded with ``pip download --no-deps pyfuzzylite==8.0.6`` (not installed, and
its files are not copied anywhere: they are read from the wheel) into ``--cache`` (default
``~/.cache/fuzzyarm/fuzzylite``). For every controller it checks that the FLL loads, that every
``.fld`` row is reproduced (|got − ref| ≤ 1e-6 · max(1, |ref|), NaN matching NaN, and ±inf
the output's default, which fuzzyarm gives where fuzzylite gives ±inf; the file's own
resolution and fuzzylite's midpoint integration, as the FLL reader sets them), and that its FCL
and FIS exports (``dumps_fcl``/``dumps_fis``) read back and, with what neither format stores
(each output's resolution and integration rule, the out-of-range policy) restored, reproduce
the ``.fld`` too (``fcl ok``; ``read``: reads back but does not reproduce; ``no``: refused or
unreadable)::

    python benchmarks/fuzzylite_conformance.py [--cache DIR] [--wheel FILE]

Prints one line per controller and the totals; exit status 1 if a controller fails to load or
reproduce its table, except those listed in ``KNOWN`` (with the reason).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from fuzzyarm.fuzzy import dumps_fcl, dumps_fis, loads_fcl, loads_fis, loads_fll

VERSION = "8.0.6"
RTOL = 1e-6
#: controllers expected to fail, and why
KNOWN = {
    "terms/discrete": "fuzzylite itself does not reproduce this table (pyfuzzylite 8.0.6)",
}


@dataclass(frozen=True)
class Result:
    """One controller's outcome (``error``: why it did not load or evaluate, else "")."""

    name: str
    loaded: bool
    rows: int = 0
    bad_rows: int = 0
    max_error: float = 0.0
    fcl: str = ""  # "" when the FCL export reads back, else the reason
    fis: str = ""
    error: str = ""
    fcl_rows: bool = False  # the FCL export read back reproduces every .fld row
    fis_rows: bool = False

    @property
    def reproduced(self) -> bool:
        return self.loaded and not self.error and self.rows > 0 and self.bad_rows == 0


def fetch_wheel(cache: Path) -> Path:
    """The pyfuzzylite wheel in ``cache`` (downloaded by pip if absent)."""
    cache.mkdir(parents=True, exist_ok=True)
    found = sorted(cache.glob(f"pyfuzzylite-{VERSION}-*.whl"))
    if not found:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "--quiet", "--no-deps",
             f"pyfuzzylite=={VERSION}", "-d", str(cache)],
            check=True,
        )  # fmt: skip
        found = sorted(cache.glob(f"pyfuzzylite-{VERSION}-*.whl"))
    if not found:
        raise FileNotFoundError(f"no pyfuzzylite {VERSION} wheel in {cache}")
    return found[0]


def examples(wheel: Path) -> list[tuple[str, str, str]]:
    """(name, FLL text, FLD text) of every example in the wheel, sorted by name."""
    out = []
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for path in sorted(n for n in names if n.endswith(".fll") and "/examples/" in n):
            fld = path[:-4] + ".fld"
            if fld in names:
                name = path.split("/examples/", 1)[1][:-4]
                out.append((name, z.read(path).decode(), z.read(fld).decode()))
    return out


def fld_table(fld: str) -> tuple[list[str], np.ndarray]:
    lines = [ln for ln in fld.splitlines() if ln.strip()]
    return lines[0].split(), np.array([[float(v) for v in ln.split()] for ln in lines[1:]])


def _reads_back(dump, load, ctl):
    """(controller read back from ``dump(ctl)``, or None; the failure's reason, or "")."""
    try:
        return load(dump(ctl)), ""
    except Exception as exc:  # report any failure as the reason
        return None, f"{type(exc).__name__}: {exc}"


def restore(back, ctl):
    """``back`` with what neither FCL nor FIS stores taken from ``ctl``: each output's
    resolution and integration rule, and the out-of-range policy."""
    original = {v.name: v for v in ctl.outputs}
    outputs = tuple(
        replace(v, resolution=original[v.name].resolution,
                integration=original[v.name].integration)
        for v in back.outputs
    )  # fmt: skip
    return replace(back, outputs=outputs, out_of_range=ctl.out_of_range)


def _bad_rows(ctl, head: list[str], rows: np.ndarray) -> tuple[int, float]:
    """(rows off, largest relative error) of ``ctl`` against an ``.fld`` table."""
    bad, worst = rows_off(ctl, head, rows)
    return int(bad.sum()), worst


def rows_off(ctl, head: list[str], rows: np.ndarray) -> tuple[np.ndarray, float]:
    """(which rows are off, largest relative error) of ``ctl`` against an ``.fld`` table."""
    n_in = len(ctl.inputs)
    got = ctl.evaluate({v: rows[:, i] for i, v in enumerate(head[:n_in])})
    bad = np.zeros(len(rows), dtype=bool)
    worst = 0.0
    for j, out in enumerate(head[n_in:]):
        ref, y = rows[:, n_in + j], np.asarray(got[out], dtype=float)
        default = ctl.variable(out).default
        absent = np.isnan(y) if np.isnan(default) else y == default
        # NaN for NaN; where fuzzylite gives ±inf, fuzzyarm gives the output's default
        same = (np.isnan(ref) & np.isnan(y)) | (y == ref) | (np.isinf(ref) & absent)
        with np.errstate(invalid="ignore"):
            err = np.where(same, 0.0, np.abs(y - ref) / np.maximum(1.0, np.abs(ref)))
        err = np.where(np.isnan(err), np.inf, err)
        bad |= err > RTOL
        worst = max(worst, float(err.max(initial=0.0)))
    return bad, worst


def _export_reproduces(back, ctl, head, rows) -> bool:
    if back is None:
        return False
    try:
        return _bad_rows(restore(back, ctl), head, rows)[0] == 0
    except Exception:  # an export that cannot evaluate does not reproduce
        return False


def check(name: str, fll: str, fld: str) -> Result:
    """Load ``fll``, evaluate the ``fld`` inputs and compare the outputs."""
    try:
        ctl = loads_fll(fll, file=f"{name}.fll")
    except Exception as exc:
        return Result(name, False, error=str(exc))
    fcl_ctl, fcl = _reads_back(dumps_fcl, loads_fcl, ctl)
    fis_ctl, fis = _reads_back(dumps_fis, loads_fis, ctl)
    head, rows = fld_table(fld)
    try:
        bad, worst = _bad_rows(ctl, head, rows)
    except Exception as exc:
        return Result(name, True, len(rows), fcl=fcl, fis=fis, error=str(exc))
    return Result(
        name, True, len(rows), bad, worst, fcl, fis,
        fcl_rows=_export_reproduces(fcl_ctl, ctl, head, rows),
        fis_rows=_export_reproduces(fis_ctl, ctl, head, rows),
    )  # fmt: skip


def run(wheel: Path) -> list[Result]:
    """Check every example of ``wheel``."""
    return [check(*ex) for ex in examples(wheel)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cache", type=Path, default=Path.home() / ".cache/fuzzyarm/fuzzylite")
    parser.add_argument("--wheel", type=Path, help="a pyfuzzylite wheel already downloaded")
    args = parser.parse_args(argv)
    results = run(args.wheel or fetch_wheel(args.cache))
    failed = []
    for r in results:
        status = "ok" if r.reproduced else ("LOAD" if not r.loaded else "ROWS")
        extra = r.error or (f"{r.bad_rows}/{r.rows} rows off" if r.bad_rows else "")
        exports = "  ".join(
            f"{kind} {'no' if why else ('ok' if same else 'read')}"
            for kind, why, same in (("fcl", r.fcl, r.fcl_rows), ("fis", r.fis, r.fis_rows))
        )
        known = f" (known: {KNOWN[r.name]})" if r.name in KNOWN and not r.reproduced else ""
        print(f"{status:4} {r.name:48} max err {r.max_error:.1e}  {exports}  {extra}{known}")
        if not r.reproduced and r.name not in KNOWN:
            failed.append(r.name)
    n = len(results)
    print(
        f"{sum(r.loaded for r in results)}/{n} load, {sum(r.reproduced for r in results)}/{n} "
        f"reproduce their .fld; exports that read back (and reproduce the .fld): FCL "
        f"{sum(r.loaded and not r.fcl for r in results)}/{n} "
        f"({sum(r.fcl_rows for r in results)}), FIS "
        f"{sum(r.loaded and not r.fis for r in results)}/{n} ({sum(r.fis_rows for r in results)})"
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
