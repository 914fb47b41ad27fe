"""``fuzzyarm friction run``: one controller on the standard N1→N2→N1 experiment."""

from __future__ import annotations

import argparse

COMMAND = ("friction", "run")
HELP = "run one tuned friction controller on the standard node-to-node experiment"
CONTROLLERS = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-tune",
               "fuzzy-pid")


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--controller", required=True, choices=CONTROLLERS,
                        help="controller (gains from the committed tuning, tuned.json)")
    parser.add_argument("--duration", type=float, default=5.0, choices=(5.0, 10.0),
                        help="motion time in seconds: 5 (standard) or 10 (default: 5)")
    parser.add_argument("--plant", default="joint", choices=("joint", "mujoco"),
                        help="single-joint plants (fast) or the MuJoCo SM² arm")
    parser.add_argument("--friction-scale", type=float, default=1.0,
                        help="multiply every friction level (controllers stay as tuned)")
    parser.add_argument("--payload", type=float, default=None,
                        help="payload at the tip in kg (default: the nominal 2 kg)")
    parser.add_argument("--friction-model", default=None, metavar="MODEL",
                        help="joint plant friction: lugre (default), stick-slip (exact), "
                             "stribeck, karnopp, coulomb")
    parser.add_argument("--sensor", default="motor", choices=("motor", "link"),
                        help="joint plant: encoder on the drive (motor, default) or after the "
                             "compliance (link)")
    parser.add_argument("--hold", type=float, default=15.0, metavar="S",
                        help="end of each run [s] (default 15, the report's protocol; e.g. 60 "
                             "to see slow hunting; the steady-state error stays read at 15 s)")
    parser.add_argument("--flexible", action="store_true",
                        help="MuJoCo arm: lumped spring-damper flexibility in links 2 and 3")
    parser.add_argument("--driven", type=int, default=3, choices=(3, 7),
                        help="MuJoCo arm: drive joints 1-3 (others held) or all 7")
    parser.add_argument("--params", default="default",
                        choices=("default", "report", "report-no-ripple"),
                        help="parameter set whose committed tuning is used: default (equal "
                             "rules, every gain tuned), report (the report's K_j, Figure 9 "
                             "and Table 1 held; kp/kd tuned) or report-no-ripple")
    parser.add_argument("--tuned", default=None,
                        help="tuning file (default: the committed one of --params)")
    parser.add_argument("--fcl", action="append", default=[], metavar="JOINT=FILE",
                        help="joint JOINT (1-3) uses the membership functions of FILE (an FCL "
                             "file or a shipped name, e.g. 1=joint1_error_only_alt); "
                             "repeatable, fuzzy controllers only")
    parser.add_argument("--symmetric", action="store_true",
                        help="Figure 9's breakpoints symmetric: -0.0026/+0.0026 rad instead "
                             "of -0.0025/+0.0026 as read (fuzzy controllers)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--plot", default=None, metavar="OUT.png",
                        help="save the joint errors against time")


MAX_PAYLOAD = 1e4  # kg: the plant's numbers stay finite well beyond any real payload
MAX_FRICTION_SCALE = 1e3


def _check_plot_path(path: str) -> None:
    """Fail before the simulation on a --plot path that cannot take a figure."""
    from pathlib import Path

    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import FIGURE_FORMATS

    target = Path(path)
    if target.suffix.lstrip(".").lower() not in FIGURE_FORMATS:
        raise InputError(f"--plot {path}: use a .png, .svg or .pdf file name")
    if target.is_dir():
        raise InputError(f"--plot {path}: is a folder, not a file name")
    folder = next(p for p in target.absolute().parents if p.exists())
    if not folder.is_dir():
        raise InputError(f"--plot {path}: {folder} is not a folder")


def run(args: argparse.Namespace) -> int:
    import math

    from fuzzyarm.infra.errors import InputError

    if not 0 <= args.friction_scale <= MAX_FRICTION_SCALE:  # NaN fails too
        raise InputError(f"--friction-scale must be in 0 … {MAX_FRICTION_SCALE:g}, got "
                         f"{args.friction_scale}")
    if args.payload is not None and not 0 <= args.payload <= MAX_PAYLOAD:
        raise InputError(f"--payload must be a mass in 0 … {MAX_PAYLOAD:g} kg, got "
                         f"{args.payload}")
    if not (math.isfinite(args.hold) and args.hold > 0):
        raise InputError(f"--hold must be a positive time [s], got {args.hold}")
    if args.plot:
        _check_plot_path(args.plot)
    fcl = parse_fcl(args.fcl)
    if args.plant == "mujoco" and (args.friction_model not in (None, "lugre")
                                   or args.sensor != "motor"):
        raise InputError("--plant mujoco: only the LuGre model and the motor-side sensor")

    from fuzzyarm.friction.experiment import average_directions
    from fuzzyarm.friction.run import run_controller
    from fuzzyarm.infra.files import dumps_json

    rows = run_controller(args.controller, args.duration, plant=args.plant,
                          friction_scale=args.friction_scale, payload=args.payload,
                          tuned_path=args.tuned, keep_log=args.plot is not None,
                          flexible=args.flexible, driven=args.driven, hold=args.hold,
                          friction_model=args.friction_model, sensor=args.sensor,
                          params=args.params, fcl=fcl, symmetric=args.symmetric)
    averaged = average_directions(rows)
    limits = _limits(rows)
    metrics = ("steady_state_error_deg", "dynamic_error", "max_error_deg")
    if not all(math.isfinite(r[k]) for r in rows for k in metrics):
        raise InputError("the simulation diverged (non-finite errors) for these settings; "
                         "try a smaller --payload or --friction-scale")
    if args.plot:
        from fuzzyarm.report.friction_figures import plot_run

        try:
            plot_run(rows, args.plot,
                     title=f"{args.controller}, {args.duration:g} s, {args.plant}")
        except OSError as exc:
            raise InputError(f"--plot {args.plot}: cannot write {exc.filename or args.plot} "
                             f"({exc.strerror})") from None
    if args.json:
        keys = ("joint", "steady_state_error_deg", "dynamic_error", "max_error_deg", "hunting",
                "hunting_amplitude_deg", "slips", "effort", "chattering")
        extra = ("torque_ripple", "rest_stiffness")
        print(dumps_json({"controller": args.controller, "duration": args.duration,
                          "plant": args.plant, "friction_scale": args.friction_scale,
                          "friction_model": args.friction_model or "lugre",
                          "sensor": args.sensor, "hold": args.hold,
                          "joints": [{**{k: a[k] for k in (*keys, *extra)}, **lim}
                                     for a, lim in zip(averaged, limits, strict=True)],
                          "runs": [{k: r[k] for k in (*keys, "direction", *extra)
                                    if not hasattr(r[k], "shape")} for r in rows],
                          "params": args.params, "symmetric": args.symmetric,
                          "fcl": {str(j): f for j, f in fcl.items()}}))
        return 0
    print(f"{args.controller}, {args.duration:g}-s node-to-node motion, {args.plant} plant, "
          f"{args.friction_model or 'lugre'} friction x{args.friction_scale:g}, "
          f"{args.sensor}-side encoder, {args.hold:g}-s runs"
          + ("" if args.params == "default" else f", {args.params} parameter set")
          + (", symmetric Figure 9 breakpoints" if args.symmetric else "")
          + "".join(f", joint {j}: {f}" for j, f in sorted(fcl.items())))
    print(f"{'joint':>5} {'direction':>9} {'ss err [deg]':>12} {'int|e| [deg s]':>14} "
          f"{'max [deg]':>9} {'hunting':>14}")
    for r in [*rows, *({**a, "direction": "average"} for a in averaged)]:
        period = r.get("hunting_period_s", float("nan"))
        hunt = (f"yes, {period:.1f} s" if r["hunting"] and period == period
                else ("yes" if r["hunting"] else "no"))
        print(f"{r['joint']:>5} {r['direction']:>9} {r['steady_state_error_deg']:>12.4f} "
              f"{r['dynamic_error']:>14.4f} {r['max_error_deg']:>9.4f} {hunt:>14}")
    print("feasibility limits (worst direction; enforced by the tuner or not, see --params):")
    for a, lim in zip(averaged, limits, strict=True):
        broken = ", ".join(lim["limits_broken"]) or "none"
        print(f"{a['joint']:>5} ripple {lim['ripple_worst']:.2f} N·m (limit "
              f"{lim['ripple_limit']:.2f}), rest stiffness {a['rest_stiffness']:.0f} N·m/rad "
              f"(limit {lim['stiffness_limit']:.0f}); broken: {broken}")
    return 0


def parse_fcl(items: list[str]) -> dict[int, str]:
    """``--fcl JOINT=FILE`` items → {joint (1-3): FILE}; InputError on a malformed item, a
    joint outside 1-3 or a joint given twice."""
    from fuzzyarm.infra.errors import InputError

    out: dict[int, str] = {}
    for item in items:
        joint, sep, path = item.partition("=")
        if not sep or not path or not joint.strip().isdigit():
            raise InputError(f"--fcl {item!r}: expected JOINT=FILE with JOINT 1, 2 or 3")
        number = int(joint)
        if number not in (1, 2, 3):
            raise InputError(f"--fcl {item!r}: joint must be 1, 2 or 3 (the compensated joints)")
        if number in out:
            raise InputError(f"--fcl: joint {number} given twice")
        out[number] = path
    return out


def _limits(rows: list[dict]) -> list[dict]:
    """Per joint (1-3), the feasibility limits of its runs: ``ripple_worst`` [N·m] (of both
    directions), ``ripple_limit`` [N·m], ``stiffness_limit`` [N·m/rad] and ``limits_broken``
    (of hunting, ripple, stiffness), as :func:`fuzzyarm.friction.tuning.limit_report`."""
    from fuzzyarm.friction.tuning import limit_report
    from fuzzyarm.plants.joint import JointPlant

    peak = JointPlant().peak_torque
    out = []
    for joint in sorted({r["joint"] for r in rows}):
        rep = limit_report([r for r in rows if r["joint"] == joint], float(peak[joint - 1]))
        out.append({"ripple_worst": rep["ripple"], "ripple_limit": rep["ripple_limit"],
                    "stiffness_limit": rep["stiffness_limit"], "limits_broken": rep["broken"]})
    return out
