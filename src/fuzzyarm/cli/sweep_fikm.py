"""``fuzzyarm sweep fikm``: IK methods on many random trajectories, on any executor."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_params, add_sweep_options

COMMAND = ("sweep", "fikm")
HELP = "run IK methods on N seeded random trajectories (serial, local processes or Dask)"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="planar3",
                        choices=("planar2", "planar3", "sm2-planar3", "sm2", "panda",
                                 "iiwa14", "gen3"),
                        help="robot preset (default planar3)")
    parser.add_argument("--trajectories", type=int, default=100, metavar="N",
                        help="random feasible trajectories (default 100; a third 3-point)")
    parser.add_argument("--method", default="fikm", metavar="M[,M...]",
                        help="IK methods, comma-separated (fikm, dls, pinv, sdls, ...; "
                             "default fikm)")
    parser.add_argument("--scheme", default="3", metavar="S[,S...]",
                        help="FIKM schemes for --method fikm (default 3)")
    parser.add_argument("--rate", type=float, default=40.0, help="controller rate [Hz]")
    parser.add_argument("--t-set", type=float, default=5.0, help="time to the target [s]")
    parser.add_argument("--t-end", type=float, default=7.0, help="end of each run [s]")
    parser.add_argument("--seed", type=int, default=0, help="trajectory seed (default 0)")
    add_params(parser, "of the fikm methods")
    add_sweep_options(parser, "results/sweep-fikm")


def methods(args) -> tuple[str, ...]:
    from fuzzyarm.infra.errors import InputError

    names = [m.strip() for m in args.method.split(",") if m.strip()]
    schemes = [s.strip() for s in args.scheme.split(",") if s.strip()]
    if not names:
        raise InputError("--method: name at least one IK method")
    out = []
    for name in names:
        out += [f"fikm:{s}" for s in schemes] if name == "fikm" else [name]
    return tuple(out)


def run(args: argparse.Namespace) -> int:
    from collections import Counter

    from fuzzyarm.cli._util import executor_from, out_folder
    from fuzzyarm.experiments.sweeps import FikmSweep, fikm_task, run_sweep, warm_up_fikm
    from fuzzyarm.ik.params import load_params
    from fuzzyarm.report.sweep_figures import fikm_distributions

    fikm_params = {} if args.params is None else load_params(args.params)
    spec = FikmSweep(robot=args.robot, trajectories=args.trajectories, methods=methods(args),
                     rate=args.rate, t_set=args.t_set, t_end=args.t_end, seed=args.seed,
                     fikm_params=tuple(sorted(fikm_params.items())))
    out = out_folder(args.out)
    executor = executor_from(args)
    if executor.kind != "serial":
        warm_up_fikm(spec)
    result = run_sweep(spec.tasks(), fikm_task, spec, executor, out, spec.describe,
                       resume=args.resume, progress=not args.no_progress,
                       desc=f"sweep fikm ({executor.kind})")
    rows = result["rows"]
    from fuzzyarm.kinematics import preset

    unit = preset(spec.robot).unit
    figure = fikm_distributions(rows, out / "errors.png",
                                f"{spec.robot}: {spec.trajectories} random trajectories at "
                                f"{spec.rate:g} Hz")
    print(f"{len(rows)} rows -> {result['table']} ({result['skipped']} already saved); "
          f"figure {figure}")
    for method in spec.methods:
        mine = [r for r in rows if r["method"] == method]
        status = Counter(r["status"] for r in mine)
        done = [r["max_error"] for r in mine if r["status"] != "error"]
        median = sorted(done)[len(done) // 2] if done else float("nan")
        print(f"  {method:<10} {dict(status)}; median max error {median:.3g} {unit}")
    for r in result["errors"][:5]:
        print(f"  error in {r['task']}: {r['error']}")
    return 0
