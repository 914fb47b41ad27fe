"""The workbench server: one viser page with the Simulate, FLC and Teleop parts as tabs.

``Workbench(host, port, workdir)`` builds the page; ``serve(...)`` prints its address and
runs until Ctrl-C. The page is shared: every browser tab sees (and may drive) the same
state. It binds to 127.0.0.1 unless told otherwise; another host prints a warning, since
anyone who can reach it can run simulations and drive the teleoperated arm.
"""

from __future__ import annotations

import ipaddress
import socket
import sys
import threading
from pathlib import Path

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import require

DEFAULT_PORT = 8080


def loopback(host: str) -> bool:
    """True for a loopback address or ``localhost``."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def free_port(host: str) -> int:
    """A port nobody listens on at ``host`` now."""
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


class Workbench:
    """The page: a viser server whose panel has three tabs."""

    def __init__(self, host: str = "127.0.0.1", port: int | None = DEFAULT_PORT,
                 workdir: str | Path = ".") -> None:
        viser = require("viser", "ui", "the browser workbench")
        from fuzzyarm.ui.flc_page import FlcPage
        from fuzzyarm.ui.simulate_page import SimulatePage
        from fuzzyarm.ui.teleop import TeleopPanel

        if port is not None and not (isinstance(port, int) and 0 <= port < 65536):
            raise InputError(f"`port` must be 0 … 65535, got {port!r}")
        self.workdir = Path(workdir).resolve()
        if not self.workdir.is_dir():
            raise InputError(f"`workdir` {workdir}: not a folder")
        self.host = host
        try:
            self.port = free_port(host) if not port else port
        except OSError as exc:
            raise InputError(f"`host` {host}: cannot listen there ({exc.strerror or exc})") \
                from None
        try:
            self.server = viser.ViserServer(host=host, port=self.port, label="fuzzyarm",
                                            verbose=False)
        except OSError as exc:
            raise InputError(f"cannot listen on {host}:{self.port} ({exc.strerror})") from None
        self.port = self.server.get_port()
        gui = self.server.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        self.server.scene.set_up_direction("+z")
        gui.add_markdown("**fuzzyarm workbench**")
        tabs = gui.add_tab_group()
        with tabs.add_tab("Simulate", icon="robot"):
            self.simulate = SimulatePage(self.server, self.workdir)
        with tabs.add_tab("FLC", icon="adjustments"):
            self.flc = FlcPage(self.server, self.workdir)
        with tabs.add_tab("Teleop", icon="hand-finger"):
            self.teleop = TeleopPanel(self.server, host)
        self.server.on_client_connect(self._on_connect)

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}"

    def _on_connect(self, client) -> None:
        client.camera.position = (0.4, -2.6, 2.4)
        client.camera.look_at = (0.4, 0.2, 0.0)

    def close(self) -> None:
        """Stop the runs, the teleoperation session and the server."""
        self.simulate.close()
        self.teleop.close()
        self.server.stop()


def serve(host: str = "127.0.0.1", port: int | None = DEFAULT_PORT,
          workdir: str | Path = ".", stop: threading.Event | None = None) -> None:
    """Start the workbench, print its address and serve until Ctrl-C (or ``stop``)."""
    bench = Workbench(host, port, workdir)
    if not loopback(host):
        print(f"fuzzyarm ui: warning: listening on {host}: anyone who can reach this address "
              "can run simulations, write into the work folder and drive the arm",
              file=sys.stderr, flush=True)
    print(f"fuzzyarm ui: open {bench.url} (work folder {bench.workdir}; Ctrl-C to stop)",
          flush=True)
    stop = stop or threading.Event()
    try:
        while not stop.wait(0.5):
            pass
    finally:
        bench.close()
