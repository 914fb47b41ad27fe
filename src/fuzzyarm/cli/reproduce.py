"""``fuzzyarm reproduce``: run every study of the report with one command, into one report."""

from __future__ import annotations

import argparse
import sys

COMMAND = ("reproduce",)
HELP = ("reproduce the report's studies (FLC vectors, FIKM, friction, teleop, performance) "
        "into one folder and one report (report.html)")


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="results",
                        help="output folder (default: results); each study's subfolder is "
                             "replaced by its new results when the study completes")
    parser.add_argument(
        "--quick", action="store_true", help="shorter configurations (for a smoke run)"
    )
    parser.add_argument(
        "--only",
        default=None,
        help="comma-separated subset of studies: flc, fikm, friction, teleop, performance "
             "(default: all)",
    )
    parser.add_argument("--force", action="store_true",
                        help="recompute studies whose saved results match this configuration")
    parser.add_argument("--render-only", action="store_true",
                        help="rebuild report.html/report.md from the saved results, "
                             "computing nothing")
    parser.add_argument("--no-progress", action="store_true", help="hide progress bars")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.experiments.reproduce import STUDIES, reproduce
    from fuzzyarm.infra.errors import InputError

    only = None
    if args.only:
        only = [name.strip() for name in args.only.split(",") if name.strip()]
    if args.render_only and (args.only or args.quick or args.force):
        raise InputError("--render-only rebuilds the documents only: no --only, --quick or "
                         "--force")
    unknown = [name for name in only or () if name not in STUDIES]
    if unknown:
        raise InputError(f"unknown study {unknown[0]!r}; valid: {', '.join(STUDIES)}")
    if not args.render_only:
        from fuzzyarm.cli._util import out_folder

        out_folder(args.out)  # a folder we can write, before any study runs
    summary = reproduce(args.out, studies=only, quick=args.quick, progress=not args.no_progress,
                        force=args.force, render_only=args.render_only)
    width = max(len(name) for name in STUDIES)
    for name, study in summary["studies"].items():
        if study["status"] != "ok":
            print(f"{name:<{width}}  FAILED: {study['error']}")
            continue
        verdicts = list(study["claims"].values())  # keyed by claim id
        ok = sum(1 for v in verdicts if v["reproduced"])
        reused = " (reused)" if study.get("cached") else ""
        what = f"{ok}/{len(verdicts)} claims reproduced" if verdicts else "measured"
        print(f"{name:<{width}}  {what}{reused}   -> {study['out_dir']}")
        for verdict in verdicts:
            mark = "yes" if verdict["reproduced"] else "NO "
            print(f"  [{mark}] {verdict['claim']}: {verdict['detail']}")
    print(f"report: {summary['report']} (and report.md, SUMMARY.md, summary.json)")
    if summary.get("failed"):
        print(f"fuzzyarm reproduce: failed: {', '.join(summary['failed'])}", file=sys.stderr)
        return 1
    return 0
