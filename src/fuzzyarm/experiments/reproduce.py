"""One-command reproduction: run each study's ``run_all`` and collect the verdicts.

Every study module exposes ``run_all(out_dir, quick=False, progress=True) -> dict`` returning
at least ``{"claims": [{"claim": str, "reproduced": bool, "detail": str}, ...]}`` and
optionally ``"sections"``: Markdown sections (``## `` headings) added to the summary.
"""

from __future__ import annotations

import importlib
import re
import time
from collections.abc import Sequence
from pathlib import Path

from fuzzyarm.errors import InputError

#: study name -> module implementing ``run_all``
STUDIES: dict[str, str] = {
    "flc": "fuzzyarm.experiments.flc_vectors",
    "fikm": "fuzzyarm.experiments.fikm_study",
    "friction": "fuzzyarm.experiments.friction_study",
    "teleop": "fuzzyarm.experiments.teleop_study",
}


def reproduce(
    out_dir: str | Path,
    studies: Sequence[str] | None = None,
    quick: bool = False,
    progress: bool = True,
) -> dict:
    """Run the named studies (all by default) into ``out_dir/<study>/``.

    Writes ``out_dir/summary.json`` and ``out_dir/SUMMARY.md`` (atomically) and returns the
    summary: per study its output folder, wall time in seconds and claim verdicts.
    """
    from fuzzyarm.files import atomic_write, dumps_json

    names = list(STUDIES) if studies is None else list(studies)
    unknown = [name for name in names if name not in STUDIES]
    if unknown:
        raise InputError(f"unknown study {unknown[0]!r}; valid: {', '.join(STUDIES)}")
    out = Path(out_dir)
    summary: dict = {"quick": quick, "studies": {}}
    for name in names:
        module = importlib.import_module(STUDIES[name])
        start = time.perf_counter()
        result = module.run_all(out / name, quick=quick, progress=progress)
        summary["studies"][name] = {
            "out_dir": str(out / name),
            "seconds": round(time.perf_counter() - start, 2),
            "claims": list(result["claims"]),
            "sections": list(result.get("sections", [])),
        }
    summary["report"] = str(out / "SUMMARY.md")
    atomic_write(out / "summary.json", dumps_json(summary, indent=2))
    atomic_write(out / "SUMMARY.md", _markdown(summary))
    return summary


def _markdown(summary: dict) -> str:
    lines = ["# fuzzyarm reproduction summary", ""]
    if summary["quick"]:
        lines += ["(quick configuration)", ""]
    for name, study in summary["studies"].items():
        lines += [f"## {name} ({study['seconds']} s, files in `{study['out_dir']}`)", ""]
        lines += ["| claim | reproduced | detail |", "|---|---|---|"]
        for verdict in study["claims"]:
            mark = "yes" if verdict["reproduced"] else "**no**"
            lines.append(f"| {verdict['claim']} | {mark} | {verdict['detail']} |")
        lines.append("")
        for section in study.get("sections", []):  # one heading level below the study's
            lines += [re.sub(r"^(#+) ", r"#\1 ", section, flags=re.MULTILINE), ""]
    return "\n".join(lines)
