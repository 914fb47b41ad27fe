"""The teleoperation page in a real headless browser (Debian's chromium driven by Playwright).

Server-side state is asserted, with generous time limits (software WebGL on 2 cores is slow):
the target typed into the page's fields reaches the loop and the arm's tip moves to it;
E-STOP holds the arm; closing the last client trips the watchdog. ``.ci/run`` sets
FUZZYARM_BROWSER_TESTS=1 so that a missing browser fails there instead of skipping.
Set FUZZYARM_SCREENSHOTS=DIR to keep the screenshot (the README's picture).
"""

from __future__ import annotations

import io
import os
import shutil
import threading
import time
from pathlib import Path

import numpy as np
import pytest

REQUIRED = os.environ.get("FUZZYARM_BROWSER_TESTS") == "1"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run"]


def need(condition: bool, why: str) -> None:
    if not condition:
        if REQUIRED:
            pytest.fail(f"browser test required but {why}")
        pytest.skip(why)


def wait_for(predicate, timeout: float, what: str):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    what = what() if callable(what) else what
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def screen_point(camera, point, width: int, height: int) -> tuple[float, float]:
    """Pixel of a scene point for the client's camera (viser's OpenCV convention: z forward,
    y down; vertical field of view ``fov``)."""
    w, x, y, z = camera.wxyz
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    p = R.T @ (np.asarray(point, dtype=float) - np.asarray(camera.position))
    f = (height / 2) / np.tan(camera.fov / 2)
    return width / 2 + f * p[0] / p[2], height / 2 + f * p[1] / p[2]


def type_into(tab, label: str, value: float, arrived) -> None:
    """Type a number into the page's field; like a person, look whether it took, else again
    (a fast typist can beat the page's re-render)."""
    for _ in range(5):
        field = tab.get_by_label(label)
        field.fill(f"{value:.4f}")
        field.press("Enter")
        try:
            wait_for(arrived, 2.0, f"{label} = {value}")
            return
        except AssertionError:
            continue
    wait_for(arrived, 0.0, f"{label} = {value} reaching the server")


@pytest.fixture()
def page_session():
    try:
        import viser  # noqa: F401
        from playwright.sync_api import sync_playwright
    except ImportError as exc:
        need(False, f"{exc.name} is not installed (pip install -e '.[ui,test]')")
    need(Path(CHROMIUM).exists(), f"no chromium at {CHROMIUM} (apt-get install chromium)")
    from fuzzyarm.teleop import SessionConfig
    from fuzzyarm.teleop.browser import TeleopPage

    page = TeleopPage(SessionConfig(robot="sm2", input="browser", rate=40.0))
    stop = threading.Event()
    result = {}
    runner = threading.Thread(target=lambda: result.setdefault("log", page.run(stop=stop)))
    runner.start()
    # Playwright's mouse actions wait without a time limit for the renderer; should a starved
    # software renderer never answer, end the browser so that the test fails instead of hanging
    watchdog = threading.Timer(TEST_LIMIT, _end_browsers)
    watchdog.daemon = True
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=FLAGS)
            watchdog.start()
            yield page, browser, result
            if browser.is_connected():
                browser.close()
    finally:
        watchdog.cancel()
        stop.set()
        runner.join(timeout=10)


TEST_LIMIT = 600.0
"""s: the browser is ended after this (a hung renderer; the test then fails)."""


def _end_browsers() -> None:
    import psutil

    print(f"test_browser: the browser did not finish within {TEST_LIMIT:g} s; ending it")
    for child in psutil.Process().children(recursive=True):
        if "chrom" in child.name():
            child.kill()


def test_page_drives_the_arm_holds_on_estop_and_on_a_lost_client(page_session):
    page, browser, _ = page_session
    tab = browser.new_page(viewport={"width": 1280, "height": 800})
    tab.goto(page.url)
    wait_for(lambda: page.server.get_clients(), 60, "the page to connect")
    loop = page.loop
    start = wait_for(lambda: loop.snapshot().get("x") is not None and loop.snapshot(), 10,
                     "the loop")
    time.sleep(2.0)  # let the page draw the gizmo

    # drag the gizmo's x arrow with the mouse; the page places the camera at connection, and
    # a loaded client may report it late: wait until the camera the server sees is that one
    camera = next(iter(page.server.get_clients().values())).camera
    wait_for(lambda: np.allclose(camera.position, (1.6, -2.6, 1.3), atol=1e-3), 30,
             lambda: f"the client's camera at the page's position (at {camera.position})")
    x0 = page.source.pose[0]
    for _ in range(6):  # software WebGL under load may not have drawn the gizmo yet: drag again
        centre = np.asarray(page._gizmo.position, dtype=float)
        a = screen_point(camera, centre + np.array([0.15, 0.0, 0.0]), 1280, 800)
        b = screen_point(camera, centre + np.array([0.35, 0.0, 0.0]), 1280, 800)
        tab.mouse.move(*a)
        tab.mouse.down()
        for k in range(1, 21):
            tab.mouse.move(a[0] + (b[0] - a[0]) * k / 20, a[1] + (b[1] - a[1]) * k / 20)
            time.sleep(0.03)
        tab.mouse.up()
        end = time.monotonic() + 5.0
        while time.monotonic() < end and page.source.pose[0] <= x0 + 2.0:
            time.sleep(0.05)
        if page.source.pose[0] > x0 + 2.0:
            break
    wait_for(lambda: page.source.pose[0] > x0 + 2.0, 5, "the dragged gizmo to move the target")
    dragged = page.source.pose[:3].copy()
    wait_for(lambda: np.linalg.norm(loop.snapshot()["x"][:3] - dragged) < 0.5, 30,
             "the tip to follow the dragged target")

    goal = start["x"][:3] + np.array([-10.0, 8.0, 6.0])
    for k, (label, value) in enumerate(zip(("x [in]", "y [in]", "z [in]"), goal, strict=True)):
        type_into(tab, label, value,
                  lambda k=k, value=value: abs(page.source.pose[k] - value) < 1e-3)

    def reached():
        snap = loop.snapshot()
        target = snap["target"]
        return (target is not None and np.allclose(target[:3], goal, atol=1e-3)
                and np.linalg.norm(snap["x"][:3] - goal) < 0.5)

    wait_for(reached, 30, lambda: f"the tip to reach the typed target {goal} (target "
                              f"{loop.snapshot()['target']}, tip {loop.snapshot()['x']}, "
                              f"fields {[f.value for f in page.fields]})")
    assert np.linalg.norm(start["x"][:3] - goal) > 10.0  # it really moved there

    tab.get_by_role("button", name="E-STOP").click()
    wait_for(lambda: loop.snapshot()["status"] == "e-stop", 10, "the e-stop")
    held = loop.snapshot()["q"].copy()
    type_into(tab, "x [in]", goal[0] + 12, lambda: page.source.pose[0] > goal[0] + 11)
    time.sleep(1.5)
    snap = loop.snapshot()
    assert snap["status"] == "e-stop" and snap["estop"]
    np.testing.assert_array_equal(snap["q"], held)  # the arm holds

    close = tab.locator(".mantine-Notification-closeButton")  # viser's software-WebGL notice
    for k in range(close.count()):
        close.nth(k).click()
    picture = tab.screenshot()
    keep = os.environ.get("FUZZYARM_SCREENSHOTS")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        (Path(keep) / "teleop_page.png").write_bytes(picture)
    from matplotlib.image import imread

    pixels = imread(io.BytesIO(picture), format="png")[..., :3]
    assert pixels.std() > 0.05  # not blank
    blue = (pixels[..., 2] > 0.6) & (pixels[..., 0] < 0.45)
    assert blue.mean() > 0.001  # the arm's links are drawn

    browser.close()  # the last client leaves: the watchdog trips, the arm holds
    wait_for(lambda: loop.snapshot()["watchdog"], 10, "the watchdog after the client left")
