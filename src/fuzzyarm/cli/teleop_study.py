"""``fuzzyarm teleop study``: the report's teleoperation observations (§6.3-6.5) with verdicts."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_no_progress, add_out, add_params

COMMAND = ("teleop", "study")
HELP = "re-run the report's teleoperation observations (3-link 30 Hz, 7-DOF 15 Hz, ...)"


def register(parser: argparse.ArgumentParser) -> None:
    add_out(parser, "results/teleop", replaced=True)
    parser.add_argument("--quick", action="store_true", help="fewer runs (a smoke run)")
    add_params(parser, "for every FIKM session")
    add_no_progress(parser)


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import print_claims, results_folder
    from fuzzyarm.experiments.teleop.study import run_all
    from fuzzyarm.ik.params import load_params

    params = None if args.params is None else load_params(args.params)
    with results_folder(args.out) as target:  # fails before the runs, not after them
        result = run_all(target, quick=args.quick, progress=not args.no_progress,
                         params=params)
    print_claims(result.claims)
    print(f"{len(result.files)} files written to {args.out} ({result.seconds:.0f} s)")
    return 0
