"""``fuzzyarm friction export``: one joint's whole tuned control law as standalone C99."""

from __future__ import annotations

import argparse

from fuzzyarm.cli.friction_run import CONTROLLERS

COMMAND = ("friction", "export")
HELP = "export a tuned joint controller (PD/PID + FLC + feed-forward) as standalone C99"


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--controller", required=True, choices=CONTROLLERS,
                        help="controller (gains from the committed tuning, tuned.json)")
    parser.add_argument("--joint", type=int, default=1, choices=(1, 2, 3),
                        help="joint whose tuned gains are exported (default 1)")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder for NAME.h, NAME.c, NAME_flc.h/.c (fuzzy laws), NAME_main.c")
    parser.add_argument("--name", default=None, metavar="NAME",
                        help="C prefix and file stem (default: e.g. fuzzy_e_j1)")
    parser.add_argument("--tuned", default=None, metavar="FILE",
                        help="tuning file (default: the committed one)")
    parser.add_argument("--verify", type=int, default=0, metavar="N",
                        help="compile with cc and compare with the numba law on N random cycles "
                             "(exit 1 if any torque differs)")
    parser.add_argument("--experiment", action="store_true",
                        help="run the standard experiment (both directions, joint plant) on the "
                             "compiled C law and on the numba law and compare (exit 1 if they "
                             "differ)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.deploy.law import compare_experiment, compare_steps, export_law, load_law
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json
    from fuzzyarm.plants.gains import load_tuned

    if args.verify < 0:
        raise InputError(f"--verify needs a number of cycles >= 0, got {args.verify}")
    tuned = load_tuned(args.tuned) if args.tuned else None
    export = export_law(args.controller, args.joint, name=args.name, tuned=tuned)
    paths = export.write(args.out)
    info = export.summary(paths)
    ok = True
    if args.verify or args.experiment:
        law = load_law(export)
        if args.verify:
            info["verification"] = compare_steps(law, args.verify)
            ok &= info["verification"]["max_abs_difference"] <= export.max_error_bound
        if args.experiment:
            info["experiment"] = compare_experiment(law)
            ok &= all(r["max_abs_error_difference"] <= 0.0 for r in info["experiment"]["runs"])
    if args.json:
        print(dumps_json(info))
    else:
        _print_text(export, paths, info)
    return 0 if ok else 1


def _print_text(export, paths, info: dict) -> None:
    gains = ", ".join(f"{k} {v:.6g}" for k, v in sorted(export.config.gains.items()))
    print(f"controller   {export.controller}, joint {export.joint} -> {export.name} "
          f"(gains: {gains})")
    for path in paths:
        print(f"wrote        {path}")
    print(f"bound        tau: {export.max_error_bound:g} N·m (same operations as the numba law)")
    if "verification" in info:
        v = info["verification"]
        print(f"verified     {v['cycles']} cycles: max |C - numba| = "
              f"{v['max_abs_difference']:.3g} N·m (torques up to {v['max_abs_torque']:.3g})")
    for run in info.get("experiment", {}).get("runs", []):
        ss = run["steady_state_error_deg"]
        print(f"experiment   {run['direction']}: max |Δe| = {run['max_abs_error_difference']:.3g}"
              f" rad, max |Δτ| = {run['max_abs_torque_difference']:.3g} N·m; steady-state "
              f"error {ss[0]:.4g}° (numba) / {ss[1]:.4g}° (C)")
