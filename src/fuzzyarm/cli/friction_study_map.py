"""``fuzzyarm friction study map``: where the report's friction results hold."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_cached, add_sweep_options

COMMAND = ("friction", "study", "map")
HELP = ("retune PD, PID and fuzzy error-only over encoder resolution, servo rate, sensor "
        "location and friction model, and over the ripple and rest-stiffness limits and the "
        "compensation form; map where the report's results hold")


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", action="append", default=[], metavar="NAME=V1,V2,...",
                        help="replace one axis of the grid, repeatable: encoder_bits, "
                             "control_rate, sensor, friction_model (the plant block, at "
                             "today's limits: 2^10..2^18 counts/rev, 40..1000 Hz, motor/link, "
                             "lugre/stick-slip) or ripple_limit (1,3,none), stiffness_limit "
                             "(0.1,0.3,1,3,10,none: factors of today's limit), compensation "
                             "(band,reference) (the block at the default plant set)")
    parser.add_argument("--budget", type=int, default=48,
                        help="tuning evaluations per controller and joint (default 48, the "
                             "study's)")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke run: a 2x2x2x2 plant grid (2^12, 2^18; 40, 500 Hz) and "
                             "ripple/stiffness limit 1,none at budget 12")
    parser.add_argument("--block", default="both", choices=("both", "plant", "limits"),
                        help="compute the plant grid (at today's limits), the limits and "
                             "compensation block (at the default plant set) or both (default)")
    add_cached(parser, "map")
    add_sweep_options(parser, "results/friction-map")


def run(args: argparse.Namespace) -> int:
    import math

    from fuzzyarm.cli._util import executor_from, out_folder
    from fuzzyarm.experiments.friction import map as fmap
    from fuzzyarm.experiments.sweeps import parse_param
    from fuzzyarm.infra.errors import InputError

    plant, policy = (dict(block) for block in fmap.BLOCKS)
    if args.quick:
        plant.update(encoder_bits=(12.0, 18.0), control_rate=(40.0, 500.0))
        policy.update(ripple_limit=(1.0, math.inf), stiffness_limit=(1.0, math.inf))
    for text in args.param:
        name, values = parse_param(text)
        if name not in plant:
            raise InputError(f"--param {name}: the map's axes are {', '.join(plant)}")
        (policy if name in dict(fmap.POLICY) else plant)[name] = values
    budget = 12 if args.quick and args.budget == 48 else args.budget
    out = out_folder(args.out)
    blocks = {"both": (tuple(plant.items()), tuple(policy.items())),
              "plant": (tuple(plant.items()),), "limits": (tuple(policy.items()),)}[args.block]
    if args.cached:
        if args.param or args.quick:
            raise InputError("--cached reports the committed map: no --param or --quick")
        summary = fmap.write_report(fmap.load_map(), out)
    else:
        for block in blocks:
            fmap.map_sweep(block, budget)  # check the arguments before starting workers
        summary = fmap.run_map(out, executor_from(args), budget=budget, resume=args.resume,
                               progress=not args.no_progress, blocks=blocks)
    print(summary["markdown"])
    print(f"files: {', '.join(summary['files'])}")
    return 0
