"""One-command reproduction: run every study into its own folder, whole or not at all, and
keep going when one fails.

Every study module exposes ``run_all(out_dir, quick=False, progress=True) ->
StudyResult`` (:mod:`fuzzyarm.experiments.results`): its claims, each with a stable id and
what it depends on, and optionally ``sections``: Markdown sections (``## `` headings) added
to ``SUMMARY.md``.

Each study runs inside :func:`fuzzyarm.infra.files.whole_folder` (``DIR/<study>/``) and
leaves a ``result.json`` there: its verdicts (claims keyed by id), documents, figures, time
and the configuration key (the study, ``quick`` and a fingerprint of the installed
package's code and data). A later run with the same key reuses it (``force`` recomputes).
A study that raises is recorded with its error and the others still run.
``DIR/summary.json`` and ``SUMMARY.md`` collect the verdicts;
:mod:`fuzzyarm.report.reproduction` renders ``report.html`` and ``report.md`` from the saved
results alone (``render_only``).
"""

from __future__ import annotations

import hashlib
import importlib
import json
import os
import re
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from fuzzyarm.experiments import performance
from fuzzyarm.experiments.results import StudyResult, claims_from_json
from fuzzyarm.infra.errors import FuzzyarmError, InputError


@dataclass(frozen=True)
class Study:
    """A study of the reproduction: its module, title, the Markdown documents it writes
    (relative to its folder, in reading order) and the commands that regenerate its figures
    and tables alone (``(glob of the file's path, command)``, first match wins, else the
    study's own command; ``{out}`` = the study's folder)."""

    module: str
    title: str
    documents: tuple[str, ...] = ()
    commands: tuple[tuple[str, str], ...] = ()
    #: its results are timings: it runs after the others, alone on the machine
    alone: bool = False
    #: (function, keyword): a timing part measured alone first, ``fn(quick=…)``, and handed
    #: to ``run_all(…, keyword=result)`` when the rest of the study runs beside others
    prelude: tuple[str, str] | None = None
    #: its share of the run time, measured (side by side, the heaviest studies start first)
    weight: float = 1.0


STUDIES: dict[str, Study] = {
    "flc": Study("fuzzyarm.experiments.flc_vectors",
                 "FLC engine: the report's test vectors (SPEC §2.3, §4.3.3)", ("vectors.md",),
                 weight=0.1),
    "fikm": Study(
        "fuzzyarm.experiments.fikm.study",
        "Fuzzy inverse kinematic mapping: Tables 10–13 and the §4.7 / §5.6 / §6 claims",
        ("tables_10_11.md", "tables_12_13.md", "recovery/recovery.md"),
        (("fikm_tables_10_11.png", "fuzzyarm ik study tables-10-11 --out {out}"),
         ("tables_10_11.md", "fuzzyarm ik study tables-10-11 --out {out}"),
         ("tables_12_13.md", "fuzzyarm ik study tables-12-13 --out {out}"),
         ("fikm_planar*", "fuzzyarm ik study tables-10-11 --out {out}"),
         ("fikm_example*", "fuzzyarm ik study tables-10-11 --out {out}"),
         ("fikm_tables_12_13.png", "fuzzyarm ik study tables-12-13 --out {out}"),
         ("fikm_steady_state.png", "fuzzyarm ik study steady-state --out {out}"),
         ("fikm_parity.png", "fuzzyarm ik study parity --out {out}"),
         ("fikm_jdn_ratio.png", "fuzzyarm ik study jdn --out {out}"),
         ("fikm_baselines.png", "fuzzyarm ik study baselines --out {out}"),
         ("fikm_link_compensation.png", "fuzzyarm ik study link-compensation --out {out}"),
         ("fikm_spatial.png", "fuzzyarm ik study spatial --out {out}"),
         ("recovery/*", "fuzzyarm ik study recovery --cached --out {out}/recovery"))),
    "friction": Study(
        "fuzzyarm.experiments.friction.study",
        "Fuzzy friction compensation: Tables 2–6 and the §3 claims", ("friction_study.md",),
        (("map/*", "fuzzyarm friction study map --cached --out {out}/map"),
         ("*", "fuzzyarm friction study --out {out}"))),
    "teleop": Study("fuzzyarm.experiments.teleop.study",
                    "Real-time teleoperation: the §6.3–6.5 observations", ("teleop_study.md",),
                    (("*", "fuzzyarm teleop study --out {out}"),),
                    prelude=("realtime", "realtime_rows"), weight=1.5),
    "performance": Study("fuzzyarm.experiments.performance",
                         "Performance against the tools one already uses", ("performance.md",),
                         alone=True),
}


def fingerprint() -> str:
    """A hash of the installed package's code and data: results from other code are stale."""
    import fuzzyarm

    root = Path(fuzzyarm.__file__).parent
    digest = hashlib.sha256(fuzzyarm.__version__.encode())
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def config_key(name: str, quick: bool, code: str) -> str:
    """The cache key of one study's results."""
    return hashlib.sha256(json.dumps([name, quick, code]).encode()).hexdigest()[:16]


def command(name: str, file: str | None, out: Path, quick: bool) -> str:
    """The command that regenerates one figure or table of a study (or the whole study,
    ``file`` None) alone."""
    cmd = f"fuzzyarm reproduce --only {name} --out {out.parent}"
    if file is not None:
        for pattern, template in STUDIES[name].commands:
            if Path(file).match(pattern) or file == pattern:
                cmd = template.format(out=out)
                break
    if quick and "--cached" not in cmd:
        cmd += " --quick"
    return cmd


def _result(name: str, result: StudyResult, folder: Path, key: str, seconds: float,
            quick: bool, shown: Path) -> dict:
    """A study's saved record (its claims keyed by id); ``shown``: its folder as the user
    named it (for commands)."""
    if not isinstance(result, StudyResult):
        raise InputError(f"study {name!r}: run_all returned {type(result).__name__}, "
                         "not a StudyResult")
    figures = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*.png"))
    return {
        "status": "ok", "key": key, "seconds": round(seconds, 2),
        "claims": {c.id: c.to_json() for c in result.claims},
        "sections": list(result.sections),
        "documents": [{"file": d, "command": command(name, d, shown, quick)}
                      for d in STUDIES[name].documents if (folder / d).exists()],
        "figures": [{"file": f, "command": command(name, f, shown, quick)} for f in figures],
        "command": command(name, None, shown, quick),
    }


def _cached(folder: Path, key: str) -> dict | None:
    from fuzzyarm.infra.files import MANIFEST

    path = folder / "result.json"
    if not (folder / MANIFEST).exists() or not path.exists():
        return None
    try:
        saved = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return saved if saved.get("key") == key and saved.get("status") == "ok" else None


def run_study(name: str, out: Path, quick: bool, progress: bool, code: str,
              force: bool = False, extra: dict | None = None, seconds: float = 0.0) -> dict:
    """One study into ``out/<name>`` (reused when cached); its record, never an exception
    (a failed study's record has ``status: failed`` and its error). ``extra``: keywords
    for its ``run_all`` (a prelude measured beforehand, taking ``seconds``)."""
    from fuzzyarm.infra.files import atomic_write, dumps_json, whole_folder

    folder, key = out / name, config_key(name, quick, code)
    if not force and (saved := _cached(folder, key)) is not None:
        return {**saved, "cached": True}
    start = time.perf_counter() - seconds
    try:
        module = importlib.import_module(STUDIES[name].module)
        with whole_folder(folder) as target:
            result = module.run_all(target, quick=quick, progress=progress, **(extra or {}))
            record = _result(name, result, target, key, time.perf_counter() - start, quick,
                             folder)
            atomic_write(target / "result.json", dumps_json(record, indent=1) + "\n")
    except Exception as exc:  # reported in the document; the other studies still run
        kind = "" if isinstance(exc, FuzzyarmError) else f"{type(exc).__name__}: "
        return {"status": "failed", "key": key, "error": f"{kind}{exc}",
                "traceback": traceback.format_exc(limit=-8),
                "seconds": round(time.perf_counter() - start, 2), "claims": {},
                "command": command(name, None, folder, quick)}
    return {**record, "cached": False}


def reproduce(
    out_dir: str | Path,
    studies: Sequence[str] | None = None,
    quick: bool = False,
    progress: bool = True,
    force: bool = False,
    render_only: bool = False,
) -> dict:
    """Run the named studies (all by default) into ``out_dir/<study>/`` and write
    ``summary.json``, ``SUMMARY.md``, ``report.html`` and ``report.md`` (atomically).

    Returns the summary: per study its status, folder, wall time in seconds, whether it
    was reused, and claim verdicts keyed by claim id. ``render_only`` rebuilds the documents
    from the saved summary without running anything.
    """
    from fuzzyarm.infra.files import atomic_write, dumps_json
    from fuzzyarm.report.reproduction import write_documents

    out = Path(out_dir)
    if render_only:
        path = out / "summary.json"
        if not path.exists():
            raise InputError(f"`render_only`: no saved results in {out} (no summary.json); "
                             "run `fuzzyarm reproduce` first")
        summary = json.loads(path.read_text(encoding="utf-8"))
        write_documents(out, summary)
        return summary
    names = list(STUDIES) if studies is None else list(dict.fromkeys(studies))
    names.sort(key=lambda n: list(STUDIES).index(n) if n in STUDIES else -1)
    unknown = [name for name in names if name not in STUDIES]
    if unknown:
        raise InputError(f"unknown study {unknown[0]!r}; valid: {', '.join(STUDIES)}")
    code, start = fingerprint(), time.perf_counter()
    summary: dict = {"quick": quick, "date": time.strftime("%Y-%m-%d %H:%M %Z"),
                     "machine": performance.machine(), "code": code, "studies": {}}
    side_by_side = (os.cpu_count() or 1) > 1 and len(names) > 1
    run = _side_by_side if side_by_side else _one_by_one
    records = run(names, out, quick, progress, code, force)
    for name in names:
        summary["studies"][name] = {"title": STUDIES[name].title,
                                    "out_dir": str(out / name), **records[name]}
    summary["seconds"] = round(time.perf_counter() - start, 2)
    summary["failed"] = [n for n, s in summary["studies"].items() if s["status"] != "ok"]
    summary["report"] = str(out / "report.html")
    atomic_write(out / "summary.json", dumps_json(summary, indent=2))
    atomic_write(out / "SUMMARY.md", _markdown(summary))
    write_documents(out, summary)
    return summary


def _one_by_one(names, out, quick, progress, code, force) -> dict[str, dict]:
    """Every study in turn, each with its own progress bar (one CPU, or one study)."""
    return {name: run_study(name, out, quick, progress, code, force) for name in names}


def _side_by_side(names, out, quick, progress, code, force) -> dict[str, dict]:
    """The timing parts of the studies alone first (preludes), then the studies side by
    side on one worker process per CPU (each may start workers of its own), then the
    studies whose results are timings, alone. The results are the same as one by one,
    except the timings themselves."""
    from tqdm import tqdm

    from fuzzyarm.infra.executor import executor_of

    records, tasks, last = {}, [], []
    for name in names:
        study = STUDIES[name]
        if not force and (saved := _cached(out / name, config_key(name, quick, code))):
            records[name] = {**saved, "cached": True}
        elif study.alone:
            last.append(name)
        else:
            extra, begin = None, time.perf_counter()
            if study.prelude is not None:
                function, keyword = study.prelude
                try:
                    module = importlib.import_module(study.module)
                    extra = {keyword: getattr(module, function)(quick=quick)}
                except Exception:  # the study runs it again, alone, and reports the error
                    extra = None
            tasks.append((name, study, str(out), quick, code, force, extra,
                          time.perf_counter() - begin))
    tasks.sort(key=lambda task: -task[1].weight)  # stable: registry order among equals
    with tqdm(total=len(tasks) + len(last), desc="reproduce", unit="study",
              disable=not progress) as bar:
        if tasks:
            with executor_of(min(len(tasks), os.cpu_count() or 1)) as pool:
                done = pool.map(_study_task, tasks, done=lambda i, r: (
                    bar.set_postfix_str(f"{tasks[i][0]} done"), bar.update(1)))
            records.update(zip([t[0] for t in tasks], done, strict=True))
        for name in last:
            records[name] = run_study(name, out, quick, False, code, force)
            bar.update(1)
    return records


def _study_task(name, study, out, quick, code, force, extra, seconds) -> dict:
    """A study on a worker process (no progress bars side by side); the worker learns the
    parent's study of that name (a registry entry added at run time, too)."""
    STUDIES.setdefault(name, study)
    return run_study(name, Path(out), quick, False, code, force, extra, seconds)


def _markdown(summary: dict) -> str:
    lines = ["# fuzzyarm reproduction summary", ""]
    if summary["quick"]:
        lines += ["(quick configuration)", ""]
    for name, study in summary["studies"].items():
        lines += [f"## {name} ({study['seconds']} s, files in `{study['out_dir']}`)", ""]
        if study["status"] != "ok":
            lines += [f"**failed**: {study['error']}", ""]
            continue
        claims = claims_from_json(study["claims"])
        if claims:
            lines += ["| claim | reproduced | detail |", "|---|---|---|"]
            for c in claims:
                lines.append(f"| {c.text} | {'yes' if c.reproduced else '**no**'} | "
                             f"{c.measured} |")
            lines.append("")
        for section in study.get("sections", []):  # one heading level below the study's
            lines += [re.sub(r"^(#+) ", r"#\1 ", section, flags=re.MULTILINE), ""]
    return "\n".join(lines)
