"""``fuzzyarm reproduce``: run every study of the report with one command."""

from __future__ import annotations

import argparse

COMMAND = ("reproduce",)
HELP = "reproduce the report's studies (FLC vectors, FIKM, friction, teleop) into one folder"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="results", help="output folder (default: results)")
    parser.add_argument(
        "--quick", action="store_true", help="shorter configurations (for a smoke run)"
    )
    parser.add_argument(
        "--only",
        default=None,
        help="comma-separated subset of studies: flc, fikm, friction, teleop (default: all)",
    )
    parser.add_argument("--no-progress", action="store_true", help="hide progress bars")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.experiments.reproduce import STUDIES, reproduce

    only = None
    if args.only:
        only = [name.strip() for name in args.only.split(",") if name.strip()]
    summary = reproduce(args.out, studies=only, quick=args.quick, progress=not args.no_progress)
    width = max(len(name) for name in STUDIES)
    for name, study in summary["studies"].items():
        verdicts = study["claims"]
        ok = sum(1 for v in verdicts if v["reproduced"])
        print(f"{name:<{width}}  {ok}/{len(verdicts)} claims reproduced   -> {study['out_dir']}")
        for verdict in verdicts:
            mark = "yes" if verdict["reproduced"] else "NO "
            print(f"  [{mark}] {verdict['claim']}: {verdict['detail']}")
    print(f"summary: {summary['report']}")
    return 0
