"""``fuzzyarm teleop``: drive the simulated SM² in real time (bird, recording or browser)."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_solver_options

COMMAND = ("teleop",)
HELP = "teleoperate the simulated SM2 in real time (bird emulator, recorded stream or browser)"

ROBOTS = ("sm2", "sm2-planar3", "planar2", "planar3")
"""Mirror of ``fuzzyarm.teleop.session.ROBOTS`` (kept here for a fast --help)."""
METHODS = ("fikm", "pinv", "dls", "dls-adaptive", "sdls", "transpose")


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", choices=ROBOTS, default="sm2",
                        help="sm2 (7-DOF, 6-D task; default) or sm2-planar3 (joints 2-4 in the "
                             "vertical plane); planar2/planar3 also work")
    parser.add_argument("--method", choices=METHODS, default="fikm",
                        help="IK solver (default fikm)")
    parser.add_argument("--scheme", type=int, choices=(0, 1, 2, 3), default=None,
                        help="FIKM scheme (default 3: amplification, oscillation detection, "
                             "dx filter); --method fikm only")
    add_solver_options(parser, "c_dx=0.4")
    parser.add_argument("--rate", type=float, default=40.0, help="loop rate [Hz] (default 40)")
    parser.add_argument("--input", nargs="+", metavar="SOURCE", default=None,
                        help="bird (the emulated 5-DOF bird), replay FILE (a CSV t,x,y,z,alpha,"
                             "gamma or a session log) or browser (default: browser, or bird "
                             "with --headless)")
    parser.add_argument("--bird-noise", choices=("default", "noisy"), default="default",
                        help="bird noise: default 0.02 in / 0.1 deg rms, noisy 0.1 in / 0.5 deg")
    parser.add_argument("--arm", choices=("kinematic", "mujoco"), default="kinematic",
                        help="ideal setpoint execution (default) or the MuJoCo SM2 with "
                             "flexible booms, friction and joint servos")
    parser.add_argument("--servo", choices=("pd", "pid", "fuzzy-e"), default="fuzzy-e",
                        help="MuJoCo arm: joint 1-3 servo controller (default fuzzy-e)")
    parser.add_argument("--servo-rate", type=float, default=500.0,
                        help="MuJoCo arm: joint servo rate [Hz] (default 500)")
    parser.add_argument("--rigid", action="store_true",
                        help="MuJoCo arm: rigid booms (no lumped flexibility)")
    parser.add_argument("--feedback", choices=("commanded", "measured"), default="commanded",
                        help="joint angles the IK sees (default commanded, SPEC 6.4)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="session length [s] (default: until Ctrl-C; a replay: its length "
                             "+ 1 s)")
    parser.add_argument("--headless", action="store_true", help="no browser page")
    parser.add_argument("--no-realtime", action="store_true",
                        help="simulated time, as fast as possible (needs --duration or replay)")
    parser.add_argument("--seed", type=int, default=0, help="bird emulator seed (default 0)")
    parser.add_argument("--log", metavar="FILE", help="write the session log (.csv or .npz)")
    parser.add_argument("--json", action="store_true", help="print one JSON object of metrics")
    parser.add_argument("--scale", metavar="S[,SY,SZ]",
                        help="input → robot position scale (default 1)")
    parser.add_argument("--offset", metavar="X,Y,Z,A,G",
                        help="input → robot offset [in, in, in, rad, rad] (default: the bird's "
                             "origin at the home tip pose; 0 for replay and browser)")
    parser.add_argument("--projection", choices=("radial", "signed"), default="radial",
                        help="planar arms: X is the radial distance (default) or the signed "
                             "component along the plane")
    parser.add_argument("--q0", metavar="Q1,Q2,...", help="start joint angles [rad] "
                                                          "(default: the home pose)")
    parser.add_argument("--watchdog", type=float, default=None, metavar="S",
                        help="hold when the input is older than this [s] (default: three input "
                             "periods, 0.15 s for the bird)")
    parser.add_argument("--max-joint-speed", type=float, default=1.0, metavar="RAD/S",
                        help="joint speed limit [rad/s] (default 1)")
    parser.add_argument("--joint-margin", type=float, default=0.05, metavar="RAD",
                        help="keep this far inside the joint bounds [rad] (default 0.05)")
    parser.add_argument("--singularity", metavar="LOW,HIGH",
                        help="slow down from condition number LOW, halt at HIGH (e.g. 17,30; "
                             "default off)")
    parser.add_argument("--workspace-margin", type=float, default=0.0, metavar="IN",
                        help="clamp targets this far inside the reach [in] (default 0)")
    parser.add_argument("--rt-priority", type=int, default=None, metavar="N",
                        help="run the loop under SCHED_FIFO priority N (1-99; Linux, root or "
                             "CAP_SYS_NICE): steadier deadlines beside a busy browser")
    parser.add_argument("--host", default="127.0.0.1",
                        help="browser page: interface to listen on (default 127.0.0.1)")
    parser.add_argument("--port", type=int, default=None,
                        help="browser page: port (default: a free one)")


def _input(args) -> tuple[str, str | None]:
    from fuzzyarm.infra.errors import InputError

    words = args.input or (["bird"] if args.headless else ["browser"])
    kind, rest = words[0], words[1:]
    if kind not in ("bird", "replay", "browser"):
        raise InputError(f"--input {kind!r}: use bird, replay FILE or browser")
    if kind == "replay":
        if len(rest) != 1:
            raise InputError("--input replay needs exactly one FILE")
        return kind, rest[0]
    if rest:
        raise InputError(f"--input {kind} takes no file (got {' '.join(rest)!r})")
    if kind == "browser" and args.headless:
        raise InputError("--input browser needs the page: drop --headless")
    return kind, None


def session_config(args):
    """The :class:`~fuzzyarm.teleop.SessionConfig` of the command-line options."""
    import math

    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.cli.ik_simulate import parse_option
    from fuzzyarm.ik.params import with_params
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.teleop import InputMap, SafetyConfig, SessionConfig
    from fuzzyarm.teleop.inputs import bird_config

    kind, replay = _input(args)
    if args.scheme is not None and args.method != "fikm":
        raise InputError("--scheme applies to --method fikm only")
    for name in ("rate", "servo_rate", "max_joint_speed"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"--{name.replace('_', '-')} must be a positive number, got "
                             f"{value!r}")
    input_map = None
    if args.scale is not None or args.offset is not None:
        scale = parse_vector(args.scale, "scale") if args.scale else [1.0]
        offset = parse_vector(args.offset, "offset") if args.offset else [0.0] * 5
        if len(scale) not in (1, 3) or len(offset) != 5:
            raise InputError("--scale takes 1 or 3 factors and --offset 5 values "
                             "(x, y, z [in], alpha, gamma [rad])")
        input_map = InputMap(scale=tuple(scale), offset=tuple(offset))
    singularity = None
    if args.singularity:
        values = parse_vector(args.singularity, "singularity")
        if len(values) != 2:
            raise InputError("--singularity takes two condition numbers LOW,HIGH")
        singularity = (values[0], values[1])
    safety = SafetyConfig(watchdog_timeout=args.watchdog, joint_margin=args.joint_margin,
                          max_joint_speed=args.max_joint_speed, singularity=singularity,
                          workspace_margin=args.workspace_margin)
    q0 = tuple(parse_vector(args.q0, "q0")) if args.q0 else None
    return SessionConfig(
        robot=args.robot, method=args.method, scheme=args.scheme,
        solver_options=with_params(dict(parse_option(text) for text in args.option),
                                   args.params, args.method), rate=args.rate,
        input=kind, replay=replay, bird=bird_config(args.bird_noise), seed=args.seed,
        input_map=input_map, arm=args.arm, servo=args.servo, servo_rate=args.servo_rate,
        flexible=not args.rigid, feedback=args.feedback, realtime=not args.no_realtime,
        priority=args.rt_priority, safety=safety, q0=q0, projection=args.projection)


def print_summary(summary: dict, log_path: str | None) -> None:
    def num(value, fmt):
        return "n/a" if value is None else format(value, fmt)

    scheme = f" scheme {summary['scheme']}" if summary.get("scheme") is not None else ""
    arm = summary["arm"] + (f" ({summary['servo']} servos)" if summary.get("servo") else "")
    clock = "real time" if summary["realtime"] else "simulated time"
    print(f"{summary['robot']} / {summary['method']}{scheme} / {summary['input']} -> {arm} "
          f"at {summary['rate_target_hz']:g} Hz ({clock}), {summary['cycles']} cycles: "
          f"status {summary['status']}")
    print(f"  loop rate      {num(summary['rate_hz'], '.2f')} Hz achieved, "
          f"{summary['missed_deadlines']} missed deadlines, jitter p99 "
          f"{num(summary['jitter_us_p99'], '.0f')} µs")
    print(f"  compute        p50 {num(summary['compute_us_p50'], '.1f')} µs, p99 "
          f"{num(summary['compute_us_p99'], '.1f')} µs per cycle (input to setpoint)")
    print(f"  tracking error max {num(summary['max_error'], '.3f')} in, rms "
          f"{num(summary['rms_error'], '.3f')} in, final {num(summary['final_error'], '.3f')} in")
    print(f"  input          {summary['samples_received']} samples "
          f"({summary['samples_rejected']} rejected, {summary['samples_clamped']} clamped); "
          f"watchdog trips {summary['watchdog_trips']}; limit hits {summary['limit_hits']}")
    if log_path:
        print(f"  log            {log_path}")
    if summary.get("fault"):
        print(f"  fault          {summary['fault']}")


def run(args: argparse.Namespace) -> int:
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.infra.files import dumps_json
    from fuzzyarm.teleop import build_loop

    config = session_config(args)
    duration = args.duration
    if args.log and not args.log.lower().endswith((".csv", ".npz")):
        raise InputError(f"--log {args.log}: use a .csv or .npz file name")
    if config.input == "browser":
        from fuzzyarm.teleop.browser import serve

        log = serve(config, host=args.host, port=args.port, duration=duration)
    else:
        loop = build_loop(config)
        if duration is None and config.input == "replay":
            duration = loop.source.end + 1.0
        if duration is None and not config.realtime:
            raise InputError("--no-realtime needs --duration S (or --input replay FILE)")
        if duration is None and not args.json:
            print("teleoperating until Ctrl-C ...", flush=True)
        log = loop.run(duration)
    if args.log:
        try:
            log.save(args.log)
        except OSError as exc:
            raise InputError(f"--log {args.log}: cannot write ({exc.strerror})") from None
    summary = log.summary()
    if args.json:
        print(dumps_json(summary))
    else:
        print_summary(summary, args.log)
    return 1 if summary.get("fault") else 0
