"""The Teleop part of the workbench: the teleoperation page of ``fuzzyarm teleop``, unchanged.

That page (:class:`fuzzyarm.teleop.browser.TeleopPage`) is a viser server of its own with its
own scene, so the workbench starts it beside itself — on the same host, a free port — and
links to it; **Stop** ends its session. One session at a time.
"""

from __future__ import annotations

import threading
import traceback

from fuzzyarm.infra.errors import FuzzyarmError
from fuzzyarm.ui.page import notify

ROBOTS = ("sm2", "sm2-planar3", "planar2", "planar3")
METHODS = ("FIKM scheme 3", "FIKM scheme 2", "FIKM scheme 1", "DLS", "pinv")
_METHOD = {"FIKM scheme 3": ("fikm", 3), "FIKM scheme 2": ("fikm", 2),
           "FIKM scheme 1": ("fikm", 1), "DLS": ("dls", None), "pinv": ("pinv", None)}


def _note(html: str) -> str:
    """A line of the panel's text size."""
    return f'<p style="font-size: 0.875em; margin: 0.25em 0.5em">{html}</p>'


class TeleopMount:
    """Starts and stops one teleoperation page next to the workbench."""

    def __init__(self, host: str) -> None:
        self.host = host
        self.page = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def start(self, robot: str, method: str, rate: float) -> str:
        """Start a browser-driven session; returns the page's address."""
        from fuzzyarm.teleop import SessionConfig
        from fuzzyarm.teleop.browser import TeleopPage

        with self._lock:
            if self.running:
                return self.page.url
            name, scheme = _METHOD[method]
            config = SessionConfig(robot=robot, method=name, scheme=scheme, rate=float(rate),
                                   input="browser")
            self.page = TeleopPage(config, host=self.host)
            self._stop = threading.Event()
            self._thread = threading.Thread(target=self._run, name="ui-teleop", daemon=True)
            self._thread.start()
            return self.page.url

    def _run(self) -> None:
        try:
            self.page.run(stop=self._stop)
        except Exception:  # the session's own failure must not end the workbench
            traceback.print_exc()

    def stop(self, timeout: float = 10.0) -> None:
        """End the session (the loop stops, its page closes)."""
        with self._lock:
            self._stop.set()
            if self._thread is not None:
                self._thread.join(timeout)
            self._thread = None


class TeleopPanel:
    """The Teleop tab: robot, method and rate, Start/Stop, the link to the page."""

    def __init__(self, server, host: str) -> None:
        self.server = server
        self.mount = TeleopMount(host)
        gui = server.gui
        gui.add_markdown("The teleoperation page of `fuzzyarm teleop` (its panel and 3-D view "
                         "unchanged) runs beside this one: start it, then open its address.")
        self.robot = gui.add_dropdown("Robot", ROBOTS, initial_value="sm2")
        self.method = gui.add_dropdown("Method", METHODS, initial_value=METHODS[0])
        self.rate = gui.add_number("Loop rate [Hz]", 40.0, min=1.0, max=2000.0, step=1.0)
        self.start = gui.add_button("Start teleoperation", color="green")
        self.stop = gui.add_button("Stop", color="red", disabled=True)
        self.link = gui.add_html(_note("not running"))
        self.start.on_click(self._on_start)
        self.stop.on_click(self._on_stop)

    def _on_start(self, event) -> None:
        try:
            url = self.mount.start(self.robot.value, self.method.value, float(self.rate.value))
        except (FuzzyarmError, TypeError, ValueError) as exc:
            notify(event.client, "Teleop", str(exc))
            return
        self.link.content = _note(f'running: <a href="{url}" target="_blank" rel="noopener">'
                                  f"{url}</a> (opens in a new tab)")
        self.start.disabled, self.stop.disabled = True, False

    def _on_stop(self, _event) -> None:
        self.mount.stop()
        self.link.content = _note("stopped")
        self.start.disabled, self.stop.disabled = False, True

    def close(self) -> None:
        self.mount.stop()
