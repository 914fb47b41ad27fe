"""``fuzzyarm ik study NAME``: re-run one of the report's FIKM studies (SPEC §5.6, §4.7), or
recover the FIKM's lost parameters from the report's legible results (``recovery``)."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_cached, add_executor_options, add_no_progress, add_params

COMMAND = ("ik", "study")
HELP = ("run a FIKM study (Tables 10-13, steady state, JDN, baselines, 7-DOF, oscillation "
        "threshold, p12) and judge claims, or recover the lost FIKM parameters")

NAMES = ("tables-10-11", "tables-12-13", "steady-state", "parity", "jdn", "baselines",
         "link-compensation", "spatial", "threshold", "p12", "all", "recovery", "profile")
"""Mirror of ``fuzzyarm.experiments.fikm.study.STUDY_NAMES`` + "recovery" + "profile" (kept
here for a fast --help)."""


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=NAMES, metavar="NAME",
                        help=f"study to run: {', '.join(NAMES)}")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="output folder for CSV/JSON/PNG, replaced by this run's results "
                             "when it completes (default: results/fikm; recovery: "
                             "results/fikm-recovery, kept for --resume)")
    parser.add_argument("--quick", action="store_true",
                        help="smaller benchmark subset (#1, #3, #7, #8) and fewer random "
                             "paths; recovery: also a 31-evaluation search")
    add_params(parser, "for every FIKM run")
    parser.add_argument("--budget", type=int, default=None, metavar="N",
                        help="recovery: evaluations (default 256; --quick 31)")
    parser.add_argument("--sobol", type=int, default=None, metavar="N",
                        help="recovery: quasi-random evaluations first (default 128; --quick 16)")
    parser.add_argument("--seed", type=int, default=1995, help="recovery: Sobol seed")
    add_cached(parser, "search", "recovery: ")
    parser.add_argument("--resume", action="store_true",
                        help="recovery: continue from the evaluations saved in --out")
    parser.add_argument("--robot", choices=("sm2", "planar3"), default=None,
                        help="profile: the 7-DOF arm (default sm2) or the 3-link model")
    parser.add_argument("--json", action="store_true",
                        help='profile: print only {"interpreted": {"flc", '
                             '"jacobian_weighting", "other"}, "compiled": {...}} (shares)')
    add_executor_options(parser)
    add_no_progress(parser)


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import print_claims, results_folder
    from fuzzyarm.infra.errors import InputError

    if args.name == "profile":
        return _profile(args)
    for option in ("robot", "json"):
        if getattr(args, option) not in (None, False):
            raise InputError(f"--{option} applies to the profile study only")
    if args.name == "recovery":
        return _recovery(args)
    for option in ("budget", "sobol", "cached", "resume"):
        if getattr(args, option) not in (None, False):
            raise InputError(f"--{option} applies to the recovery study only")
    from fuzzyarm.experiments.fikm import study
    from fuzzyarm.ik.params import load_params

    out = args.out or "results/fikm"
    params = None if args.params is None else load_params(args.params)
    with results_folder(out) as target:  # fails before the runs, not after them
        result = study.run(args.name, target, quick=args.quick,
                           progress=not args.no_progress, params=params)
    print_claims(result.claims)
    print(f"{len(result.files)} files written to {out}")
    return 0


def _recovery(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import executor_from, out_folder
    from fuzzyarm.experiments.fikm import recovery as rec
    from fuzzyarm.infra.errors import InputError

    if args.params is not None:
        raise InputError("--params: the recovery searches the parameters itself")
    out = out_folder(args.out or "results/fikm-recovery")
    if args.cached:
        if args.quick or args.budget or args.sobol or args.resume:
            raise InputError("--cached reports the committed search: no --quick, --budget, "
                             "--sobol or --resume")
        result = rec.write_report(rec.load_rows(), out)
    else:
        quick = args.quick
        full = rec.RecoverySpec()
        spec = rec.RecoverySpec(budget=args.budget or (31 if quick else full.budget),
                                sobol=args.sobol or (16 if quick else full.sobol),
                                seed=args.seed, quick=quick)
        result = rec.run_recovery(out, executor_from(args), spec, resume=args.resume,
                                  progress=not args.no_progress)
    print(result["markdown"])
    print(f"files: {', '.join(result['files'])}")
    return 0


def _profile(args: argparse.Namespace) -> int:
    """The share of the FIKM cycle in the FLC, the Jacobian + weighting and the rest (§6.3)."""
    from fuzzyarm.experiments.fikm import profile as prof
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json

    for option in ("budget", "sobol", "cached", "resume", "params", "out", "quick"):
        if getattr(args, option) not in (None, False):
            raise InputError(f"--{option} does not apply to the profile study")
    robot = args.robot or "sm2"
    result = prof.profile(robot)
    if args.json:
        print(dumps_json(prof.shares_json(result)))
        return 0
    print(prof.table(result, robot))
    return 0
