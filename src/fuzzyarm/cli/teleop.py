"""``fuzzyarm teleop``: drive the simulated SM² in real time (bird, recording, browser or an
operator device: SpaceMouse, gamepad)."""

from __future__ import annotations

import argparse

from fuzzyarm.cli._util import add_solver_options

COMMAND = ("teleop",)
HELP = ("teleoperate the simulated SM2 in real time (bird emulator, recorded stream, browser, "
        "SpaceMouse or gamepad)")

ROBOTS = ("sm2", "sm2-planar3", "planar2", "planar3")
"""Mirror of ``fuzzyarm.teleop.session.ROBOTS`` (kept here for a fast --help)."""
METHODS = ("fikm", "pinv", "dls", "dls-adaptive", "sdls", "transpose")
DEVICES = ("spacemouse", "gamepad")
DEVICE_DEFAULTS = {"spacemouse": {"clutch": "b1", "deadband": 0.05},
                   "gamepad": {"clutch": "rb", "deadband": 0.1}}
"""Operator defaults of each device (``--clutch``, ``--deadband``)."""
SMOOTHING = ("off", "fir", "ruckig", "auto")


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
                             "gamma or a session log: .csv, .npz, .parquet), browser, "
                             "spacemouse [HIDRAW] or gamepad [/dev/input/eventN] (pip install "
                             "'fuzzyarm[devices]'; default: browser, or bird with --headless)")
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
    parser.add_argument("--log", metavar="FILE",
                        help="write the session log (.csv, .npz or .parquet)")
    parser.add_argument("--json", action="store_true", help="print one JSON object of metrics")
    parser.add_argument("--scale", metavar="S[,SY,SZ[,SRX,SRY,SRZ]]",
                        help="input → robot scale: 1 or 3 position factors, or 6 per axis (x, "
                             "y, z, rx, ry, rz; alpha takes SRY, gamma SRX); with a device it "
                             "scales the speeds (default 1)")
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
    op = parser.add_argument_group(
        "operator", "the operator front end (always on for spacemouse/gamepad; any of these "
                    "puts it in front of bird, replay and browser)")
    op.add_argument("--device-frame", metavar="R,P,Y",
                    help="the device's axes in the robot base frame: roll, pitch, yaw [rad] "
                         "(R = Rz·Ry·Rx; default 0,0,0)")
    op.add_argument("--speed", metavar="LIN,ANG",
                    help="spacemouse/gamepad: speed at full deflection [in/s, rad/s] "
                         "(default 10,0.5)")
    op.add_argument("--deadband", type=float, default=None, metavar="F",
                    help="spacemouse/gamepad: dead band, fraction of full deflection "
                         "(default 0.05 spacemouse, 0.1 gamepad)")
    op.add_argument("--axes", metavar="x,y,z,rx,ry,rz",
                    help="spacemouse/gamepad: the device axes that move the target "
                         "(default all six)")
    op.add_argument("--clutch", metavar="BUTTON|none",
                    help="while held the target stops; on release a new reference is captured "
                         "(default b1 spacemouse, rb gamepad, none otherwise: the page's "
                         "CLUTCH button presses this name)")
    op.add_argument("--deadman", metavar="BUTTON|none",
                    help="no motion unless this button is held (default none; e.g. lb)")
    op.add_argument("--max-jump", metavar="IN,RAD|off",
                    help="glitch rejection: drop (and count) a sample whose position jumps more "
                         "than IN or an angle more than RAD from the last one (default 3,0.5)")
    ik = parser.add_mutually_exclusive_group()
    ik.add_argument("--ik-substeps", type=int, default=None, metavar="N",
                    help="IK steps per loop cycle on the commanded model (1: the report's "
                         "configuration; default: from --ik-rate)")
    ik.add_argument("--ik-rate", type=float, default=None, metavar="HZ",
                    help="IK steps per second: N = ceil(HZ / --rate) per cycle (default 320: "
                         "8 steps at 40 Hz, which meet the 6-D tracking figures)")
    parser.add_argument("--smoothing", choices=SMOOTHING, default="off",
                        help="jerk-limited setpoints between the IK and the arm: fir (two moving "
                             "averages), ruckig (pip install ruckig), auto (ruckig if installed, "
                             "else fir) or off (default)")
    parser.add_argument("--smoothing-limits", metavar="V,A,J",
                        help="smoothing bounds per joint [rad/s, rad/s², rad/s³] (default "
                             "--max-joint-speed,40,1600)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="browser page: interface to listen on (default 127.0.0.1)")
    parser.add_argument("--port", type=int, default=None,
                        help="browser page: port (default: a free one)")


def _input(args) -> tuple[str, str | None]:
    from fuzzyarm.infra.errors import InputError

    words = args.input or (["bird"] if args.headless else ["browser"])
    kind, rest = words[0], words[1:]
    if kind not in ("bird", "replay", "browser", *DEVICES):
        raise InputError(f"--input {kind!r}: use bird, replay FILE or browser, or a device: "
                         f"spacemouse [PATH], gamepad [PATH]")
    if kind == "replay":
        if len(rest) != 1:
            raise InputError("--input replay needs exactly one FILE")
        return kind, rest[0]
    if kind in DEVICES:
        if len(rest) > 1:
            raise InputError(f"--input {kind} takes at most one device PATH")
        return kind, rest[0] if rest else None
    if rest:
        raise InputError(f"--input {kind} takes no file (got {' '.join(rest)!r})")
    if kind == "browser" and args.headless:
        raise InputError("--input browser needs the page: drop --headless")
    return kind, None


def operator_config(args, kind: str, scale: list[float]):
    """The :class:`~fuzzyarm.teleop.operator.OperatorConfig` of the operator options: always
    for a device (velocity mode), for other inputs only when an operator option is given
    (absolute mode; None otherwise: today's session)."""
    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.teleop.operator import OperatorConfig

    device = kind in DEVICES
    velocity_only = {"--speed": args.speed, "--deadband": args.deadband, "--axes": args.axes}
    if not device:
        given = [flag for flag, value in velocity_only.items() if value is not None]
        if given:
            raise InputError(f"{given[0]} applies to --input spacemouse or gamepad only")
        if not (len(scale) == 6 or any(v is not None for v in (
                args.device_frame, args.clutch, args.deadman, args.max_jump))):
            return None
    options: dict = {"mode": "velocity" if device else "absolute"}
    if device:
        defaults = DEVICE_DEFAULTS[kind]
        options["clutch"] = defaults["clutch"]
        options["deadband"] = defaults["deadband"] if args.deadband is None else args.deadband
        options["scale"] = tuple(scale) if len(scale) == 6 else (
            *(scale * 3 if len(scale) == 1 else scale), 1.0, 1.0, 1.0)
        if args.speed is not None:
            speed = parse_vector(args.speed, "speed")
            if len(speed) != 2:
                raise InputError("--speed takes two speeds LIN,ANG [in/s, rad/s]")
            options["speed"] = tuple(speed)
        if args.axes is not None:
            options["axes"] = tuple(a.strip() for a in args.axes.split(",") if a.strip())
    elif len(scale) == 6:
        options["scale"] = tuple(scale)
    if args.device_frame is not None:
        frame = parse_vector(args.device_frame, "device-frame")
        if len(frame) != 3:
            raise InputError("--device-frame takes three angles R,P,Y [rad]")
        options["frame"] = tuple(frame)
    for name in ("clutch", "deadman"):
        value = getattr(args, name)
        if value is not None:
            options[name] = None if value.lower() == "none" else value
    if args.max_jump is not None:
        if args.max_jump.lower() == "off":
            options["max_jump"] = None
        else:
            jump = parse_vector(args.max_jump, "max-jump")
            if len(jump) != 2 or min(jump) <= 0:
                raise InputError("--max-jump takes two bounds IN,RAD > 0, or off")
            options["max_jump"] = tuple(jump)
    try:
        return OperatorConfig(**options)
    except InputError as exc:  # name the flag: the config's messages name its fields
        raise InputError(f"operator options: {exc}") from None


def session_config(args):
    """The :class:`~fuzzyarm.teleop.SessionConfig` of the command-line options."""
    import math

    from fuzzyarm.cli._util import parse_vector
    from fuzzyarm.cli.ik_simulate import parse_option
    from fuzzyarm.ik.params import with_params
    from fuzzyarm.infra.errors import InputError
    from fuzzyarm.teleop import InputMap, SafetyConfig, SessionConfig
    from fuzzyarm.teleop.inputs import bird_config
    from fuzzyarm.teleop.session import RECOMMENDED_IK_RATE
    from fuzzyarm.teleop.setpoints import SmoothingLimits

    kind, replay = _input(args)
    if args.scheme is not None and args.method != "fikm":
        raise InputError("--scheme applies to --method fikm only")
    for name in ("rate", "servo_rate", "max_joint_speed"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"--{name.replace('_', '-')} must be a positive number, got "
                             f"{value!r}")
    scale = parse_vector(args.scale, "scale") if args.scale else [1.0]
    if len(scale) not in (1, 3, 6):
        raise InputError("--scale takes 1, 3 or 6 factors (x, y, z[, rx, ry, rz])")
    if kind in DEVICES and args.offset is not None:
        raise InputError(f"--offset applies to bird, replay and browser; --input {kind} "
                         f"starts at the start pose's tip")
    input_map = None
    map_scale = scale if len(scale) < 6 else [1.0]  # six factors: the operator's
    if kind not in DEVICES and (args.offset is not None
                                or (args.scale is not None and len(scale) < 6)):
        offset = parse_vector(args.offset, "offset") if args.offset else [0.0] * 5
        if len(offset) != 5:
            raise InputError("--scale takes 1, 3 or 6 factors and --offset 5 values "
                             "(x, y, z [in], alpha, gamma [rad])")
        input_map = InputMap(scale=tuple(map_scale), offset=tuple(offset))
    operator = operator_config(args, kind, scale)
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
    smoothing_limits = None
    if args.smoothing_limits:
        if args.smoothing == "off":
            raise InputError("--smoothing-limits needs --smoothing fir, ruckig or auto")
        values = parse_vector(args.smoothing_limits, "smoothing-limits")
        if len(values) != 3:
            raise InputError("--smoothing-limits takes three bounds V,A,J [rad/s, rad/s², "
                             "rad/s³]")
        smoothing_limits = SmoothingLimits(*values)
    if args.ik_rate is not None and not (math.isfinite(args.ik_rate) and args.ik_rate > 0):
        raise InputError(f"--ik-rate must be a positive number, got {args.ik_rate!r}")
    return SessionConfig(
        robot=args.robot, method=args.method, scheme=args.scheme,
        solver_options=with_params(dict(parse_option(text) for text in args.option),
                                   args.params, args.method), rate=args.rate,
        input=kind, replay=None if kind in DEVICES else replay,
        bird=bird_config(args.bird_noise), seed=args.seed,
        input_map=input_map, arm=args.arm, servo=args.servo, servo_rate=args.servo_rate,
        flexible=not args.rigid, feedback=args.feedback, realtime=not args.no_realtime,
        priority=args.rt_priority, safety=safety, q0=q0, projection=args.projection,
        device_path=replay if kind in DEVICES else None, operator=operator,
        ik_substeps=args.ik_substeps,
        ik_rate=RECOMMENDED_IK_RATE if args.ik_rate is None else args.ik_rate,
        smoothing=args.smoothing,
        smoothing_limits=smoothing_limits)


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
    if summary.get("operator"):
        device = f" ({summary['device']})" if summary.get("device") else ""
        print(f"  operator       {summary['operator']} mode{device}: "
              f"{summary['operator_holds']} cycles held (clutch/deadman), "
              f"{summary['clutch_engagements']} clutch engagements, "
              f"{summary['samples_glitched']} glitches, "
              f"{summary['reacquisitions']} re-acquisitions")
    if summary.get("ik_substeps", 1) != 1 or summary.get("smoothing", "off") != "off":
        print(f"  ik, setpoints  {summary['ik_substeps']} IK steps per cycle, smoothing "
              f"{summary['smoothing']}")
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
    if args.log and not args.log.lower().endswith((".csv", ".npz", ".parquet")):
        raise InputError(f"--log {args.log}: use a .parquet, .csv or .npz file name")
    if config.input == "browser":
        from fuzzyarm.teleop.browser import serve

        log = serve(config, host=args.host, port=args.port, duration=duration)
    else:
        loop = build_loop(config)
        if duration is None and config.input == "replay":
            source = getattr(loop.source, "input", loop.source)  # (behind the operator)
            duration = source.end + 1.0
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
