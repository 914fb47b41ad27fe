"""The Simulate part of the workbench page (viser): the form, Run, playback, ghost, save/load.

The panel's fields become a :class:`fuzzyarm.ui.simulate.SimForm`; **Run** simulates in a
worker thread (one run at a time, with a progress bar and Cancel); the finished run plays
back in the 3-D view (the arm, its trail, the reference path and point) with play/pause, a
frame slider and a speed choice, beside an error plot and the metrics of ``ik simulate
--json``. **Keep as ghost** keeps the shown run as a grey arm that plays along with the next.
The start, via and target points can be dragged in the 3-D view. Bad input gives a
notification and leaves the page as it was.
"""

from __future__ import annotations

import math
import threading
import time
import traceback
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.ui import simulate as sim
from fuzzyarm.ui.files import inside, listed
from fuzzyarm.ui.page import notify, read_upload

SCALE = 0.0254
"""Scene units (metres) per inch."""
REFRESH_HZ = 30.0
"""Playback refresh rate [Hz]."""
METRICS = (("status", "status", "{}"), ("cycles", "cycles", "{}"),
           ("max_error", "max error [in]", "{:.4f}"),
           ("integral_error", "integral error [in·s]", "{:.4f}"),
           ("final_error", "final error [in]", "{:.4g}"),
           ("settling_time", "settling [s after t_set]", "{:.3f}"),
           ("max_path_deviation", "path deviation [in]", "{:.4f}"),
           ("max_time_lag", "time lag [s]", "{:.3f}"),
           ("oscillation", "oscillation", "{}"), ("step_us", "solver step [µs]", "{:.1f}"))
"""Metrics shown: summary key, label, format."""


def _quaternion_z_to(d: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of the shortest rotation taking +z onto ``d``: half the
    angle between them about z × d."""
    d = d / np.linalg.norm(d)
    half = 0.5 * math.acos(float(np.clip(d[2], -1.0, 1.0)))
    axis = np.array([-d[1], d[0], 0.0])
    size = np.linalg.norm(axis)
    if size < 1e-12:  # along ±z
        return (1.0, 0.0, 0.0, 0.0) if d[2] > 0 else (0.0, 1.0, 0.0, 0.0)
    x, y, z = math.sin(half) * axis / size
    return (math.cos(half), float(x), float(y), float(z))


class ArmDrawing:
    """An arm in the scene (links as cylinders, joints as spheres) with its tip trail."""

    def __init__(self, scene, prefix: str, color: tuple, opacity: float | None = None):
        self.scene, self.prefix, self.color, self.opacity = scene, prefix, color, opacity
        self._links: list = []
        self._joints: list = []
        self.robot = None
        self._trail = scene.add_line_segments(f"{prefix}/trail", np.zeros((1, 2, 3)), color,
                                              thickness=0.008, visible=False)

    def set_robot(self, robot) -> None:
        """Draw ``robot`` (None: no arm, the trail only); the nodes are rebuilt when its
        number of links differs."""
        def points(r) -> int:
            return 0 if r is None else len(r.joint_positions(r.q_home))

        if robot is not None and points(robot) == points(self.robot):
            self.robot = robot
            return
        for node in self._links + self._joints:
            node.remove()
        self._links, self._joints, self.robot = [], [], robot
        if robot is None:
            return
        for k in range(points(robot) - 1):
            self._links.append(self.scene.add_cylinder(
                f"{self.prefix}/link{k}", radius=0.025, height=1.0, color=self.color,
                opacity=self.opacity))
            self._joints.append(self.scene.add_icosphere(
                f"{self.prefix}/joint{k}", radius=0.04, color=(230, 160, 40) if
                self.opacity is None else self.color, opacity=self.opacity))

    def draw(self, q: np.ndarray) -> None:
        """Put the arm at joint angles ``q`` [rad]."""
        if self.robot is None:
            return
        points = self.robot.joint_positions(q) * SCALE
        for k, link in enumerate(self._links):
            d = points[k + 1] - points[k]
            length = float(np.linalg.norm(d))
            link.visible = length > 1e-6
            if length > 1e-6:
                link.position = tuple((points[k] + points[k + 1]) / 2)
                link.wxyz = _quaternion_z_to(d)
                link.scale = (1.0, 1.0, length)
            self._joints[k].position = tuple(points[k])

    def trail(self, tips: np.ndarray) -> None:
        """The tip's path so far (k, 3) [in]."""
        self._trail.visible = len(tips) > 1
        if len(tips) > 1:
            pts = tips * SCALE
            self._trail.points = np.stack([pts[:-1], pts[1:]], axis=1)

    def hide(self) -> None:
        self.set_robot(None)
        self._trail.visible = False


class SimulatePage:
    """The Simulate tab: built inside the current GUI container of ``server``."""

    def __init__(self, server, workdir: Path) -> None:
        self.server, self.workdir = server, Path(workdir)
        self.lock = threading.RLock()
        self.run: sim.Run | None = None
        self.ghost: sim.Run | None = None
        self.playback = sim.Playback()
        self.uploaded_robot = None
        self.uploaded_params: dict | None = None
        self.running = False
        self._cancel = threading.Event()
        self._worker: threading.Thread | None = None
        self._stop = threading.Event()
        self._build_panel()
        self._build_scene()
        self._preview()
        self._refresher = threading.Thread(target=self._refresh, name="ui-playback",
                                           daemon=True)
        self._refresher.start()

    # ---- building ---------------------------------------------------------------------------
    def _build_panel(self) -> None:
        gui, form = self.server.gui, sim.SimForm()
        with gui.add_folder("Robot and path"):
            self.robot = gui.add_dropdown("Robot", sim.ROBOTS, initial_value=form.robot)
            self.lengths = gui.add_text("Link lengths [in]", form.lengths,
                                        hint="planar arm, for Robot = link lengths")
            self.robot_file = gui.add_upload_button("Robot file (.yaml/.json/.urdf)",
                                                    icon="upload")
            self.trajectory = gui.add_dropdown("Trajectory", sim.TRAJECTORIES,
                                               initial_value=form.trajectory)
            self.interp = gui.add_dropdown("Interpolation", ("cartesian", "joint"),
                                           initial_value=form.interp)
            self.q0 = gui.add_text("q0 [rad]", "", hint="empty: the preset's demo or home pose")
            self.via = gui.add_text("via [in]", "", hint="ellipse3's intermediate point")
            self.target = gui.add_text("target [in]", "", hint="final position")
            self.target_q = gui.add_text("target q [rad]", "",
                                         hint="final joint angles (instead of target)")
            self.drag = gui.add_checkbox("Drag q0 / via / target in 3-D", False)
        with gui.add_folder("Solver and timing"):
            self.method = gui.add_dropdown("Method", sim.METHODS, initial_value=form.method)
            self.scheme = gui.add_dropdown("FIKM scheme", ("default", "1", "2", "3"),
                                           initial_value="default")
            from fuzzyarm.ik.params import available

            self.params = gui.add_dropdown("FIKM parameters", (*available(), sim.FILE),
                                           initial_value="spec")
            self.params_file = gui.add_upload_button("FIKM parameter file (.json)",
                                                     icon="upload")
            self.options = gui.add_text("Options", "", hint="KEY=VALUE; KEY=VALUE (e.g. "
                                                            "damping=0.5)")
            self.rate = gui.add_number("Rate [Hz]", form.rate, min=0.1, step=1.0)
            self.t_set = gui.add_number("t_set [s]", form.t_set, min=0.01, step=0.5)
            self.t_end = gui.add_number("t_end [s]", form.t_end, min=0.01, step=0.5)
            self.t_ramp = gui.add_number("t_ramp [s]", form.t_ramp, min=0.0, step=0.1,
                                         hint="ramps of the velocity profile, ≤ t_set/2")
            self.steps = gui.add_number("Steps (mode 1)", form.steps, min=0, step=1,
                                        hint="0: the controller at its rate until t_end")
            self.closed = gui.add_checkbox("Closed loop", form.closed_loop)
        self.run_button = gui.add_button("Run", color="green", icon="player-play")
        self.cancel_button = gui.add_button("Cancel", color="red", disabled=True)
        self.progress = gui.add_progress_bar(0.0, animated=False)
        self.status = gui.add_markdown("Press **Run** to simulate.")
        with gui.add_folder("Playback"):
            self.play = gui.add_button("Play / pause", icon="player-play")
            self.frame = gui.add_slider("Frame", 0, 1, 1, 0)
            self.speed = gui.add_dropdown("Speed", [f"{s:g}x" for s in sim.SPEEDS],
                                          initial_value="1x")
            self.now = gui.add_markdown("–")
            self.keep_ghost = gui.add_button("Keep as ghost")
            self.show_ghost = gui.add_checkbox("Show ghost", True)
        self.plot_folder = gui.add_folder("Position error")
        self.plot = None
        self._plot_series = 0
        self.metrics = gui.add_markdown("")
        with gui.add_folder("Record and save", expand_by_default=False):
            self.every = gui.add_number("Keep every k-th cycle", 1, min=1, step=1)
            self.diagnostics = gui.add_text("Diagnostics kept", "", hint="comma list; "
                                            "empty: all of them")
            self.format = gui.add_dropdown("Format", sim.RUN_SUFFIXES, initial_value=".csv")
            self.save_name = gui.add_text("File name", "run.csv")
            self.save_button = gui.add_button("Save in work folder", icon="device-floppy")
            self.download = gui.add_button("Download", icon="download")
            self.saved = gui.add_dropdown("Saved runs", self._saved_runs())
            self.load_button = gui.add_button("Load saved run")
            self.run_file = gui.add_upload_button("Upload a run", icon="upload")
        self.robot.on_update(self._on_robot)
        self.lengths.on_update(self._on_robot)
        self.robot_file.on_upload(self._on_robot_file)
        self.params_file.on_upload(self._on_params_file)
        for field in (self.q0, self.via, self.target):
            field.on_update(self._on_point_field)
        self.drag.on_update(lambda _: self._place_gizmos())
        self.run_button.on_click(self._on_run)
        self.cancel_button.on_click(lambda _: self._cancel.set())
        self.play.on_click(self._on_play)
        self.frame.on_update(self._on_frame)
        self.speed.on_update(self._on_speed)
        self.keep_ghost.on_click(self._on_keep_ghost)
        self.show_ghost.on_update(lambda _: self._draw())
        self.format.on_update(self._on_format)
        self.save_button.on_click(self._on_save)
        self.download.on_click(self._on_download)
        self.load_button.on_click(self._on_load)
        self.run_file.on_upload(self._on_run_file)

    def _build_scene(self) -> None:
        scene = self.server.scene
        scene.add_grid("/sim/floor", width=5.0, height=5.0, cell_size=0.25,
                       position=(0.0, 0.0, -0.01))
        self.arm = ArmDrawing(scene, "/sim/arm", (70, 130, 200))
        self.ghost_arm = ArmDrawing(scene, "/sim/ghost", (150, 150, 150), opacity=0.35)
        self._reference = scene.add_line_segments("/sim/reference", np.zeros((1, 2, 3)),
                                                  (240, 150, 40), thickness=0.006,
                                                  visible=False)
        self._ref_point = scene.add_icosphere("/sim/reference_point", radius=0.03,
                                              color=(240, 120, 20), visible=False)
        self._gizmos = {}
        for name in ("q0", "via", "target"):
            gizmo = scene.add_transform_controls(f"/sim/drag/{name}", scale=0.3,
                                                 disable_rotations=True, visible=False)
            gizmo.on_update(lambda event, name=name: self._on_gizmo(event, name))
            self._gizmos[name] = gizmo
            scene.add_label(f"/sim/drag/{name}/label", name, visible=True)

    # ---- the form ---------------------------------------------------------------------------
    def form(self) -> sim.SimForm:
        """The panel's current values."""
        scheme = self.scheme.value
        return sim.SimForm(
            robot=self.robot.value, lengths=self.lengths.value,
            trajectory=self.trajectory.value, interp=self.interp.value, q0=self.q0.value,
            via=self.via.value, target=self.target.value, target_q=self.target_q.value,
            method=self.method.value, scheme=None if scheme == "default" else int(scheme),
            options=self.options.value, params=self.params.value,
            rate=float(self.rate.value), t_set=float(self.t_set.value),
            t_end=float(self.t_end.value), t_ramp=float(self.t_ramp.value),
            steps=self.steps.value, closed_loop=bool(self.closed.value))

    def _robot(self):
        return sim.robot_of(self.form(), self.uploaded_robot)

    def _on_robot(self, event) -> None:
        try:
            self._preview()
        except FuzzyarmError as exc:
            notify(event.client, "Robot", str(exc))

    def _on_robot_file(self, event) -> None:
        robot = read_upload(event, sim.robot_from_upload, "Robot file")
        if robot is None:
            return
        with self.lock:
            self.uploaded_robot = robot
        self.robot.value = sim.FILE
        notify(event.client, "Robot loaded", f"{robot.name}: {robot.n} joints", "green")
        self._preview()

    def _on_params_file(self, event) -> None:
        params = read_upload(event, sim.params_from_upload, "FIKM parameter file")
        if params is None:
            return
        with self.lock:
            self.uploaded_params = params
        self.params.value = sim.FILE
        shown = ", ".join(f"{k}={v}" for k, v in params.items()) or "no overrides"
        notify(event.client, "FIKM parameters loaded", shown, "green")

    def _preview(self) -> None:
        """Without a run to show: the arm at the form's start pose and the drag handles."""
        with self.lock:
            if self.run is not None:
                return
            robot = self._robot()
            q0 = self._start_q(robot)
            with self.server.atomic():
                self.arm.set_robot(robot)
                self.arm.draw(q0)
        self._place_gizmos()

    def _start_q(self, robot) -> np.ndarray:
        """The form's q0 for ``robot`` (the preset's demo pose or home when empty)."""
        from fuzzyarm.cli._util import parse_vector
        from fuzzyarm.cli.ik_simulate import DEMOS

        if self.q0.value.strip():
            q = np.array(parse_vector(self.q0.value, "q0"))
            if q.shape == (robot.n,):
                return q
            raise InputError(f"q0: robot {robot.name!r} has {robot.n} joints, got {q.size}")
        return np.asarray(DEMOS.get(self.robot.value, {}).get("q0", robot.q_home), float)

    def _on_point_field(self, event) -> None:
        if event.client_id is None:
            return
        try:
            self._preview()
        except FuzzyarmError as exc:
            notify(event.client, "Start pose", str(exc))

    # ---- dragging -----------------------------------------------------------------------------
    def _point_of(self, name: str, robot, q0: np.ndarray) -> np.ndarray | None:
        """Where a drag handle sits [in] (3,): the start tip, or the typed via/target point
        (the demo's when empty)."""
        from fuzzyarm.cli._util import parse_vector
        from fuzzyarm.cli.ik_simulate import DEMOS

        rows = list(robot.position_rows)
        if name == "q0":
            values = robot.fk(q0)[rows]
        else:
            text = getattr(self, name).value.strip()
            demo = DEMOS.get(self.robot.value, {}).get(name)
            if text:
                values = parse_vector(text, name)
            elif demo is not None:
                values = demo
            else:
                values = robot.fk(q0)[rows]
        out = np.zeros(3)
        values = np.asarray(values, float)[:3]
        out[:min(3, len(values))] = values[:3]
        return out

    def _place_gizmos(self) -> None:
        """Show the drag handles (when asked) at the start tip, via and target."""
        try:
            robot = self._robot()
            q0 = self._start_q(robot)
        except FuzzyarmError:
            return
        planar = len(robot.position_rows) == 2
        with self.server.atomic():
            for name, gizmo in self._gizmos.items():
                show = bool(self.drag.value)
                point = self._point_of(name, robot, q0) if show else None
                gizmo.visible = show and point is not None
                if point is not None:
                    gizmo.active_axes = (True, True, not planar)
                    gizmo.position = tuple(point * SCALE)

    def _on_gizmo(self, event, name: str) -> None:
        if event.client_id is None:
            return
        point = np.asarray(event.target.position, dtype=float) / SCALE
        try:
            robot = self._robot()
            values = point[:len(robot.position_rows)]
            if name == "q0":
                q = sim.q_reaching(robot, self._start_q(robot), values)
                self.q0.value = sim.vector_text(q)
                with self.lock:
                    if self.run is None:
                        self.arm.draw(q)
            else:
                getattr(self, name).value = sim.vector_text(values)
        except FuzzyarmError as exc:
            notify(event.client, "Drag", str(exc))

    # ---- running ------------------------------------------------------------------------------
    def _on_run(self, event) -> None:
        with self.lock:
            if self.running:
                notify(event.client, "Busy", "a run is going; Cancel it or wait", "yellow")
                return
            try:
                form = self.form()
                total = sim.cycles(form)
            except (FuzzyarmError, TypeError, ValueError) as exc:
                notify(event.client, "Run", str(exc))
                return
            self.running = True
            self._cancel.clear()
        self.run_button.disabled = True
        self.cancel_button.disabled = False
        self.progress.value = 0.0
        self.status.content = f"running {total} cycles …"
        self._worker = threading.Thread(target=self._work, args=(form, total, event.client),
                                        name="ui-run", daemon=True)
        self._worker.start()

    def _work(self, form: sim.SimForm, total: int, client) -> None:
        shown = [0]

        def progress(k: int) -> None:  # one message per percent, however long the run
            percent = min(100, 100 * k // total)
            if percent != shown[0]:
                shown[0] = percent
                self.progress.value = float(percent)

        try:
            result = sim.run(form, self.uploaded_robot, progress, self._cancel,
                             self.uploaded_params)
        except sim.Cancelled:
            self.status.content = "cancelled; the previous run is still shown"
            notify(client, "Run", "cancelled", "yellow")
        except FuzzyarmError as exc:
            self.status.content = f"not run: {exc}"
            notify(client, "Run failed", str(exc))
        except Exception as exc:  # a bug must not take the page down
            traceback.print_exc()
            self.status.content = f"internal error: {type(exc).__name__}: {exc}"
            notify(client, "Internal error", f"{type(exc).__name__}: {exc}")
        else:
            self.show(result)
            self.status.content = (f"**{result.label}**: {result.summary['cycles']} cycles, "
                                   f"status `{result.summary['status']}`")
        finally:
            with self.lock:
                self.running = False
            self.progress.value = 100.0
            self.run_button.disabled = False
            self.cancel_button.disabled = True

    def wait(self, timeout: float | None = None) -> None:
        """Wait for the current run (tests)."""
        worker = self._worker
        if worker is not None:
            worker.join(timeout)

    # ---- showing a run -------------------------------------------------------------------------
    def show(self, run: sim.Run) -> None:
        """Make ``run`` the one played back (its robot's arm, path, plot and metrics)."""
        with self.lock:
            self.run = run
            self.playback = sim.Playback(t=run.result.t, speed=self.playback.speed)
            tips, reference = sim.positions(run.result)
            self._tips, self._reference_points = tips, reference
            with self.server.atomic():
                self.arm.set_robot(run.robot)
                pts = reference * SCALE
                self._reference.points = np.stack([pts[:-1], pts[1:]], axis=1)
                self._reference.visible = True
                self._ref_point.visible = True
                self.frame.max = max(1, self.playback.frames - 1)
                self.frame.value = 0
                for gizmo in self._gizmos.values():
                    gizmo.visible = False
                self.drag.value = False
            self.save_name.value = f"run{self.format.value}"
            self.diagnostics.value = ", ".join(run.result.diagnostics)
            self._plot()
            self._metrics()
            self._draw()

    def _plot(self) -> None:
        """The error plot of the run (and of the ghost, held at its last value after its
        end), rebuilt when the number of curves changes (uPlot cannot draw a NaN curve)."""
        import viser

        run, ghost = self.run, self.ghost
        t = run.result.t
        data = [t, sim.error_norm(run.result)]
        series = [viser.uplot.Series(label="t [s]"),
                  viser.uplot.Series(label="error [in]", stroke="red", width=2)]
        if ghost is not None:
            ghost_error = sim.error_norm(ghost.result)
            data.append(np.interp(t, ghost.result.t, ghost_error))
            series.append(viser.uplot.Series(label=f"ghost: {ghost.label}", stroke="gray",
                                             width=1.5))
        if self.plot is not None and self._plot_series == len(series):
            self.plot.data = tuple(data)
            return
        if self.plot is not None:
            self.plot.remove()
        with self.plot_folder:
            self.plot = self.server.gui.add_uplot(
                tuple(data), tuple(series), aspect=1.8,
                scales={"x": viser.uplot.Scale(time=False, auto=True),
                        "y": viser.uplot.Scale(auto=True)})
        self._plot_series = len(series)

    def _metrics(self) -> None:
        columns = [("this run", self.run)] + ([("ghost", self.ghost)] if self.ghost else [])
        head = "| metric | " + " | ".join(name for name, _ in columns) + " |"
        lines = [head, "|---" * (len(columns) + 1) + "|"]
        for key, label, fmt in METRICS:
            cells = []
            for _, run in columns:
                value = run.summary.get(key)
                cells.append("–" if value is None or value == "" else fmt.format(value))
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
        self.metrics.content = "\n".join(lines)

    def _draw(self) -> None:
        """Draw the playback's frame: arm, trail, reference point, ghost, readout."""
        with self.lock:
            run = self.run
            if run is None:
                return
            k = self.playback.frame
            result = run.result
            with self.server.atomic():
                self.arm.draw(result.q[k])
                self.arm.trail(self._tips[:k + 1])
                self._ref_point.position = tuple(self._reference_points[k] * SCALE)
                ghost = self.ghost if self.show_ghost.value else None
                if ghost is None:
                    self.ghost_arm.hide()
                else:
                    j = int(np.clip(np.searchsorted(ghost.result.t, result.t[k] + 1e-12,
                                                    "right") - 1, 0, len(ghost.result.t) - 1))
                    self.ghost_arm.set_robot(ghost.robot)
                    self.ghost_arm.draw(ghost.result.q[j])
                    self.ghost_arm.trail(sim.positions(ghost.result)[0][:j + 1])
            error = float(np.linalg.norm(result.error[k]))
            self.now.content = (f"t = {result.t[k]:.3f} s (frame {k} of "
                                f"{len(result.t) - 1}), error {error:.4f} in")

    def _refresh(self) -> None:
        period = 1.0 / REFRESH_HZ
        last = time.monotonic()
        while not self._stop.wait(period):
            now = time.monotonic()
            with self.lock:
                moved = self.run is not None and self.playback.tick(now - last)
                frame = self.playback.frame
            last = now
            if moved:
                self.frame.value = frame
                self._draw()

    def close(self) -> None:
        self._cancel.set()
        self._stop.set()

    # ---- playback controls ----------------------------------------------------------------------
    def _on_play(self, event) -> None:
        with self.lock:
            if self.run is None:
                notify(event.client, "Playback", "run or load a simulation first", "yellow")
                return
            pb = self.playback
            if not pb.playing and pb.frame >= pb.frames - 1:
                pb.seek(0)
            pb.playing = not pb.playing

    def _on_frame(self, event) -> None:
        if event.client_id is None:  # the playback moving the slider
            return
        with self.lock:
            if self.run is None:
                return
            self.playback.playing = False
            self.playback.seek(int(self.frame.value))
        self._draw()

    def _on_speed(self, _event) -> None:
        with self.lock:
            self.playback.speed = float(self.speed.value.rstrip("x"))

    def _on_keep_ghost(self, event) -> None:
        with self.lock:
            if self.run is None:
                notify(event.client, "Ghost", "run or load a simulation first", "yellow")
                return
            self.ghost = self.run
        notify(event.client, "Ghost", f"{self.ghost.label} kept; run another to compare",
               "green")
        self._plot()
        self._metrics()
        self._draw()

    # ---- saving and loading ---------------------------------------------------------------------
    def _saved_runs(self) -> list[str]:
        return listed(self.workdir, sim.RUN_SUFFIXES) or ["(none)"]

    def _on_format(self, _event) -> None:
        stem = Path(self.save_name.value).stem or "run"
        self.save_name.value = f"{stem}{self.format.value}"

    def _record(self, client):
        """The run to save, as recorded (decimation and diagnostics), or None after a
        notification."""
        if self.run is None:
            notify(client, "Save", "run or load a simulation first", "yellow")
            return None
        try:
            every = int(self.every.value)
            if every != self.every.value:
                raise InputError("keep every k-th cycle: a whole number")
            names = tuple(n.strip() for n in self.diagnostics.value.split(",") if n.strip())
            unknown = sorted(set(names) - set(self.run.result.diagnostics))
            if unknown:
                raise InputError(f"unknown diagnostics {unknown}; this run has "
                                 f"{', '.join(self.run.result.diagnostics)}")
            return sim.recorded(self.run.result, every, names or None)
        except (FuzzyarmError, TypeError, ValueError) as exc:
            notify(client, "Save", str(exc))
            return None

    def _on_save(self, event) -> None:
        record = self._record(event.client)
        if record is None:
            return
        try:
            path = inside(self.workdir, self.save_name.value, sim.RUN_SUFFIXES)
            record.save(path)
        except FuzzyarmError as exc:
            notify(event.client, "Save", str(exc))
            return
        except OSError as exc:
            notify(event.client, "Save", f"cannot write {self.save_name.value} "
                                         f"({exc.strerror})")
            return
        self.saved.options = self._saved_runs()
        notify(event.client, "Saved", f"{path.name} in the work folder "
                                      f"({len(record.t) - 1} cycles)", "green")

    def _on_download(self, event) -> None:
        record = self._record(event.client)
        if record is None:
            return
        name = Path(self.save_name.value).name or "run.csv"
        suffix = Path(name).suffix.lower()
        try:
            event.client.send_file_download(name, sim.run_bytes(record, suffix))
        except FuzzyarmError as exc:
            notify(event.client, "Download", str(exc))

    def _on_load(self, event) -> None:
        self.saved.options = self._saved_runs()
        try:
            path = inside(self.workdir, self.saved.value, sim.RUN_SUFFIXES)
            run = sim.load_run(path)
        except FuzzyarmError as exc:
            notify(event.client, "Load", str(exc))
            return
        self._loaded(run, event.client)

    def _on_run_file(self, event) -> None:
        run = read_upload(event, sim.load_run_upload, "Run file")
        if run is not None:
            self._loaded(run, event.client)

    def _loaded(self, run: sim.Run, client) -> None:
        self.show(run)
        self.status.content = (f"loaded **{run.label}**: {run.summary['cycles']} cycles"
                               + ("" if run.robot is not None else
                                  f" (robot {run.result.robot_name!r} is not a preset: "
                                  "the tip path only)"))
        notify(client, "Loaded", run.label, "green")
