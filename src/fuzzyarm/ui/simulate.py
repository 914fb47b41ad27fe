"""The Simulate part's logic, without a browser: the form, the run, playback and recording.

A run is exactly ``fuzzyarm ik simulate``'s: the form becomes the command's options
(:func:`namespace`) and goes through :func:`fuzzyarm.cli.ik_simulate.prepare`, the runner
:func:`fuzzyarm.sim.simulate` and :func:`fuzzyarm.cli.ik_simulate.summary` (the ``--json``
object). The solver is wrapped (:class:`_Watched`) only to report progress and to stop a
cancelled run between cycles. Saved runs are :class:`fuzzyarm.sim.SimResult` files, the
same as ``--save``/``--load``.
"""

from __future__ import annotations

import argparse
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from fuzzyarm.cli import ik_simulate
from fuzzyarm.cli._util import parse_vector
from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.kinematics import PRESETS, Robot, planar, preset, robot_from_mapping
from fuzzyarm.sim import SimResult, simulate
from fuzzyarm.ui.files import MAX_RUN_UPLOAD, MAX_TEXT_UPLOAD, check_upload, text_of

LINKS = "link lengths"
"""Robot choice: a planar arm from the link lengths typed in."""
FILE = "uploaded file"
"""Robot choice: the robot description uploaded last."""
ROBOTS = (*PRESETS, LINKS, FILE)
DEMO = "demo"
"""Trajectory choice: the command's default (the preset's demo)."""
TRAJECTORIES = (DEMO, *ik_simulate.TRAJECTORIES)
METHODS = ik_simulate.METHODS
RUN_SUFFIXES = (".csv", ".json", ".npz")
ROBOT_SUFFIXES = (".yaml", ".yml", ".json", ".urdf")
SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0)
"""Playback speeds (× real time)."""


class Cancelled(FuzzyarmError):
    """The run was cancelled from the page."""


@dataclass
class SimForm:
    """The Simulate panel's fields, as typed (vectors as comma lists, "" = the default;
    ``params`` a shipped set's name or :data:`FILE` for the uploaded one; ``t_ramp`` [s] the
    velocity profile's ramps; ``steps`` > 0: mode 1, that many equal steps over t_set)."""

    robot: str = "planar2"
    lengths: str = "40, 40"
    trajectory: str = DEMO
    interp: str = "cartesian"
    q0: str = ""
    via: str = ""
    target: str = ""
    target_q: str = ""
    method: str = "dls"
    scheme: int | None = None
    options: str = ""
    params: str = "spec"
    rate: float = 40.0
    t_set: float = 5.0
    t_end: float = 7.0
    t_ramp: float = 1.0
    steps: int = 0
    closed_loop: bool = True


def _options(text: str) -> list[str]:
    """``"damping=0.5; scheme=2"`` (or one per line) → the command's ``--option`` list."""
    return [part.strip() for part in text.replace("\n", ";").split(";") if part.strip()]


def robot_of(form: SimForm, uploaded: Robot | None) -> Robot:
    """The robot the form names: a preset, a planar arm of the typed link lengths [in], or
    the uploaded description."""
    if form.robot in PRESETS:
        return preset(form.robot)
    if form.robot == LINKS:
        lengths = parse_vector(form.lengths, "link lengths")
        if len(lengths) > 12:
            raise InputError("link lengths: at most 12 links")
        return planar(lengths, name="typed", l_max=max(lengths))
    if form.robot == FILE:
        if uploaded is None:
            raise InputError("upload a robot description (.yaml or .json) first")
        return uploaded
    raise InputError(f"unknown robot {form.robot!r} (choices: {', '.join(ROBOTS)})")


def namespace(form: SimForm, robot: Robot,
              uploaded_params: dict | None = None) -> argparse.Namespace:
    """The ``ik simulate`` options of the form (``robot`` names the preset demo, if any;
    ``uploaded_params`` the FIKM overrides of an uploaded parameter set); the options the
    form does not show keep the command's defaults."""
    if form.method == "fikm" and form.params == FILE and uploaded_params is None:
        raise InputError("upload a FIKM parameter set (.json) first")
    fikm = form.method == "fikm"
    args = _command_defaults()
    vars(args).update(
        robot=form.robot if form.robot in PRESETS else robot.name, tip=None,
        q0=form.q0.strip() or None, via=form.via.strip() or None,
        target=form.target.strip() or None, target_q=form.target_q.strip() or None,
        trajectory=None if form.trajectory == DEMO else form.trajectory,
        interp=form.interp, method=form.method,
        scheme=form.scheme if fikm else None, option=_options(form.options),
        params=(uploaded_params if form.params == FILE else form.params) if fikm else None,
        rate=float(form.rate), t_set=float(form.t_set), t_end=float(form.t_end),
        t_ramp=float(form.t_ramp), steps=_steps(form.steps),
        closed_loop=bool(form.closed_loop))
    return args


def _steps(value) -> int | None:
    """The form's step count: 0 (or empty) is mode 2, the controller at its rate."""
    if value in (None, "", 0):
        return None
    number = float(value)
    if not (number.is_integer() and 1 <= number <= 1_000_000):
        raise InputError(f"steps: a whole number of steps in 1 … 1000000 (0: the controller "
                         f"at its rate), got {value!r}")
    return int(number)


def _command_defaults() -> argparse.Namespace:
    """Every ``ik simulate`` option at its default, read from the command's own parser."""
    parser = argparse.ArgumentParser(add_help=False)
    ik_simulate.register(parser)
    return parser.parse_args([])


@dataclass
class Run:
    """One finished (or loaded) run: the result, its ``--json`` summary and the robot (None
    when a loaded run names a robot that is not a preset)."""

    result: SimResult
    summary: dict
    robot: Robot | None
    label: str = ""


class _Watched:
    """A solver that counts its steps for the progress bar and stops a cancelled run."""

    def __init__(self, solver, progress: Callable[[int], None], cancel: threading.Event):
        self._solver, self._progress, self._cancel = solver, progress, cancel
        self._k = 0

    def __getattr__(self, name: str):
        return getattr(self._solver, name)

    def reset(self, q0: np.ndarray) -> None:
        self._k = 0
        self._solver.reset(q0)

    def step(self, q: np.ndarray, dx: np.ndarray) -> np.ndarray:
        if self._cancel.is_set():
            raise Cancelled("the run was cancelled")
        self._k += 1
        if self._k % 64 == 0:
            self._progress(self._k)
        return self._solver.step(q, dx)


def cycles(form: SimForm) -> int:
    """Cycles the run will take (the steps of mode 1, else t_end · rate), for the progress
    bar."""
    steps = _steps(form.steps)
    return steps if steps else max(1, round(float(form.t_end) * float(form.rate)))


def run(form: SimForm, uploaded: Robot | None = None,
        progress: Callable[[int], None] = lambda k: None,
        cancel: threading.Event | None = None, uploaded_params: dict | None = None) -> Run:
    """Simulate what the form says, as ``ik simulate`` would; ``progress(k)`` is called every
    64 cycles, ``cancel`` stops the run (:class:`Cancelled`); ``uploaded_params``: the FIKM
    parameter set uploaded to the page (used when ``form.params`` is :data:`FILE`)."""
    robot = robot_of(form, uploaded)
    args = namespace(form, robot, uploaded_params)
    robot, solver, trajectory, q0, head = ik_simulate.prepare(args, robot)
    watched = _Watched(solver, progress, cancel or threading.Event())
    result = simulate(robot, watched, trajectory, q0, **ik_simulate.simulate_options(args))
    return Run(result, ik_simulate.summary(result, head), robot,
               f"{robot.name} / {form.method}")


def robot_from_upload(name: str, content: bytes) -> Robot:
    """A robot description (YAML or JSON, see :mod:`fuzzyarm.kinematics.description`, parsed
    in memory; or a URDF, its chain from the root to the only leaf link, read by yourdfpy
    from a private temporary folder removed at once) from an upload."""
    suffix = check_upload(name, content, ROBOT_SUFFIXES, MAX_TEXT_UPLOAD)
    text = text_of(name, content)
    if suffix == ".urdf":
        from fuzzyarm.kinematics import load_robot

        with tempfile.TemporaryDirectory(prefix="fuzzyarm-ui-") as folder:
            path = Path(folder) / "upload.urdf"
            path.write_text(text, encoding="utf-8")
            try:
                return load_robot(path)
            except FuzzyarmError as exc:
                raise InputError(f"{name}: {exc}".replace(str(path), name)) from None
    try:
        if suffix == ".json":
            import json

            data = json.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text)
    except RecursionError:
        raise InputError(f"{name}: lists or mappings nested too deeply") from None
    except ValueError as exc:  # json.JSONDecodeError, too many digits
        raise InputError(f"{name}: not valid JSON ({exc})") from None
    except Exception as exc:  # yaml.YAMLError and its relatives
        raise InputError(f"{name}: not valid YAML ({' '.join(str(exc).split())})") from None
    return robot_from_mapping(data, name)


def params_from_upload(name: str, content: bytes) -> dict:
    """The FIKM overrides of an uploaded parameter-set file (the JSON of ``--params FILE``,
    :mod:`fuzzyarm.ik.params`), parsed in memory and validated like the file."""
    from fuzzyarm.ik.params import params_from_text

    check_upload(name, content, (".json",), MAX_TEXT_UPLOAD)
    return params_from_text(text_of(name, content), name)


# ---- saved runs: the files of `ik simulate --save/--load` ------------------------------------
def load_run(path: Path) -> Run:
    """A run saved with ``ik simulate --save`` (or from the page): result and summary; the
    robot when it is a preset."""
    result = SimResult.load(path)
    robot = preset(result.robot_name) if result.robot_name in PRESETS else None
    return Run(result, ik_simulate.summary(result, ik_simulate.loaded_head(result)), robot,
               f"{Path(path).name}")


def load_run_upload(name: str, content: bytes) -> Run:
    """A saved run from an upload. ``SimResult.load`` reads files, so the bytes go through a
    private temporary folder (removed at once)."""
    suffix = check_upload(name, content, RUN_SUFFIXES, MAX_RUN_UPLOAD)
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-ui-") as folder:
        path = Path(folder) / f"upload{suffix}"
        path.write_bytes(content)
        run_ = load_run(path)
    run_.label = name
    return run_


def recorded(result: SimResult, every: int = 1,
             diagnostics: tuple[str, ...] | None = None) -> SimResult:
    """The record to save: every ``every``-th cycle (the last state always kept, each kept
    state with the command issued there) and only the ``diagnostics`` named (None: all)."""
    if not (isinstance(every, int) and every >= 1):
        raise InputError(f"decimation must be a whole number ≥ 1, got {every!r}")
    keep = None if diagnostics is None else set(diagnostics)
    diag = {k: v for k, v in result.diagnostics.items() if keep is None or k in keep}
    if every == 1:
        return replace(result, diagnostics=diag)
    n = len(result.t) - 1
    states = np.unique(np.append(np.arange(0, n + 1, every), n))
    commands = states[:-1]
    config = {**result.config, "decimation": every}
    return replace(result, t=result.t[states], x_ref=result.x_ref[states], x=result.x[states],
                   q=result.q[states], dx=result.dx[commands], dq=result.dq[commands],
                   diagnostics={k: v[commands] for k, v in diag.items()}, config=config)


def run_bytes(result: SimResult, suffix: str) -> bytes:
    """A result as the bytes of a ``--save`` file of type ``suffix`` (for a download)."""
    if suffix not in RUN_SUFFIXES:
        raise InputError(f"save a run as {', '.join(RUN_SUFFIXES)}, not {suffix!r}")
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-ui-") as folder:
        return result.save(Path(folder) / f"run{suffix}").read_bytes()


# ---- playback -----------------------------------------------------------------------------
@dataclass
class Playback:
    """Where the playback is: ``clock`` [s of simulated time], playing or paused, speed."""

    t: np.ndarray = field(default_factory=lambda: np.zeros(1))
    clock: float = 0.0
    playing: bool = False
    speed: float = 1.0

    @property
    def frame(self) -> int:
        """Index of the state shown (the last sample at or before the clock)."""
        return int(np.clip(np.searchsorted(self.t, self.clock + 1e-12, "right") - 1, 0,
                           len(self.t) - 1))

    @property
    def frames(self) -> int:
        return len(self.t)

    def seek(self, frame: int) -> None:
        """Show state ``frame`` (clipped to the run)."""
        self.clock = float(self.t[int(np.clip(frame, 0, len(self.t) - 1))])

    def tick(self, dt: float) -> bool:
        """Advance ``dt`` seconds of wall time; stops at the end. True if the frame moved."""
        if not self.playing:
            return False
        before = self.frame
        self.clock = min(self.clock + dt * self.speed, float(self.t[-1]))
        if self.clock >= self.t[-1]:
            self.playing = False
        return self.frame != before


def positions(result: SimResult) -> tuple[np.ndarray, np.ndarray]:
    """(tip, reference) positions (N+1, 3) [in]: the task's position rows, z = 0 for planar
    arms."""
    rows = list(result.position_rows)

    def pad(a: np.ndarray) -> np.ndarray:
        out = np.zeros((len(a), 3))
        out[:, :min(3, len(rows))] = a[:, rows[:3]]
        return out

    return pad(result.x), pad(result.x_ref)


def error_norm(result: SimResult) -> np.ndarray:
    """Position error ‖x_ref − x‖ (N+1,) [in]."""
    return np.linalg.norm(result.error, axis=1)


# ---- dragging points in the 3-D view ------------------------------------------------------
def q_reaching(robot: Robot, q: np.ndarray, point: np.ndarray, iterations: int = 300,
               tol: float = 1e-6) -> np.ndarray:
    """Joint angles [rad] near ``q`` whose tip is at ``point`` (the position rows [in]; other
    task rows held), by the library's damped least squares within the joint limits; towards
    the point as far as ``iterations`` steps go when it is beyond reach."""
    from fuzzyarm.ik import make_solver

    rows = list(robot.position_rows)
    goal = np.asarray(point, dtype=float)[:len(rows)]
    q = np.clip(np.array(q, dtype=float), robot.q_min, robot.q_max)
    hold = robot.fk(q)
    solver = make_solver("dls", robot)
    solver.reset(q.copy())
    step_max = 0.1 * robot.reach
    for _ in range(iterations):
        x = robot.fk(q)
        dx = hold - x
        dx[rows] = goal - x[rows]
        size = np.linalg.norm(dx[rows])
        if size < tol:
            break
        if size > step_max:
            dx *= step_max / size
        q = np.clip(q + solver.step(q.copy(), dx), robot.q_min, robot.q_max)
    return q


def vector_text(values) -> str:
    """Numbers as the comma list the fields take (4 decimals)."""
    return ", ".join(f"{float(v):.4g}" if abs(float(v)) >= 1e4 else f"{float(v):.4f}"
                     for v in values)
