"""The teleoperation page: drive the simulated SM² from a browser (viser), the only module
that imports viser (optional dependency group ``ui``).

``serve(config)`` starts a viser server on ``host``:``port`` (127.0.0.1 and a free port by
default), prints the address and runs the real-time loop until Ctrl-C or ``duration``. The
page shows the arm drawn from its kinematics (links as cylinders, joints, both grippers, the
truss node it is attached to; the planar mode in its vertical plane), the target as a
transform gizmo (the bird's 5 DOF: β locked; in-plane axes only for planar arms; with the bird
or a replay the gizmo shows the emulated target and cannot be dragged), trails of the tip and
the target, and a panel: method and scheme, loop rate, arm kind, live readouts (achieved
rate, compute p50/p99, error, ρ and the oscillation flag, watchdog and limit state, status),
a plot of the tracking error, E-STOP (latched), RESET, HOME and numeric target fields. With the
operator front end (``--clutch``/``--deadman``, or a SpaceMouse or gamepad) the panel has
CLUTCH and DEADMAN checkboxes (held while ticked, pressing the configured button's name, on
top of the device's own buttons) and shows the operator's state and glitch count.

The scene is refreshed by its own thread at about 30 Hz, each refresh one atomic update,
independent of the loop's rate. Target updates arrive from viser's callback threads and go
through :class:`BrowserTarget`, a lock-protected latest slot ordered by time; malformed or
non-finite poses are rejected and poses beyond reach clamped, with a notification. The
target counts as fresh while its driving client is connected: losing the last client trips
the watchdog (the arm holds). Several clients may watch; the first one connected drives.
"""

from __future__ import annotations

import math
import socket
import threading
import time
from collections import deque

import numpy as np

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import require
from fuzzyarm.plants.arms import have_mujoco
from fuzzyarm.teleop.inputs import Sample
from fuzzyarm.teleop.session import SessionConfig, build_loop, geometry, session_arm, session_ik

SCENE_SCALE = 0.0254
"""Scene units (metres) per inch."""
REFRESH_HZ = 30.0
"""Scene refresh rate of the page [Hz]; readouts and the plot update at a fifth of it."""
TRAIL = 300
"""Points in the tip and target trails."""
PLOT_SECONDS = 10.0
NOTICE_SECONDS = 4.0
"""s a notice stays on screen (the same notice is not repeated meanwhile)."""
METHODS = {"FIKM scheme 1": ("fikm", 1), "FIKM scheme 2": ("fikm", 2),
           "FIKM scheme 3": ("fikm", 3), "DLS": ("dls", None), "pinv": ("pinv", None)}


def _viser():
    return require("viser", "ui", "the browser page")


class BrowserTarget:
    """The page's target pose (robot frame, ``POSE_FIELDS``) as an input source.

    ``set(pose, stamp)`` from any thread keeps the pose with the newest stamp; ``latest(now)``
    returns it stamped ``now`` while a driving client is connected, stamped when the last one
    left afterwards (so the loop's watchdog trips after its timeout), and nothing before the
    first client came.
    """

    period = 0.05

    def __init__(self, pose: np.ndarray) -> None:
        self._lock = threading.Lock()
        self._pose = np.array(pose, dtype=float)
        self._stamp = -math.inf
        self._seq = 1
        self._clock = None
        self._connected = self._ever = False
        self._left = 0.0

    def start(self, clock) -> None:
        self._clock = clock

    def _now(self) -> float:
        return self._clock.now() if self._clock is not None else 0.0

    def set(self, pose, stamp: float) -> bool:
        """Offer a pose; False (ignored) if a newer one is held."""
        with self._lock:
            if stamp < self._stamp:
                return False
            self._pose, self._stamp = np.array(pose, dtype=float), stamp
            self._seq += 1
            return True

    @property
    def pose(self) -> np.ndarray:
        with self._lock:
            return self._pose.copy()

    def connected(self, yes: bool) -> None:
        with self._lock:
            if self._connected and not yes:
                self._left = self._now()
            self._connected = yes
            self._ever |= yes

    def latest(self, now: float) -> Sample | None:
        with self._lock:
            if not self._ever:
                return None
            return Sample(now if self._connected else self._left, self._pose, self._seq)


def _free_port(host: str) -> int:
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def _quaternion_z_to(d: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) turning +z onto the direction ``d``."""
    d = d / np.linalg.norm(d)
    w = 1.0 + d[2]
    if w < 1e-9:  # d = -z
        return (0.0, 1.0, 0.0, 0.0)
    q = np.array([w, -d[1], d[0], 0.0])
    return tuple(q / np.linalg.norm(q))


def _pitch_roll(wxyz) -> tuple[float, float]:
    """(pitch about y, roll about x) [rad] of R = Ry(pitch)·Rx(roll) closest to wxyz."""
    w, x, y, z = wxyz
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    return math.atan2(-R[2, 0], R[0, 0]), math.atan2(-R[1, 2], R[1, 1])


def _wxyz(pitch: float, roll: float) -> tuple[float, float, float, float]:
    """Quaternion of Ry(pitch)·Rx(roll)."""
    cp, sp, cr, sr = math.cos(pitch / 2), math.sin(pitch / 2), math.cos(roll / 2), \
        math.sin(roll / 2)
    return (cp * cr, cp * sr, sp * cr, -sp * sr)


class TeleopPage:
    """A viser server, the scene, the panel and the loop of one browser session."""

    def __init__(self, config: SessionConfig, host: str = "127.0.0.1",
                 port: int | None = None) -> None:
        viser = _viser()
        if port is not None and not (isinstance(port, int) and 0 < port < 65536):
            raise InputError(f"`port` must be 1 … 65535, got {port!r}")
        self.config = config.with_(realtime=True)
        self.host, self.port = host, _free_port(host) if port is None else port
        robot, task_map, q0 = geometry(self.config)
        self._home_pose = task_map.pose(robot.fk(q0))
        self.source = BrowserTarget(self._home_pose) if self.config.input == "browser" else None
        self.loop = build_loop(self.config, source=self.source)
        self.robot, self.task_map = self.loop.robot, self.loop.task_map
        try:
            self.server = viser.ViserServer(host=host, port=self.port, verbose=False)
        except OSError as exc:
            raise InputError(f"cannot listen on {host}:{self.port} ({exc.strerror})") from None
        self._viser = viser
        self._driver: int | None = None
        self._placed: tuple | None = None  # where the page last put the gizmo (scene units)
        self._clients: list[int] = []
        self._notified: dict[tuple, float] = {}
        self._stop = threading.Event()
        self._tip_trail: deque = deque(maxlen=TRAIL)
        self._target_trail: deque = deque(maxlen=TRAIL)
        self.server.scene.set_up_direction("+z")
        self._build_scene()
        self._build_panel()
        self.server.on_client_connect(self._on_connect)
        self.server.on_client_disconnect(self._on_disconnect)

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}"

    # ---- geometry ---------------------------------------------------------------------------
    def _points(self, q: np.ndarray) -> np.ndarray:
        """Joint origins and the TCP (n+1, 3) in scene units; planar arms in their plane."""
        p = self.robot.joint_positions(q)
        if self.task_map.kind == "planar":
            p = np.array([self.task_map.point(xy) for xy in p[:, :2]])
        return p * SCENE_SCALE

    def _scene_point(self, x_task: np.ndarray) -> np.ndarray:
        return self.task_map.point(x_task) * SCENE_SCALE

    def _build_scene(self) -> None:
        scene = self.server.scene
        reach = self.task_map.outer * SCENE_SCALE
        scene.add_grid("/floor", width=2.5 * reach, height=2.5 * reach, cell_size=0.25,
                       position=(0.0, 0.0, -0.6 * reach))
        node = 0.3  # a truss node with its struts, the node gripper attached to it
        struts = []
        for a in (-1, 1):
            for b in (-1, 1):
                struts += [[(a * node, b * node, -node), (a * node, b * node, -3 * node)],
                           [(a * node, -node, -node), (a * node, node, -node)],
                           [(-node, a * node, -3 * node), (node, a * node, -3 * node)]]
        scene.add_line_segments("/truss", np.array(struts) * 0.5, (150, 150, 160),
                                thickness=0.01)
        scene.add_box("/node_gripper", color=(90, 90, 100), dimensions=(0.12, 0.12, 0.08),
                      position=(0.0, 0.0, -0.04))
        points = self._points(self.loop.q0)
        self._links = []
        for k in range(len(points) - 1):
            length = float(np.linalg.norm(points[k + 1] - points[k]))
            self._links.append(scene.add_cylinder(
                f"/arm/link{k}", radius=0.025 if length > 0.3 else 0.035,
                height=max(length, 1e-3), color=(70, 130, 200), visible=length > 1e-6))
        self._joints = [scene.add_icosphere(f"/arm/joint{k}", radius=0.045,
                                            color=(230, 160, 40))
                        for k in range(len(points) - 1)]
        self._gripper = scene.add_box("/arm/part_gripper", color=(60, 60, 60),
                                      dimensions=(0.06, 0.1, 0.06))
        self._true_tip = scene.add_icosphere("/arm/true_tip", radius=0.02,
                                             color=(200, 40, 40))
        self._tip_line = scene.add_line_segments("/trail/tip", np.zeros((1, 2, 3)),
                                                 (50, 110, 220), thickness=0.006)
        self._target_line = scene.add_line_segments("/trail/target", np.zeros((1, 2, 3)),
                                                    (240, 150, 40), thickness=0.006)
        start = tuple(self._scene_point(self.task_map.task(self._home_pose)))
        self._target = scene.add_frame("/target_frame", axes_length=0.12, axes_radius=0.006,
                                       position=start)
        self._gizmo = None
        if self.source is not None:  # the operator's gizmo (the bird's 5 DOF)
            planar = self.task_map.kind == "planar"
            self._gizmo = scene.add_transform_controls(
                "/target", scale=0.25, position=start, translation_limits=((-reach, reach),) * 3,
                active_axes=(True, False, True) if planar else (True, True, True),
                disable_sliders=planar, disable_rotations=self.task_map.kind != "pose",
                rotation_limits=((-1000.0, 1000.0), (-1000.0, 1000.0), (0.0, 0.0)))
            self._gizmo.on_update(self._on_gizmo)
        self._draw_arm(self.loop.q0, None)

    def _build_panel(self) -> None:
        gui = self.server.gui
        gui.add_markdown(f"**fuzzyarm teleoperation** — {self.robot.name}, input "
                         f"{self.config.input}")
        initial = next((k for k, v in METHODS.items()
                        if v == (self.config.method, self.config.scheme
                                 if self.config.method == "fikm" else None)), None)
        options = list(METHODS) if initial is not None else [
            f"{self.config.method}", *METHODS]
        self.method = gui.add_dropdown("Method", options, initial_value=initial or options[0])
        self.method.on_update(self._on_method)
        self.rate = gui.add_number("Loop rate [Hz]", self.loop.rate, min=1.0, max=2000.0,
                                   step=1.0)
        self.rate.on_update(self._on_rate)
        arms = ["kinematic", "mujoco"] if have_mujoco() else ["kinematic"]
        self.arm = gui.add_dropdown("Arm", arms, initial_value=self.config.arm)
        self.arm.on_update(self._on_arm)
        self.estop = gui.add_button("E-STOP", color="red")
        self.estop.on_click(lambda _: self.loop.estop())
        self.reset = gui.add_button("RESET", color="green")
        self.reset.on_click(lambda _: self.loop.reset())
        self.home = gui.add_button("HOME")
        self.home.on_click(self._on_home)
        self.operator_buttons = {}
        operator = getattr(self.loop.source, "config", None)
        for role in ("clutch", "deadman"):
            name = getattr(operator, role, None)
            if name is not None and hasattr(self.loop.source, "buttons"):
                box = gui.add_checkbox(f"{role.upper()} ({name})", initial_value=False)
                box.on_update(self._on_operator_button(name, box))
                self.operator_buttons[role] = box
        with gui.add_folder("Target (robot frame)"):
            self.fields = [gui.add_number(label, float(v), step=0.01) for label, v in zip(
                ("x [in]", "y [in]", "z [in]", "α [rad]", "γ [rad]"), self._home_pose,
                strict=True)]
        for k, f in enumerate(self.fields):
            f.on_update(self._on_field)
            f.disabled = self.source is None or (k >= 3 and self.task_map.kind != "pose")
        with gui.add_folder("Status"):
            self.readout = gui.add_markdown("starting …")
            viser = self._viser
            self.plot = gui.add_uplot(
                (np.zeros(2), np.zeros(2)),
                (viser.uplot.Series(label="t [s]"),
                 viser.uplot.Series(label="error [in]", stroke="red", width=2)),
                title="tracking error", aspect=2.0,
                scales={"x": viser.uplot.Scale(time=False, auto=True),
                        "y": viser.uplot.Scale(auto=True)})

    # ---- callbacks (viser's threads) --------------------------------------------------------
    def _on_connect(self, client) -> None:
        self._clients.append(client.client_id)
        if self._driver is None:
            self._driver = client.client_id
            if self.source is not None:
                self.source.connected(True)
        client.camera.position = (1.6, -2.6, 1.3)
        client.camera.look_at = (1.0, 0.0, 0.0)

    def _on_disconnect(self, client) -> None:
        if client.client_id in self._clients:
            self._clients.remove(client.client_id)
        if client.client_id == self._driver:
            self._driver = self._clients[0] if self._clients else None
            if self.source is not None and self._driver is None:
                self.source.connected(False)

    def _notify(self, client, title: str, body: str) -> None:
        """A notice to ``client``; the same one again within its 4 s on screen is not repeated
        (a drag beyond reach sends dozens of clamped targets a second)."""
        if client is None:
            return
        now, key = time.monotonic(), (client.client_id, title, body)
        if now - self._notified.get(key, -math.inf) < NOTICE_SECONDS:
            return
        self._notified[key] = now
        client.add_notification(title, body, auto_close_seconds=NOTICE_SECONDS, color="yellow")

    def _offer(self, pose: np.ndarray, client, stamp: float) -> bool:
        """Validate a pose from the page (robot frame) and hand it to the loop; True if
        taken (clamped onto the workspace when beyond reach)."""
        if not np.all(np.isfinite(pose)):
            self._notify(client, "Target rejected", "the pose is not finite")
            return False
        x, clamped = self.task_map.clamp(self.task_map.task(pose))
        if clamped:
            self._notify(client, "Target clamped", "beyond reach: moved onto the workspace")
            pose = np.concatenate([self.task_map.pose(x)[:3], pose[3:]])
        return self.source.set(pose, stamp)

    async def _on_gizmo(self, event) -> None:
        # async callbacks run in arrival order on viser's event loop (no await inside)
        if event.client_id != self._driver:
            self._notify(event.client, "Watching", "another client is driving")
            return
        gizmo = event.target
        if self._placed is not None and np.allclose(gizmo.position, self._placed, atol=1e-9):
            return  # the client confirming where the page put the gizmo, not a drag
        position = np.asarray(gizmo.position, dtype=float) / SCENE_SCALE
        pose = self.source.pose
        pose[:3] = position
        if self.task_map.kind == "planar":
            pose[:3] = self.task_map.point(self.task_map.plane(position))
        elif self.task_map.kind == "pose":
            pitch, roll = _pitch_roll(gizmo.wxyz)
            pose[3] = self._home_pose[3] - pitch
            pose[4] = self._home_pose[4] + roll
        if self._offer(pose, event.client, gizmo.update_timestamp):
            self._sync_fields(self.source.pose)

    async def _on_field(self, event) -> None:
        if event.client_id is None or self.source is None:  # our own assignment
            return
        if event.client_id != self._driver:
            self._notify(event.client, "Watching", "another client is driving")
            return
        pose = self.source.pose  # only this field's coordinate changes
        try:
            pose[self.fields.index(event.target)] = float(event.target.value)
        except (TypeError, ValueError):
            self._notify(event.client, "Target rejected", "not a number")
            return
        if self._offer(pose, event.client, time.time()):
            self._place_gizmo(self.source.pose)

    def _on_home(self, _event) -> None:
        self.loop.home()
        if self.source is not None and self.source.set(self._home_pose, time.time()):
            self._sync_fields(self._home_pose)
            self._place_gizmo(self._home_pose)
            self._gizmo.wxyz = (1.0, 0.0, 0.0, 0.0)

    def _place_gizmo(self, pose: np.ndarray) -> None:
        """Move the gizmo to a robot-frame pose set from the page's fields or HOME."""
        if self._gizmo is not None:
            self._placed = tuple(self._scene_point(self.task_map.task(pose)))
            self._gizmo.position = self._placed

    def _on_operator_button(self, name: str, box):
        """The callback of a CLUTCH/DEADMAN checkbox: held while ticked."""
        def update(_event) -> None:
            buttons = self.loop.source.buttons
            (buttons.press if box.value else buttons.release)(name)
        return update

    def _on_method(self, event) -> None:
        if self.method.value not in METHODS:
            return
        method, scheme = METHODS[self.method.value]
        try:
            config = self.config.with_(method=method, scheme=scheme)
            self.loop.set_solver(session_ik(config, self.robot))  # with its IK substeps
            self.config = config
        except InputError as exc:
            self._notify(event.client, "Method", str(exc))

    def _on_rate(self, event) -> None:
        try:
            rate = float(self.rate.value)
            self.loop.set_rate(rate)
            self.config = self.config.with_(rate=rate)
            if self.config.ik_rate is not None:  # N substeps = ceil(ik_rate / rate)
                self.loop.set_solver(session_ik(self.config, self.robot))
        except (InputError, TypeError, ValueError) as exc:
            self._notify(event.client, "Loop rate", str(exc))

    def _on_arm(self, event) -> None:
        try:
            self.loop.set_arm(session_arm(self.config.with_(arm=self.arm.value), self.robot))
        except InputError as exc:
            self._notify(event.client, "Arm", str(exc))

    # ---- the refresh thread -----------------------------------------------------------------
    def _draw_arm(self, q: np.ndarray, snap: dict | None) -> None:
        points = self._points(q)
        for k, link in enumerate(self._links):
            d = points[k + 1] - points[k]
            if np.linalg.norm(d) > 1e-6:
                link.position = tuple((points[k] + points[k + 1]) / 2)
                link.wxyz = _quaternion_z_to(d)
            self._joints[k].position = tuple(points[k])
        self._gripper.position = tuple(points[-1])
        tip = snap.get("tip") if snap else None
        self._true_tip.visible = tip is not None
        if tip is not None:
            self._true_tip.position = tuple(self._scene_point(self.task_map.position(tip)))

    def _refresh(self) -> None:
        period, k = 1.0 / REFRESH_HZ, 0
        while not self._stop.wait(period):
            snap = self.loop.snapshot()
            if "q" not in snap:
                continue
            k += 1
            with self.server.atomic():
                self._draw_arm(snap["q_meas"], snap)
                tip = self._scene_point(snap["x"])
                self._tip_trail.append(tip)
                if snap["target"] is not None:
                    goal = self._scene_point(snap["target"])
                    self._target_trail.append(goal)
                    self._target.position = tuple(goal)
                    if self.task_map.kind == "pose":
                        x = snap["target"]
                        self._target.wxyz = _wxyz(self._home_pose[3] - x[3],
                                                  x[5] - self._home_pose[4])
                for line, trail in ((self._tip_line, self._tip_trail),
                                    (self._target_line, self._target_trail)):
                    if len(trail) > 1:
                        pts = np.array(trail)
                        line.points = np.stack([pts[:-1], pts[1:]], axis=1)
            if k % 5 == 0:
                self._readouts(snap)

    def _readouts(self, snap: dict) -> None:
        recent = np.array(snap["recent"], dtype=float).reshape(-1, 3)
        window = recent[recent[:, 0] >= recent[-1, 0] - 2.0] if len(recent) else recent
        rate = ((len(window) - 1) / (window[-1, 0] - window[0, 0])
                if len(window) > 2 and window[-1, 0] > window[0, 0] else float("nan"))
        compute = window[:, 1] if len(window) else np.array([np.nan])
        flag = "on" if snap.get("oscillating") == 1.0 else "off"
        rho = snap.get("rho")
        rho_text = "–" if rho is None or not math.isfinite(rho) else f"{rho:.2f}"
        error = snap.get("error")
        error_text = "–" if error is None or not math.isfinite(error) else f"{error:.3f} in"
        self.readout.content = (
            f"**status** `{snap['status']}`  \n"
            f"loop {rate:.1f} Hz (set {snap['rate']:g}), compute p50/p99 "
            f"{np.nanpercentile(compute, 50):.0f}/{np.nanpercentile(compute, 99):.0f} µs  \n"
            f"error {error_text}, ρ {rho_text}, oscillation {flag}  \n"
            f"watchdog {'HOLD' if snap['watchdog'] else 'ok'} (trips {snap['trips']}), "
            f"limits {'active' if snap['limit'] else 'clear'}, "
            f"e-stop {'LATCHED' if snap['estop'] else 'off'}"
            + (f"  \noperator `{snap['operator']}`, glitches {snap['glitches']}"
               if "operator" in snap else "")
            + f"  \nIK steps per cycle {snap.get('ik_substeps', 1)}, smoothing "
              f"{snap.get('smoothing', 'off')}")
        shown = recent[recent[:, 0] >= recent[-1, 0] - PLOT_SECONDS] if len(recent) else recent
        if len(shown) > 1:
            self.plot.data = (shown[:, 0], np.nan_to_num(shown[:, 2]))
        if self.source is None and snap["target"] is not None:  # the emulated target
            self._sync_fields(self.task_map.pose(snap["target"]))

    def _sync_fields(self, pose: np.ndarray) -> None:
        """Show ``pose`` in the numeric fields (their callbacks ignore server assignments)."""
        for field, value in zip(self.fields, pose, strict=True):
            if abs(float(field.value) - value) > 1e-9:
                field.value = round(float(value), 4)

    # ---- the session ------------------------------------------------------------------------
    def run(self, duration: float | None = None, stop: threading.Event | None = None):
        """Run the loop here (Ctrl-C ends it) and the page refresh in a thread; returns the
        session log."""
        refresher = threading.Thread(target=self._refresh, name="teleop-page", daemon=True)
        refresher.start()
        try:
            return self.loop.run(duration, stop=stop)
        finally:
            self._stop.set()
            refresher.join(timeout=2.0)
            self.server.stop()


def serve(config: SessionConfig, host: str = "127.0.0.1", port: int | None = None,
          duration: float | None = None):
    """Start the page, print its address and teleoperate until Ctrl-C (or ``duration`` s);
    returns the session log."""
    page = TeleopPage(config, host=host, port=port)
    print(f"fuzzyarm teleop: open {page.url} (Ctrl-C to stop)", flush=True)
    return page.run(duration)

