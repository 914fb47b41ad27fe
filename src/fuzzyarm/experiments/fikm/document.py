"""The FIKM study's documents: CSV rows, Tables 10–13 in the report's layout (with the
oscillation marks) and the legible Table 11 column beside ours.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from fuzzyarm.experiments.fikm.data import TABLE_11_COLUMN


def _csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    if rows:
        keys = list(dict.fromkeys(k for r in rows for k in r))
        writer = csv.DictWriter(buf, fieldnames=keys, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})
    return buf.getvalue()


def report_table(rows: list[dict], key: str, columns: str = "scheme") -> str:
    """Markdown table in the report's layout: one row per ``columns`` value (scheme, or
    (scheme, rate)), one column per robot/trajectory; ``key`` values with oscillation marks."""
    def col(r):
        return (r["scheme"], r["rate"]) if columns == "rate" else r["scheme"]

    trajs = list(dict.fromkeys((r["robot"], r["trajectory"]) for r in rows))
    heads = [f"{'2L' if rb == 'planar2' else '3L'} #{t}" for rb, t in trajs]
    lines = ["| " + " | ".join(["scheme" + (" @ f_c" if columns == "rate" else ""), *heads])
             + " |", "|" + "---|" * (len(heads) + 1)]
    for c in sorted(dict.fromkeys(col(r) for r in rows)):
        label = f"{c[0]} @ {c[1]:g} Hz" if columns == "rate" else str(c)
        cells = []
        for tr in trajs:
            r = next(r for r in rows if (r["robot"], r["trajectory"]) == tr and col(r) == c)
            cells.append(f"{r[key]:.3g}{r['oscillation']}")
        lines.append("| " + " | ".join([label, *cells]) + " |")
    return "\n".join(lines) + "\n"


def table_11_beside_ours(rows: list[dict]) -> str:
    """Markdown: the legible Table 11 column beside ours for trajectory #6 of each arm and
    the median over the benchmark set, as values and as ratios to scheme 3."""
    heads = ["report (#6?)"]
    cols = [list(TABLE_11_COLUMN)]
    for robot in dict.fromkeys(r["robot"] for r in rows):
        six = {r["scheme"]: r["integral_error"] for r in rows
               if r["robot"] == robot and r["trajectory"] == 6}
        if len(six) == 3:
            heads.append(f"{'2L' if robot == 'planar2' else '3L'} #6")
            cols.append([six[k] for k in (1, 2, 3)])
    ratios = []
    for k in (1, 2, 3):
        per = [a["integral_error"] / b["integral_error"] for a in rows if a["scheme"] == k
               for b in rows if b["scheme"] == 3 and (b["robot"], b["trajectory"])
               == (a["robot"], a["trajectory"]) and b["integral_error"] > 0]
        ratios.append(float(np.median(per)) if per else float("nan"))
    lines = ["Table 11's legible column beside ours (integral error, in·s; ratio to scheme 3 "
             "in brackets)", "",
             "| scheme | " + " | ".join([*heads, "median ratio, all runs"]) + " |",
             "|" + "---|" * (len(heads) + 2)]
    for k in range(3):
        cells = [f"{c[k]:.4g} ({c[k] / c[2]:.2f})" for c in cols]
        lines.append(f"| {k + 1} | " + " | ".join([*cells, f"{ratios[k]:.2f}"]) + " |")
    return "\n".join(lines) + "\n"


def write_file(out: Path, name: str, data) -> Path:
    """``data`` into ``out/name`` (atomically): ``.csv`` rows as CSV, ``.md`` the text, else
    JSON."""
    from fuzzyarm.infra.files import atomic_write, dumps_json

    if name.endswith(".csv"):
        return atomic_write(out / name, _csv(data))
    if name.endswith(".md"):
        return atomic_write(out / name, data)
    return atomic_write(out / name, dumps_json(data, indent=2) + "\n")
