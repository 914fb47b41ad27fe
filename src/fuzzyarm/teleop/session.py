"""A teleoperation session from one configuration: robot, solver, input, arm, clock.

``build_loop(SessionConfig(...))`` assembles a :class:`~fuzzyarm.teleop.loop.TeleopLoop`;
``run_session(config, duration)`` runs it and returns the log. The command line, the study
and the browser page all start sessions this way.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.teleop.inputs import BirdConfig, BirdEmulator, InputSource, ReplaySource
from fuzzyarm.teleop.loop import TeleopLoop
from fuzzyarm.teleop.operator import OperatorConfig, OperatorSource, workspace_limit
from fuzzyarm.teleop.safety import SafetyConfig, joint_limits
from fuzzyarm.teleop.setpoints import SmoothedArm, SmoothingLimits
from fuzzyarm.teleop.substeps import SubstepSolver, substeps_for
from fuzzyarm.teleop.workspace import InputMap, TaskMap

ROBOTS = ("sm2", "sm2-planar3", "planar2", "planar3")
"""Robot presets that can be teleoperated (the report's are sm2 and sm2-planar3)."""
ARMS = ("kinematic", "mujoco")
INPUTS = ("bird", "replay", "browser", "program", "spacemouse", "gamepad")
DEVICE_CLUTCH = {"spacemouse": "b1", "gamepad": "rb"}
"""Default clutch button of each operator device (the CLI's ``--clutch``)."""
RECOMMENDED_IK_RATE = 320.0
"""IK steps per second of a default session [Hz]: 8 steps per cycle at 40 Hz, which meet the
6-D tracking figures (≤ 10 % of the largest move, ≤ 0.05 in after a 2-s rest) on seeded brisk
operator streams (docs/teleop.md); one step per cycle from 320 Hz up. The report's own
configuration (one step per cycle) is ``ik_rate=None``."""


@dataclass(frozen=True)
class SessionConfig:
    """Everything a session needs (units: Hz, s, rad, in).

    ``method`` any registered IK solver; ``scheme`` the FIKM preset (fikm only);
    ``solver_options`` further solver keywords. ``input``: "bird" (the emulator, ``bird`` and
    ``seed``), "replay" (the CSV ``replay``), "browser" or "program" (a source given to
    :func:`build_loop`). ``input_map``: device → robot coordinates (None: the bird's device
    origin at the home tip pose, identity for the others). ``arm``: "kinematic" or "mujoco"
    (``servo``, ``servo_rate``, ``flexible`` booms). ``feedback``: the IK sees "commanded" or
    "measured" joint angles. ``q0``: start pose (None: the robot's home pose).

    Operator devices: ``input`` "spacemouse" or "gamepad" (``device_path`` a hidraw or
    ``/dev/input/event*`` node, None: the first found) always run through the operator front
    end in velocity mode; ``operator`` (an :class:`OperatorConfig`, None: none) puts it in
    front of the other inputs too, in absolute mode (clutch, deadman, device frame, scale,
    glitch rejection). ``ik_substeps`` IK steps per cycle, or ``ik_rate`` [Hz] IK steps per
    second (N = ``substeps_for(rate, ik_rate)``, default :data:`RECOMMENDED_IK_RATE`); both
    None: one step per cycle, the report's configuration.
    ``smoothing`` "off", "fir", "ruckig" or "auto" jerk-limited setpoints between the IK and
    the arm (``smoothing_limits``; None: 1 rad/s or the safety's joint speed limit, 40 rad/s²,
    1600 rad/s³).
    """

    robot: str = "sm2"
    method: str = "fikm"
    scheme: int | None = 3
    solver_options: dict = field(default_factory=dict)
    rate: float = 40.0
    input: str = "bird"
    replay: str | None = None
    bird: BirdConfig = field(default_factory=BirdConfig)
    seed: int = 0
    input_map: InputMap | None = None
    arm: str = "kinematic"
    servo: str = "fuzzy-e"
    servo_rate: float = 500.0
    flexible: bool = True
    feedback: str = "commanded"
    realtime: bool = False
    priority: int | None = None
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    q0: tuple | None = None
    projection: str = "radial"
    device_path: str | None = None
    operator: OperatorConfig | None = None
    ik_substeps: int | None = None
    ik_rate: float | None = RECOMMENDED_IK_RATE
    smoothing: str = "off"
    smoothing_limits: SmoothingLimits | None = None

    def with_(self, **changes) -> SessionConfig:
        return replace(self, **changes)


def make_robot(name: str):
    from fuzzyarm.kinematics import preset

    if name not in ROBOTS:
        raise InputError(f"robot {name!r} cannot be teleoperated; valid: {', '.join(ROBOTS)}")
    return preset(name)


def make_ik(config: SessionConfig, robot):
    """The session's IK solver."""
    from fuzzyarm.ik import make_solver

    options = dict(config.solver_options)
    if config.method == "fikm":
        options.setdefault("scheme", 3 if config.scheme is None else config.scheme)
    elif config.scheme is not None:
        raise InputError("`scheme` applies to `method` fikm only")
    return make_solver(config.method, robot, **options)


def ik_substeps(config: SessionConfig) -> int:
    """IK steps per loop cycle of ``config`` (``ik_substeps``, else from ``ik_rate``, else 1)."""
    if config.ik_substeps is not None:  # a step count given wins over the default rate
        return config.ik_substeps
    return 1 if config.ik_rate is None else substeps_for(config.rate, config.ik_rate)


def session_ik(config: SessionConfig, robot):
    """The session's IK solver with its substeps (:class:`SubstepSolver` when N > 1)."""
    solver = make_ik(config, robot)
    n = ik_substeps(config)
    return solver if n == 1 else SubstepSolver(solver, robot, n)


def make_arm(config: SessionConfig, robot):
    from fuzzyarm.plants.arms import KinematicArm, MujocoTeleopArm

    if config.arm == "kinematic":
        return KinematicArm(robot.n)
    if config.arm == "mujoco":
        return MujocoTeleopArm(robot, servo=config.servo, servo_rate=config.servo_rate,
                               flexible=config.flexible)
    raise InputError(f"arm {config.arm!r}; valid: {', '.join(ARMS)}")


def session_arm(config: SessionConfig, robot):
    """The session's arm behind its setpoint smoothing (:class:`SmoothedArm`) unless "off"."""
    arm = make_arm(config, robot)
    if config.smoothing == "off":
        return arm
    limits = config.smoothing_limits
    if limits is None:
        limits = SmoothingLimits(velocity=config.safety.max_joint_speed)
    return SmoothedArm(arm, limits, 1000.0, config.smoothing)


def operator_source(config: SessionConfig, task_map: TaskMap, q0: np.ndarray,
                    input_map: InputMap, source: InputSource | None) -> InputSource:
    """The operator front end of a session: a device in velocity mode from the start pose's
    tip, or ``source`` in absolute mode with the input map's scale and origin folded in."""
    from fuzzyarm.teleop.devices import open_device

    limit = workspace_limit(task_map)
    if config.input in DEVICE_CLUTCH:
        operator = config.operator or OperatorConfig(mode="velocity",
                                                     clutch=DEVICE_CLUTCH[config.input])
        if operator.mode != "velocity":
            raise InputError(f"input {config.input!r} is a velocity device: `operator` mode "
                             f"must be 'velocity'")
        device = open_device(config.input, config.device_path)
        return OperatorSource(device, operator, origin=task_map.pose(task_map.robot.fk(q0)),
                              limit=limit)
    operator = config.operator
    if operator.mode != "absolute":
        raise InputError(f"input {config.input!r} gives poses: `operator` mode must be "
                         f"'absolute'")
    scale = np.ones(6)
    scale[:3] = np.broadcast_to(np.asarray(input_map.scale, dtype=float), (3,))
    scale *= np.broadcast_to(np.asarray(operator.scale, dtype=float).reshape(-1), (6,))
    operator = replace(operator, scale=tuple(scale))
    return OperatorSource(source, operator, origin=np.array(input_map.offset, dtype=float),
                          limit=limit)


def default_input_map(config: SessionConfig, task_map: TaskMap, q0: np.ndarray) -> InputMap:
    """The bird's device origin sits at the start pose's tip; other inputs are in the robot
    frame already."""
    if config.input_map is not None:
        return config.input_map
    if config.input == "bird":
        return InputMap(offset=tuple(task_map.pose(task_map.robot.fk(q0))))
    return InputMap()


def geometry(config: SessionConfig):
    """(robot, task map, start pose q0 [rad]) of a session."""
    robot = make_robot(config.robot)
    q0 = np.array(robot.q_home if config.q0 is None else config.q0, dtype=float).reshape(-1)
    if q0.shape != (robot.n,) or not np.all(np.isfinite(q0)):
        raise InputError(f"q0 must be {robot.n} finite joint angles [rad] for {robot.name!r}")
    task_map = TaskMap(robot, projection=config.projection,
                       margin=config.safety.workspace_margin)
    return robot, task_map, q0


def build_loop(config: SessionConfig, source: InputSource | None = None,
               clock=None) -> TeleopLoop:
    """A ready loop for ``config``; ``source`` is required for "browser"/"program" inputs."""
    from fuzzyarm.teleop.clock import SimulatedClock, WallClock

    robot, task_map, q0 = geometry(config)
    input_map = default_input_map(config, task_map, q0)
    if source is None and config.input not in DEVICE_CLUTCH:
        if config.input == "bird":
            source = BirdEmulator(task_map, config.bird, input_map, seed=config.seed,
                                  q_start=q0,
                                  joint_limits=joint_limits(robot, config.safety.joint_margin))
        elif config.input == "replay":
            if not config.replay:
                raise InputError("`replay` must name a stream file for input 'replay'")
            source = ReplaySource.from_file(config.replay)
        else:
            raise InputError(f"input {config.input!r} needs a source object")
    operator = None
    if config.operator is not None or config.input in DEVICE_CLUTCH:
        source = operator_source(config, task_map, q0, input_map, source)
        operator, input_map = source.config.mode, InputMap()  # targets in the robot frame
    solver, arm = session_ik(config, robot), session_arm(config, robot)
    if clock is None:
        clock = WallClock(priority=config.priority) if config.realtime else SimulatedClock()
    meta = {"method": config.method,
            "scheme": (3 if config.scheme is None else config.scheme)
            if config.method == "fikm" else None,
            "arm": config.arm, "servo": config.servo if config.arm == "mujoco" else None,
            "servo_rate": config.servo_rate if config.arm == "mujoco" else None,
            "input": config.input, "seed": config.seed,
            "ik_substeps": getattr(solver, "substeps", 1),
            "smoothing": getattr(arm, "backend", "off"), "operator": operator,
            "device": config.input if config.input in DEVICE_CLUTCH else None}
    return TeleopLoop(robot, solver, source, arm,
                      rate=config.rate, clock=clock, input_map=input_map, task_map=task_map,
                      safety=config.safety, feedback=config.feedback, q0=q0, meta=meta)


def run_session(config: SessionConfig, duration: float, source: InputSource | None = None,
                clock=None):
    """Run one session for ``duration`` s; returns its :class:`SessionLog`."""
    return build_loop(config, source, clock).run(duration)
