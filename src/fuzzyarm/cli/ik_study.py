"""``fuzzyarm ik study NAME``: re-run one of the report's FIKM studies (SPEC §5.6, §4.7)."""

from __future__ import annotations

import argparse

COMMAND = ("ik", "study")
HELP = "run a FIKM study (Tables 10-13, steady state, JDN, baselines, 7-DOF) and judge claims"

NAMES = ("tables-10-11", "tables-12-13", "steady-state", "parity", "jdn", "baselines",
         "link-compensation", "spatial", "all")
"""Mirror of ``fuzzyarm.experiments.fikm_study.STUDY_NAMES`` (kept here for a fast --help)."""


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=NAMES, metavar="NAME",
                        help=f"study to run: {', '.join(NAMES)}")
    parser.add_argument("--out", default="results/fikm", metavar="DIR",
                        help="output folder for CSV/JSON/PNG (default: results/fikm)")
    parser.add_argument("--quick", action="store_true",
                        help="smaller benchmark subset (#1, #3, #7, #8) and fewer random paths")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from fuzzyarm.errors import InputError
    from fuzzyarm.experiments import fikm_study

    try:  # fail before the runs, not after them
        Path(args.out).mkdir(parents=True, exist_ok=True)
        result = fikm_study.run(args.name, args.out, quick=args.quick,
                                progress=not args.no_progress)
    except OSError as exc:
        raise InputError(f"--out {args.out}: cannot write {exc.filename or ''} "
                         f"({exc.strerror})") from None
    for verdict in result["claims"]:
        mark = "yes" if verdict["reproduced"] else "NO "
        print(f"[{mark}] {verdict['claim']}\n       {verdict['detail']}")
    print(f"{len(result['files'])} files written to {args.out}")
    return 0
