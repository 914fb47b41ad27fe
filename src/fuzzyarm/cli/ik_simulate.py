"""``fuzzyarm ik simulate``: closed-loop IK simulation of a robot along a reference path."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_solver_options

COMMAND = ("ik", "simulate")
HELP = "simulate an IK solver in closed loop along a trajectory and print tracking metrics"

METHODS = ("pinv", "dls", "dls-adaptive", "sdls", "transpose", "fikm", "analytic")
TRAJECTORIES = ("linear", "linear-profile", "ellipse3")

DEMOS = {
    "planar2": {"q0": (-2.0, 2.2), "via": (60.0, 0.0), "target": (30.0, 30.0),
                "trajectory": "ellipse3"},
    "planar3": {"target": (55.0, 30.0), "trajectory": "linear-profile"},
    "sm2-planar3": {"target": (50.0, 20.0), "trajectory": "linear-profile"},
    "sm2": {"target": (55.0, 25.0, 15.0), "trajectory": "linear-profile"},
    "panda": {"target": (0.45, 0.2, 0.4), "trajectory": "linear-profile"},
    "iiwa14": {"target": (0.5, 0.3, 0.4), "trajectory": "linear-profile"},
    "gen3": {"target": (0.4, 0.25, 0.3), "trajectory": "linear-profile"},
}
"""Default demo per preset: fills whatever --q0/--via/--target omit; its trajectory kind
applies only when neither --target nor --via is given (else linear-profile, or ellipse3 with
--via). The planar2 demo is the report's Example 3 (SPEC §5.6.4); q0 defaults to q_home."""


def add_robot_options(parser: argparse.ArgumentParser, default: str | None) -> None:
    """--robot NAME|FILE and --tip (shared by the ik commands)."""
    parser.add_argument("--robot", default=default, required=default is None,
                        metavar="NAME|FILE",
                        help="preset (planar2, planar3, sm2-planar3, sm2, panda, iiwa14, gen3) "
                             "or a YAML/JSON/URDF file" + (f" (default: {default})" if default
                                                           else ""))
    parser.add_argument("--tip", metavar="NAME",
                        help="the tip frame: a URDF link (default: the only leaf) or one of an "
                             "arm's tips (panda: flange, hand_tcp; iiwa14: flange, link7; "
                             "gen3: end_effector, bracelet; default: the flange)")


def add_orientation_options(parser: argparse.ArgumentParser, position: str) -> None:
    """--quat / --rpy: the orientation that goes with a position option (pose task)."""
    parser.add_argument("--quat", metavar="W,X,Y,Z",
                        help=f"orientation of {position} as a quaternion (normalised here; "
                             "robots with the pose task)")
    parser.add_argument("--rpy", metavar="R,P,Y",
                        help=f"orientation of {position} as roll, pitch, yaw [rad], "
                             "R = Rz(yaw)·Ry(pitch)·Rx(roll)")


def register(parser: argparse.ArgumentParser) -> None:
    add_robot_options(parser, "planar2")
    parser.add_argument("--q0", metavar="Q1,Q2,...",
                        help="initial joint angles [rad] (default: the robot's home pose)")
    parser.add_argument("--via", metavar="X,Y[,...]",
                        help="intermediate position for --trajectory ellipse3 [in]")
    parser.add_argument("--target", metavar="X,Y[,...]",
                        help="final task position [robot unit, rad]; with --interp joint: "
                             "final joint angles [rad]. sm2 and the arms accept 3 values "
                             "(orientation held, or set by --quat/--rpy) or 6")
    add_orientation_options(parser, "--target")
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
    parser.add_argument("--elbow", choices=("up", "down"), default=None,
                        help="arm configuration of --method analytic (closed-form 2-link IK, "
                             "EQ 3-4; planar2): down θ2 ≥ 0 (default), up θ2 ≤ 0")
    add_solver_options(parser, "damping=0.5")
    parser.add_argument("--rate", type=float,
                        default=40.0, help="controller rate f_c [Hz] (default 40)")
    parser.add_argument("--t-set", type=float,
                        default=5.0, help="time to reach the target [s] (default 5)")
    parser.add_argument("--t-end", type=float,
                        default=7.0, help="end of the simulation [s] (default 7)")
    parser.add_argument("--t-ramp", type=float, default=1.0, metavar="S",
                        help="acceleration and deceleration time of the velocity profile "
                             "(linear-profile, ellipse3, joint) [s], 0 … t_set/2 (default 1)")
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
    """``"damping=0.5"`` → ("damping", 0.5) (see ``fuzzyarm.ik.registry.parse_option``)."""
    from fuzzyarm.ik.registry import parse_option as parse

    return parse(text)


def _robot(spec: str, tip: str | None = None):
    """A preset by name (the arms take ``tip``) or a robot file (URDF and chain files take
    ``tip``)."""
    from pathlib import Path

    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.kinematics import PRESETS, load_robot, preset

    if spec in PRESETS:
        return preset(spec, tip)
    if Path(spec).suffix:
        return load_robot(spec, tip)
    raise InputError(f"--robot: {spec!r} is neither a preset ({', '.join(PRESETS)}) nor a "
                     "robot file (.yaml, .yml, .json, .urdf)")


def pose_rotation(quat: str | None, rpy: str | None):
    """Rotation matrix (3, 3) of --quat W,X,Y,Z or --rpy ROLL,PITCH,YAW [rad] (None if
    neither is given)."""
    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.kinematics.rotations import matrix_from_quaternion, matrix_from_rpy

    if quat and rpy:
        raise InputError("give the orientation either as --quat or as --rpy")
    if quat:
        return matrix_from_quaternion(parse_vector(quat, "quat"))
    if rpy:
        values = parse_vector(rpy, "rpy")
        if len(values) != 3:
            raise InputError(f"--rpy: expected 3 angles ROLL,PITCH,YAW [rad], got {len(values)}")
        return matrix_from_rpy(values)
    return None


def _task_target(robot, values, start, name, rotation=None):
    """Full task vector from --target/--via values: m numbers, or the position rows only
    (other rows held at the start value, or for the pose task set by ``rotation`` (3, 3))."""
    import numpy as np

    from fuzzyarm.infra.errors import InputError

    values = np.asarray(values, dtype=float)
    limit = 1e3 * max(robot.reach, 1.0)
    if not np.all(np.abs(values) <= limit):
        raise InputError(f"--{name}: values must lie within ±{limit:g} (1000 × the reach of "
                         f"robot {robot.name!r}), got {values.tolist()}")
    rows = list(robot.position_rows)
    if rotation is not None:
        if not robot.rotation:
            raise InputError(f"--quat/--rpy: robot {robot.name!r} has no pose task (its task "
                             "rows: position" + (" and joint-defined angles)" if robot.m > len(
                                 rows) else ")"))
        if values.size != len(rows):
            raise InputError(f"--{name}: with --quat/--rpy give the {len(rows)} position "
                             f"values, got {values.size}")
        return robot.task_from_pose(values, rotation, near=start)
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
        return (joint_linear(robot, q0, qf, args.t_set, profile=kind == "linear-profile",
                             t_ramp=args.t_ramp), q0, kind)
    if qf is not None:
        target = robot.fk(qf)
    elif args.target:
        target = parse_vector(args.target, "target")
    elif "target" in demo:
        target = demo["target"]
    else:  # a file robot without a demo: go where the joints are 0.25 rad further (reachable)
        q_goal = np.clip(q0 + 0.25, robot.q_min, robot.q_max)
        target = robot.fk(q_goal)[list(robot.position_rows)]
    rotation = pose_rotation(args.quat, args.rpy)
    if rotation is not None and not args.target:
        raise InputError("--quat/--rpy give the orientation of --target: give --target too")
    xf = _task_target(robot, target, start, "target", rotation)
    if kind == "linear":
        return linear(start, xf, args.t_set), q0, kind
    if kind == "linear-profile":
        return linear_profile(start, xf, args.t_set, args.t_ramp), q0, kind
    via = parse_vector(args.via, "via") if args.via else demo.get("via")
    if via is None:
        raise InputError("--trajectory ellipse3 needs --via X,Y[,...] (intermediate position)")
    via = _task_target(robot, via, start, "via")[list(robot.position_rows)]
    traj = ellipse3(start, via, xf, args.t_set, args.t_ramp, position_rows=robot.position_rows)
    return traj, q0, kind


def prepare(args: argparse.Namespace, robot=None):
    """(robot, solver, trajectory, q0 [rad], head) of a fresh simulation from the options
    (the browser workbench passes the same attributes, and a ``robot`` it built itself from
    link lengths or an upload); ``simulate_options(args)`` gives the runner's keyword
    arguments."""
    import numpy as np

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
    elbow = getattr(args, "elbow", None)
    if elbow is not None:
        if args.method != "analytic":
            raise InputError("--elbow applies to --method analytic only")
        options["elbow"] = elbow
    solver = make_solver(args.method, robot, **options)
    if args.method == "analytic":  # every reference point, the target last, must be reachable
        from fuzzyarm.ik.analytic import check_path

        samples = np.linspace(0.0, args.t_set, max(2, int(args.rate * args.t_set) + 1))
        check_path(robot, trajectory(samples))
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
    metrics, config = summary(result, head), result.config
    for option, path in (("save", args.save), ("plot", args.plot)):
        if path:
            _write_output(option, path, result, robot)
    if args.json:
        print(dumps_json(metrics))
        return 0
    settle = metrics["settling_time"]
    unit = robot.unit if robot is not None else config.get("unit", "in")
    f = ".4f" if unit == "in" else ".3e"  # inches to 0.1 mil; metres to 4 digits
    print(f"{head['robot']} / {head['method']} / {head['trajectory']} ({head['interp']}) at "
          f"{metrics['rate']:g} Hz, {metrics['cycles']} cycles: status {metrics['status']}")
    print(f"  max error      {metrics['max_error']:{f}} {unit}")
    print(f"  integral error {metrics['integral_error']:{f}} {unit}·s")
    print(f"  final error    {metrics['final_error']:.4g} {unit}")
    print(f"  settling time  {'never' if settle is None else f'{settle:.3f} s after t_set'}")
    print(f"  path deviation {metrics['max_path_deviation']:{f}} {unit}, time lag "
          f"{metrics['max_time_lag']:.3f} s, oscillation {metrics['oscillation'] or 'none'}")
    if "rotation_rows" in config:  # the pose task (the report's robots print as before)
        print(f"  orientation    max {metrics['max_orientation_error']:.3e} rad, final "
              f"{metrics['final_orientation_error']:.3e} rad")
    if metrics.get("limit_clamps"):
        print(f"  joint limits   clamped in {metrics['limit_clamps']} cycles")
    print(f"  solver step    {metrics['step_us']:.1f} µs (median)")
    return 0
