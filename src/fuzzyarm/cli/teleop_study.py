"""``fuzzyarm teleop study``: the report's teleoperation observations (§6.3-6.5) with verdicts."""

from __future__ import annotations

import argparse

COMMAND = ("teleop", "study")
HELP = "re-run the report's teleoperation observations (3-link 30 Hz, 7-DOF 15 Hz, ...)"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="results/teleop", metavar="DIR",
                        help="output folder, replaced by this run's results when it completes "
                             "(default: results/teleop)")
    parser.add_argument("--quick", action="store_true", help="fewer runs (a smoke run)")
    parser.add_argument("--params", default=None, metavar="NAME|FILE",
                        help="FIKM parameter set for every FIKM session (spec, report-fit, or "
                             "a file; default: the SPEC reconstruction)")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import print_claims
    from fuzzyarm.experiments.teleop.study import run_all
    from fuzzyarm.ik.params import load_params
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import whole_folder

    params = None if args.params is None else load_params(args.params)
    try:  # fail before the runs, not after them
        with whole_folder(args.out) as target:  # the folder holds this run's results only
            result = run_all(target, quick=args.quick, progress=not args.no_progress,
                             params=params)
    except OSError as exc:
        raise InputError(f"--out {args.out}: cannot write {exc.filename or ''} "
                         f"({exc.strerror})") from None
    print_claims(result.claims)
    print(f"{len(result.files)} files written to {args.out} ({result.seconds:.0f} s)")
    return 0
