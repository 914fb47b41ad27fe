"""``fuzzyarm ik simulate``: closed-loop IK simulation of a robot along a reference path."""

from __future__ import annotations

import argparse

COMMAND = ("ik", "simulate")
HELP = "simulate an IK solver in closed loop along a trajectory and print tracking metrics"

METHODS = ("pinv", "dls", "dls-adaptive", "sdls", "transpose", "fikm")
TRAJECTORIES = ("linear", "linear-profile", "ellipse3")

DEMOS = {
    "planar2": {"q0": (-2.0, 2.2), "via": (60.0, 0.0), "target": (30.0, 30.0),
                "trajectory": "ellipse3"},
    "planar3": {"target": (55.0, 30.0), "trajectory": "linear-profile"},
    "sm2-planar3": {"target": (50.0, 20.0), "trajectory": "linear-profile"},
    "sm2": {"target": (55.0, 25.0, 15.0), "trajectory": "linear-profile"},
}
"""Default demo per preset: fills whatever --q0/--via/--target omit; its trajectory kind
applies only when neither --target nor --via is given (else linear-profile, or ellipse3 with
--via). The planar2 demo is the report's Example 3 (SPEC §5.6.4); q0 defaults to q_home."""


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="planar2", metavar="NAME|FILE",
                        help="preset (planar2, planar3, sm2-planar3, sm2) or a YAML/JSON/URDF "
                             "file (default: planar2)")
    parser.add_argument("--tip", metavar="LINK",
                        help="URDF robots: the end link of the chain (default: the only leaf)")
    parser.add_argument("--q0", metavar="Q1,Q2,...",
                        help="initial joint angles [rad] (default: the robot's home pose)")
    parser.add_argument("--via", metavar="X,Y[,...]",
                        help="intermediate position for --trajectory ellipse3 [in]")
    parser.add_argument("--target", metavar="X,Y[,...]",
                        help="final task position [in, rad]; with --interp joint: final joint "
                             "angles [rad]. sm2 accepts 3 values (orientation held) or 6")
    parser.add_argument("--target-q", metavar="Q1,Q2,...",
                        help="final position as joint angles [rad] (instead of --target); "
                             "the Cartesian path then ends at f(q)")
    parser.add_argument("--trajectory", choices=TRAJECTORIES, default=None,
                        help="reference path (default: the preset's demo, else linear-profile)")
    parser.add_argument("--interp", choices=("cartesian", "joint"), default="cartesian",
                        help="interpolate in Cartesian (default) or joint space")
    parser.add_argument("--method", choices=METHODS, default="dls", help="IK solver (default dls)")
    parser.add_argument("--scheme", type=int, choices=(1, 2, 3), default=None,
                        help="FIKM scheme (1 amplification, 2 + oscillation detection, "
                             "3 + dx filter); --method fikm only")
    parser.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                        help="solver option, repeatable (e.g. --option damping=0.5)")
    parser.add_argument("--params", metavar="NAME|FILE",
                        help="FIKM parameter set under the options: spec (default), "
                             "report-fit, or a parameter-set file")
    parser.add_argument("--rate", type=float,
                        default=40.0, help="controller rate f_c [Hz] (default 40)")
    parser.add_argument("--t-set", type=float,
                        default=5.0, help="time to reach the target [s] (default 5)")
    parser.add_argument("--t-end", type=float,
                        default=7.0, help="end of the simulation [s] (default 7)")
    parser.add_argument("--steps", type=int, metavar="N",
                        help="mode 1: N equal steps over t_set instead of a controller at "
                             "--rate until --t-end")
    parser.add_argument("--load", metavar="RUN",
                        help="re-evaluate (and with --plot re-draw) a run saved with --save "
                             "instead of simulating; simulation options are then ignored")
    parser.add_argument("--json", action="store_true", help="print one JSON object of metrics")
    parser.add_argument("--plot", metavar="OUT.png", help="save a path/error/joint figure "
                                                          "(.png or .svg)")
    parser.add_argument("--save", metavar="OUT.csv", help="save the run (.csv, .json, .npz)")


def parse_option(text: str) -> tuple[str, object]:
    """``"damping=0.5"`` → ("damping", 0.5); values become int, float or bool when possible,
    and comma lists a tuple (``"error_breakpoints=0.002,0.01,0.05"``)."""
    from fuzzyarm.infra.errors import InputError

    key, sep, value = text.partition("=")
    key = key.strip().replace("-", "_")
    if not sep or not key.isidentifier():
        raise InputError(f"--option: expected KEY=VALUE, got {text!r}")
    if "," in value:
        return key, tuple(_scalar(part) for part in value.split(",") if part.strip())
    return key, _scalar(value)


def _scalar(text: str) -> object:
    """One option value: bool words, int, float, else the stripped string."""
    value = text.strip()
    lowered = value.lower()
    if lowered in ("true", "yes", "on"):
        return True
    if lowered in ("false", "no", "off"):
        return False
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value


def _robot(spec: str, tip: str | None = None):
    from pathlib import Path

    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.kinematics import PRESETS, load_robot, preset

    if spec in PRESETS and tip is None:
        return preset(spec)
    if Path(spec).suffix.lower() == ".urdf":
        return load_robot(spec, tip)
    if tip is not None:
        raise InputError("--tip applies to URDF robots only")
    if Path(spec).suffix:
        return load_robot(spec)
    raise InputError(f"--robot: {spec!r} is neither a preset ({', '.join(PRESETS)}) nor a "
                     "robot file (.yaml, .yml, .json, .urdf)")


def _task_target(robot, values, start, name):
    """Full task vector from --target/--via values: m numbers, or the position rows only
    (other rows held at the start value)."""
    import numpy as np

    from fuzzyarm.infra.errors import InputError

    values = np.asarray(values, dtype=float)
    limit = 1e3 * max(robot.reach, 1.0)
    if not np.all(np.abs(values) <= limit):
        raise InputError(f"--{name}: values must lie within ±{limit:g} (1000 × the reach of "
                         f"robot {robot.name!r}), got {values.tolist()}")
    rows = list(robot.position_rows)
    if values.size == robot.m:
        return values
    if values.size == len(rows):
        out = np.array(start, dtype=float)
        out[rows] = values
        return out
    sizes = sorted({robot.m, len(rows)})
    raise InputError(f"--{name}: robot {robot.name!r} needs {' or '.join(map(str, sizes))} "
                     f"values, got {values.size}")


def build_trajectory(robot, args, demo: dict):
    """(trajectory, q0 [rad], kind) from the options; demo values fill what they omit."""
    import numpy as np

    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.sim import ellipse3, joint_linear, linear, linear_profile

    q0 = parse_vector(args.q0, "q0") if args.q0 else demo.get("q0", robot.q_home)
    q0 = np.asarray(q0, dtype=float)
    if q0.shape != (robot.n,):
        raise InputError(f"--q0: robot {robot.name!r} has {robot.n} joints, got {q0.size} "
                         "values")
    if args.target and args.target_q:
        raise InputError("give the final position either as --target or as --target-q")
    if args.via:
        default_kind = "ellipse3"
    elif args.target or args.target_q or args.interp == "joint":  # the user's own straight path
        default_kind = "linear-profile"
    else:
        default_kind = demo.get("trajectory", "linear-profile")
    kind = args.trajectory or default_kind
    start = robot.fk(q0)
    qf = None
    if args.target_q or (args.interp == "joint" and args.target):
        option = "target-q" if args.target_q else "target"
        qf = parse_vector(args.target_q or args.target, option)
        if len(qf) != robot.n:
            raise InputError(f"--{option}: robot {robot.name!r} has {robot.n} joints, got "
                             f"{len(qf)} joint angles")
    if args.interp == "joint":
        if kind == "ellipse3":
            raise InputError("--trajectory ellipse3 is Cartesian only; use --interp cartesian")
        if qf is None:
            raise InputError("--interp joint needs the final joint angles [rad] as --target-q "
                             "(or --target)")
        return joint_linear(robot, q0, qf, args.t_set, profile=kind == "linear-profile"), q0, kind
    if qf is not None:
        target = robot.fk(qf)
    elif args.target:
        target = parse_vector(args.target, "target")
    elif "target" in demo:
        target = demo["target"]
    else:  # a file robot without a demo: go where the joints are 0.25 rad further (reachable)
        q_goal = np.clip(q0 + 0.25, robot.q_min, robot.q_max)
        target = robot.fk(q_goal)[list(robot.position_rows)]
    xf = _task_target(robot, target, start, "target")
    if kind == "linear":
        return linear(start, xf, args.t_set), q0, kind
    if kind == "linear-profile":
        return linear_profile(start, xf, args.t_set), q0, kind
    via = parse_vector(args.via, "via") if args.via else demo.get("via")
    if via is None:
        raise InputError("--trajectory ellipse3 needs --via X,Y[,...] (intermediate position)")
    via = _task_target(robot, via, start, "via")[list(robot.position_rows)]
    traj = ellipse3(start, via, xf, args.t_set, position_rows=robot.position_rows)
    return traj, q0, kind


def prepare(args: argparse.Namespace, robot=None):
    """(robot, solver, trajectory, q0 [rad], head) of a fresh simulation from the options
    (the browser workbench passes the same attributes, and a ``robot`` it built itself from
    link lengths or an upload); ``simulate_options(args)`` gives the runner's keyword
    arguments."""
    from fuzzyarm.ik import make_solver
    from fuzzyarm.ik.params import with_params
    from fuzzyarm.infra.errors import InputError

    robot = _robot(args.robot, args.tip) if robot is None else robot
    trajectory, q0, kind = build_trajectory(robot, args, DEMOS.get(args.robot, {}))
    options = with_params(dict(parse_option(text) for text in args.option), args.params,
                          args.method)
    if args.scheme is not None:
        if args.method != "fikm":
            raise InputError("--scheme applies to --method fikm only")
        options["scheme"] = args.scheme
    solver = make_solver(args.method, robot, **options)
    if args.steps is None and args.t_end < args.t_set:
        raise InputError(f"--t-end ({args.t_end} s) must not be before --t-set ({args.t_set} s)")
    head = {"robot": robot.name, "method": args.method, "trajectory": kind,
            "interp": args.interp}
    return robot, solver, trajectory, q0, head


def simulate_options(args: argparse.Namespace) -> dict:
    """Keyword arguments of :func:`fuzzyarm.sim.simulate` from the options."""
    return {"rate": args.rate, "t_set": args.t_set, "t_end": args.t_end,
            "mode": 2 if args.steps is None else 1, "steps": args.steps,
            "closed_loop": getattr(args, "closed_loop", True)}


def _simulate(args: argparse.Namespace):
    """(result, robot, summary head) of a fresh simulation from the options."""
    from fuzzyarm.sim import simulate

    robot, solver, trajectory, q0, head = prepare(args)
    result = simulate(robot, solver, trajectory, q0, **simulate_options(args))
    return result, robot, head


def summary(result, head: dict) -> dict:
    """The ``--json`` object: ``head`` (robot, method, trajectory, interp), the run's mode,
    rate [Hz], t_set and t_end [s], and its metrics."""
    config = result.config
    return {**head, "mode": config["mode"], "rate": config["rate"], "t_set": config["t_set"],
            "t_end": config["t_end"], **result.metrics()}


def loaded_head(result) -> dict:
    """The summary head of a run read with ``--load``."""
    return {"robot": result.robot_name, "method": result.method,
            "trajectory": result.config.get("trajectory", "?"), "interp": "saved"}


def _write_output(option: str, path: str, result, robot) -> None:
    """--save or --plot; an unwritable path is a one-line error naming the option."""
    from fuzzyarm.infra.errors import InputError

    try:
        if option == "save":
            result.save(path)
        else:
            from fuzzyarm.report.sim_plots import plot_result

            plot_result(result, path, robot=robot)
    except OSError as exc:
        raise InputError(f"--{option} {path}: cannot write {exc.filename or path} "
                         f"({exc.strerror})") from None


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.infra.files import dumps_json

    if args.load:
        from fuzzyarm.sim import SimResult

        result, robot = SimResult.load(args.load), None
        head = loaded_head(result)
    else:
        result, robot, head = _simulate(args)
    metrics = summary(result, head)
    for option, path in (("save", args.save), ("plot", args.plot)):
        if path:
            _write_output(option, path, result, robot)
    if args.json:
        print(dumps_json(metrics))
        return 0
    settle = metrics["settling_time"]
    print(f"{head['robot']} / {head['method']} / {head['trajectory']} ({head['interp']}) at "
          f"{metrics['rate']:g} Hz, {metrics['cycles']} cycles: status {metrics['status']}")
    print(f"  max error      {metrics['max_error']:.4f} in")
    print(f"  integral error {metrics['integral_error']:.4f} in·s")
    print(f"  final error    {metrics['final_error']:.4g} in")
    print(f"  settling time  {'never' if settle is None else f'{settle:.3f} s after t_set'}")
    print(f"  path deviation {metrics['max_path_deviation']:.4f} in, time lag "
          f"{metrics['max_time_lag']:.3f} s, oscillation {metrics['oscillation'] or 'none'}")
    print(f"  solver step    {metrics['step_us']:.1f} µs (median)")
    return 0
