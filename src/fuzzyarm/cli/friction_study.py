"""``fuzzyarm friction study``: Tables 2–6 against the simulation, with a verdict per claim."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_executor_options, add_no_progress, add_out

COMMAND = ("friction", "study")
HELP = "tune every friction controller, regenerate Tables 2-6 and judge the report's claims"


def register(parser: argparse.ArgumentParser) -> None:
    add_out(parser, "results/friction", replaced=True)
    parser.add_argument("--quick", action="store_true",
                        help="smaller tuning budget and sweep (a smoke run)")
    add_no_progress(parser)
    parser.add_argument("--jobs", type=int, default=None, metavar="N",
                        help="local worker processes (1: none); the same as --executor local "
                             "--workers N")
    parser.add_argument("--hold", type=float, default=15.0, metavar="S",
                        help="end of the evaluation runs [s] (default 15, the report's "
                             "protocol; e.g. 60 to see slow hunting)")
    parser.add_argument("--map", default=None, metavar="PATH",
                        help="friction map to pick the most consistent set from: a folder of "
                             "`fuzzyarm friction study map` or its table (default: the "
                             "committed map)")
    parser.add_argument("--default-only", action="store_true",
                        help="skip the rerun at the map's most consistent set")
    parser.add_argument("--params", default=None, choices=("default", "report"),
                        help="run the study at this parameter set only (default: the default "
                             "set, the most consistent set and the report set, K_j, Figure 9 "
                             "and Table 1 held)")
    add_executor_options(parser)


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import executor_from, results_folder
    from fuzzyarm.experiments.friction.study import run_all
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.executor import executor_of

    if args.jobs is not None:
        if args.jobs < 1:
            raise InputError(f"--jobs {args.jobs}: need at least 1 worker process")
        if args.executor == "dask" or args.workers is not None:
            raise InputError("--jobs is --executor local --workers N: give one or the other")
        executor = executor_of(args.jobs)
    else:
        executor = executor_from(args)
    if args.params is not None:
        with executor, results_folder(args.out) as target:
            return _one_set(args, target, executor)
    with executor, results_folder(args.out) as target:  # fails before the runs, not after
        result = run_all(target, quick=args.quick, progress=not args.no_progress,
                         jobs=executor, hold=args.hold, map_path=args.map,
                         consistent=not args.default_only)
    tables = result.tables
    by_set = result.data["by_set"]
    sets = result.config["sets"]
    print(f"Default set: {_describe(sets['default'])}")
    print("Table 3 - steady-state error [deg], 5-s node-to-node motion "
          "(simulated, report in brackets)")
    print(tables["table3"])
    print()
    print("Table 5 - ratios of averages, 5 s (simulated, report in brackets)")
    print(tables["table5"])
    print()
    print("Tunability (random settings in the common search box; +-10 % parameter changes)")
    print(tables["tuning"])
    print()
    print("Plant fidelity ablation (joint 1, 5 s, controllers as tuned)")
    print(tables["ablation"])
    print()
    print("Why the simulation differs from the report:")
    for line in result.data["discussion"]:
        print(f"  - {line}")
    print()
    m = result.data["map"]
    print(f"Map of unmeasured parameters ({m['points']} points, committed or --map): ordering "
          f"fuzzy < PID < PD at {m['order_5s']} (5 s) / {m['order_10s']} (10 s) points; all "
          f"Table 3-4 averages within x3 at {m['all_within']}; most consistent set: "
          f"{_describe(m['best']['set'])} (score {m['best']['score']:.2f})")
    policy = m.get("policy", {})
    if policy.get("points", 0) > 1:
        print(f"  limits and compensation at the default set ({policy['points']} points): "
              f"ordering at 5 s at {len(policy['order_5s'])}, at 10 s at "
              f"{len(policy['order_10s'])}, all Table 3-4 averages within x3 at "
              f"{len(policy['all_within'])} (best {policy['best_within']}/18)")
    if "most consistent" in by_set:
        print()
        print(f"Table 3 at the most consistent set ({_describe(sets['most consistent'])})")
        print(by_set["most consistent"]["tables"]["table3"])
    print()
    names = list(by_set)
    at = {n: {c.base_id: c for c in result.judged_at(f"{n} set")} for n in names}
    print()
    print(result.data["limit_costs"])
    for name in names:
        ok = sum(c.reproduced for c in at[name].values())
        print(f"Claims at the {name} set: {ok}/{len(at[name])} reproduced")
    print(f"  [{' | '.join(n[:7] for n in names)}] claim: detail at the default set")
    for key, c in at["default"].items():
        marks = " | ".join(("yes" if at[n][key].reproduced else "NO ").ljust(7) for n in names)
        print(f"  [{marks}] {c.statement}: {c.measured}")
    print(f"files in {args.out} (friction_study.md, runs.csv, tuned.json, PNGs; map/, "
          f"consistent/, report/); {result.seconds:.1f} s")
    return 0


def _one_set(args: argparse.Namespace, target, executor) -> int:
    """``--params NAME``: the study at one parameter set (default plant) into ``target``;
    with ``--quick`` and the 15-s hold its committed tuning, else tuned afresh."""
    from fuzzyarm.experiments.friction import map as fmap
    from fuzzyarm.experiments.friction.study import run_set
    from fuzzyarm.friction.params import param_set
    from fuzzyarm.plants.gains import load_tuned

    params = param_set(args.params)
    stored = args.quick and args.hold == 15.0
    result = run_set(target, args.quick, not args.no_progress, executor, args.hold,
                     fmap.plant_of(fmap.DEFAULT_SET), f"the {params.name} set ({params.summary})",
                     tuned=load_tuned(params.tuned) if stored else None, name=params.name,
                     params=params.name,
                     reuse=None if params.name == "default" or stored else load_tuned())
    print(f"Parameter set {params.name}: {params.summary}")
    for key, title in (("table3", "Table 3 - steady-state error [deg], 5 s (report in brackets)"),
                       ("limits", "Errors beside the feasibility limits (5 s)")):
        print(title)
        print(result.tables[key])
        print()
    ok = sum(c.reproduced for c in result.claims)
    print(f"Claims at the {params.name} set: {ok}/{len(result.claims)} reproduced")
    for c in result.claims:
        print(f"  [{'yes' if c.reproduced else 'NO '}] {c.statement}: {c.measured}")
    print(f"files in {args.out} (friction_study.md, runs.csv, tuned.json, summary.json); "
          f"{result.seconds:.1f} s")
    return 0


def _describe(point: dict) -> str:
    from fuzzyarm.experiments.friction.map import describe

    return describe(point)
