"""``fuzzyarm sweep friction``: friction controllers over a grid of plant parameters."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_sweep_options

COMMAND = ("sweep", "friction")
HELP = "run (or retune) friction controllers over a grid of plant parameters"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--controller", default="pd,pid,fuzzy-e", metavar="C[,C...]",
                        help="controllers (default pd,pid,fuzzy-e)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=LO:HI:N",
                        help="a grid axis, repeatable: NAME=LO:HI:N or NAME=V1,V2,...; names: "
                             "friction_scale, payload, encoder_counts, encoder_bits, "
                             "control_rate, friction_model, sensor, delay_cycles, encoder_noise, "
                             "flex_frequency")
    parser.add_argument("--retune", action="store_true",
                        help="retune every controller at every grid point (the study's tuner)")
    parser.add_argument("--budget", type=int, default=48,
                        help="--retune: evaluations per joint (default 48, the study's)")
    parser.add_argument("--duration", type=float, default=5.0, choices=(5.0, 10.0),
                        help="node-to-node motion [s] (default 5)")
    add_sweep_options(parser, "results/sweep-friction")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.cli._util import executor_from, out_folder
    from fuzzyarm.experiments.sweeps import FrictionSweep, friction_task, parse_param, run_sweep
    from fuzzyarm.friction.tuning import warm_up
    from fuzzyarm.plants.gains import load_tuned
    from fuzzyarm.report.sweep_figures import friction_heatmaps

    spec = FrictionSweep(
        controllers=tuple(c.strip() for c in args.controller.split(",") if c.strip()),
        params=tuple(parse_param(text) for text in args.param), retune=args.retune,
        duration=args.duration, budget=args.budget, tuned=load_tuned())
    out = out_folder(args.out)
    executor = executor_from(args)
    if executor.kind != "serial":
        warm_up()
    result = run_sweep(spec.tasks(), friction_task, spec, executor, out, spec.describe,
                       resume=args.resume, progress=not args.no_progress,
                       desc=f"sweep friction ({executor.kind})")
    rows = result["rows"]
    names = [n for n, _ in spec.params]
    figure = friction_heatmaps(rows, names, out / "steady_state.png")
    print(f"{len(rows)} rows -> {result['table']} ({result['skipped']} already saved); "
          f"figure {figure}")
    for r in rows[:12]:
        point = ", ".join(f"{n}={r.get(n)}" for n in names)
        if r.get("status") == "error":
            print(f"  {r['controller']:<8} {point}: error {r['error']}")
        else:
            print(f"  {r['controller']:<8} {point}: joint-1 steady state {r['ss_deg_j1']:.3g} "
                  f"deg, hunting {r['hunting']}")
    if len(rows) > 12:
        print(f"  ... {len(rows) - 12} more rows")
    return 0
