"""``fuzzyarm friction study map``: where the report's friction results hold."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_cached, add_sweep_options

COMMAND = ("friction", "study", "map")
HELP = ("retune PD, PID and fuzzy error-only over encoder resolution, servo rate, sensor "
        "location and friction model; map where the report's results hold")


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", action="append", default=[], metavar="NAME=V1,V2,...",
                        help="replace one axis of the grid, repeatable: encoder_bits, "
                             "control_rate, sensor, friction_model (default grid: 2^10..2^18 "
                             "counts/rev, 40..1000 Hz, motor/link, lugre/stick-slip)")
    parser.add_argument("--budget", type=int, default=48,
                        help="tuning evaluations per controller and joint (default 48, the "
                             "study's)")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke run: a 2x2x2x2 grid (2^12, 2^18; 40, 500 Hz) at budget 12")
    add_cached(parser, "map")
    add_sweep_options(parser, "results/friction-map")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import executor_from, out_folder
    from fuzzyarm.experiments.friction import map as fmap
    from fuzzyarm.experiments.sweeps import parse_param
    from fuzzyarm.infra.errors import InputError

    grid = dict(fmap.GRID)
    if args.quick:
        grid.update(encoder_bits=(12.0, 18.0), control_rate=(40.0, 500.0))
    for text in args.param:
        name, values = parse_param(text)
        if name not in grid:
            raise InputError(f"--param {name}: the map's axes are {', '.join(grid)}")
        grid[name] = values
    budget = 12 if args.quick and args.budget == 48 else args.budget
    out = out_folder(args.out)
    axes = tuple(grid.items())
    if args.cached:
        if args.param or args.quick:
            raise InputError("--cached reports the committed map: no --param or --quick")
        summary = fmap.write_report(fmap.load_map(), out)
    else:
        fmap.map_sweep(axes, budget)  # check the arguments before starting workers
        summary = fmap.run_map(out, executor_from(args), axes, budget, resume=args.resume,
                               progress=not args.no_progress)
    print(summary["markdown"])
    print(f"files: {', '.join(summary['files'])}")
    return 0
