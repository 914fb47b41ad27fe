"""``fuzzyarm ik bench``: every IK solver as a position IK solver, on TRAC-IK's protocol."""

from __future__ import annotations

import argparse

COMMAND = ("ik", "bench")
HELP = ("solve seeded random reachable poses (random joints → FK → IK) with each method and "
        "print solve rate and time per solve")


def register(parser: argparse.ArgumentParser) -> None:
    from fuzzyarm.cli.ik_simulate import add_robot_options
    from fuzzyarm.ik.bench import BenchSpec

    add_robot_options(parser, None)
    parser.add_argument("--poses", type=int, default=100, metavar="N",
                        help="random target poses (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="target seed (default 0)")
    parser.add_argument("--method", default=",".join(BenchSpec.methods), metavar="M[,M...]",
                        help="methods, comma-separated; a +rr suffix adds random restarts, "
                             "options follow a colon, separated by ';' "
                             "(e.g. 'dls+rr:damping=0.001'); peers where installed: ikpy; "
                             "default: " + ",".join(BenchSpec.methods))
    parser.add_argument("--tol", type=float, default=1e-5,
                        help="success: position error ≤ TOL (robot unit) and rotation angle "
                             "≤ TOL rad (default 1e-5)")
    parser.add_argument("--time-limit", type=float, default=5.0, metavar="MS",
                        help="time limit per solve [ms], on the --clock (default 5)")
    parser.add_argument("--iterations", type=int, default=500, metavar="K",
                        help="iteration budget of the iteration view (default 500)")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="time view clock: wall time (the protocol's, default) or this "
                             "thread's CPU time (leaves out time given to other processes)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def _row(name: str, home: dict, rand: dict) -> str:
    def ms(v):
        return "   -  " if v is None else f"{v:6.3f}"

    its = home["median_iterations"]
    return (f"  {name:<16} {100 * home['solve_rate']:6.2f} % {ms(home['median_ms'])} "
            f"{ms(home['p99_ms'])} {ms(home['mean_ms'])} | {100 * rand['solve_rate']:6.2f} % "
            f"{ms(rand['mean_ms'])} | {100 * home['solve_rate_iterations']:6.2f} % "
            f"{'  - ' if its is None else f'{its:4.0f}'}")


def run(args: argparse.Namespace) -> int:
    import sys

    from fuzzyarm.cli.ik_simulate import _robot
    from fuzzyarm.ik.bench import BenchSpec, run_bench
    from fuzzyarm.infra.files import dumps_json

    robot = _robot(args.robot, args.tip)
    methods = tuple(m.strip() for m in args.method.split(",") if m.strip())
    spec = BenchSpec(poses=args.poses, seed=args.seed, methods=methods, tol=args.tol,
                     time_limit=args.time_limit * 1e-3, iterations=args.iterations,
                     clock=args.clock)
    bar = None
    if not args.no_progress and not args.json and sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=2 * len(methods) * max(args.poses, 0), desc="ik bench", leave=False)
    try:
        doc = run_bench(robot, spec, None if bar is None else bar.update)
    finally:
        if bar is not None:
            bar.close()
    if args.json:
        print(dumps_json(doc))
        return 0
    print(f"{robot.name}: {spec.poses} random poses (seed {spec.seed}), success = position ≤ "
          f"{spec.tol:g} {robot.unit} and rotation ≤ {spec.tol:g} rad within "
          f"{args.time_limit:g} ms {spec.clock} time (iteration view: within "
          f"{spec.iterations} iterations)")
    print(f"  {'method':<16} {'from home: rate':>15} {'median':>6} {'p99':>6} {'mean ms':>7} | "
          f"{'random start':>15} | {'iteration view':>13}")
    for name in methods:
        print(_row(name, doc["methods"][name], doc["random_start"][name]))
    if doc.get("best"):
        ratios = ", ".join(f"{m} {r:.3g}×" for m, r in doc["time_ratios"].items()
                           if m != doc["best"])
        print(f"  mean time over {doc['best']}'s (same run): {ratios}")
    trac = doc.get("trac_ik")
    if trac:
        print(f"  TRAC-IK (published, other hardware): {100 * trac['solve_rate']:.2f} % at "
              f"{trac['mean_ms']:.2f} ms mean")
    return 0
