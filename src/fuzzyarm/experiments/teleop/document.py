"""The teleoperation study's files: CSV tables and the Markdown document
(``teleop_study.md``: the claims, then the "works" tables)."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence

from fuzzyarm.experiments.results import Claim


def csv_text(rows: list[dict]) -> str:
    """Rows as CSV (the first row's keys as the header)."""
    buffer = io.StringIO()
    if rows:
        writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    return buffer.getvalue()


def markdown(claims: Sequence[Claim], data: dict) -> str:
    """``teleop_study.md``: every claim's verdict, then the planar, spatial and seeded runs."""
    lines = ["# Teleoperation study (SPEC §6.3–6.5)", "",
             "| claim | reproduced | detail |", "|---|---|---|"]
    lines += [f"| {c.text} | {'yes' if c.reproduced else '**no**'} | {c.measured} |"
              for c in claims]
    for name in ("planar", "spatial"):
        rows = data.get(name) or []
        if rows:
            lines += ["", f"## {name}", "", "| example | arm | method | rate | max error [in] | "
                      "share of move | rms [in] | slowest settling [s] | works |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for r in rows:
                settle = "never" if r["worst_settle"] is None else f"{r['worst_settle']:.2f}"
                lines.append(f"| {r['example']} | {r['arm']} | {r['method']} | {r['rate']:g} | "
                             f"{r['max_error']:.2f} | {r['max_error_share']:.0%} | "
                             f"{r['rms_error']:.2f} | {settle} | {'yes' if r['works'] else 'no'} |")
    seeded = data.get("seeded") or []
    if seeded:
        lines += ["", "## seeded brisk 6-D streams (sm2, FIKM scheme 3, kinematic arm)", "",
                  "| stream | rate | IK steps per cycle | max error [in] | share of move | "
                  "worst rest [in] | works | meets 10 % / 0.05 in |",
                  "|---|---|---|---|---|---|---|---|"]
        lines += [f"| {r['stream']} | {r['rate']:g} | {r['ik_steps']} | {r['max_error']:.2f} | "
                  f"{r['max_error_share']:.1%} | {r['worst_rest_error']:.3f} | "
                  f"{'yes' if r['works'] else 'no'} | {'yes' if r['meets'] else 'no'} |"
                  for r in seeded]
    return "\n".join(lines) + "\n"
