"""The workbench in a real headless browser (Debian's chromium driven by Playwright).

Simulate: Run, wait for the metrics, scrub the playback with the keyboard and the mouse and
check the server-side frame. FLC: load a shipped controller, move a slider and check the shown
output is `flc eval`'s, edit a term, save it, read the file back and compare, upload a
malformed file and see the notification. Teleop: start the teleoperation page beside it and
open it. Each part's screenshot must not be blank. Server-side state is asserted with generous
time limits (software WebGL on 2 shared cores is slow). ``.ci/run`` sets
FUZZYARM_BROWSER_TESTS=1, so a missing browser fails there instead of skipping; set
FUZZYARM_SCREENSHOTS=DIR to keep the screenshots (the README's pictures).
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import time
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.cli import main

LIMIT = 180.0
"""Seconds any one thing may take in the page."""
pytestmark = pytest.mark.xdist_group("ui_browser")  # one browser at a time: one GPU process


def wait_for(predicate, timeout: float, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    what = what() if callable(what) else what
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


@pytest.fixture()
def bench(tmp_path, headless_chromium):
    try:
        import viser  # noqa: F401
    except ImportError:
        if os.environ.get("FUZZYARM_BROWSER_TESTS") == "1":
            pytest.fail("browser test required but viser is not installed")
        pytest.skip("viser is not installed (pip install -e '.[ui]')")
    from fuzzyarm.ui.app import Workbench

    page = Workbench(port=0, workdir=tmp_path)
    tab = headless_chromium.new_page(viewport={"width": 1400, "height": 900})
    tab.set_default_timeout(LIMIT * 1000)
    tab.goto(page.url)
    wait_for(lambda: page.server.get_clients(), LIMIT, "the page to connect")
    tab.get_by_role("button", name="Run", exact=True).wait_for()
    try:
        yield page, tab, headless_chromium
    finally:
        page.close()


def shot(tab, name: str) -> np.ndarray:
    """Screenshot (kept under FUZZYARM_SCREENSHOTS) as RGB in [0, 1]; asserted not blank."""
    from matplotlib.image import imread

    notice = tab.locator(".mantine-Notification-root").filter(has_text="Software WebGL")
    for k in range(notice.count()):  # viser's notice about software WebGL
        with contextlib.suppress(Exception):
            notice.nth(k).locator(".mantine-Notification-closeButton").click(timeout=30_000)
    time.sleep(1.0)
    picture = tab.screenshot(timeout=LIMIT * 1000)
    keep = os.environ.get("FUZZYARM_SCREENSHOTS")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        (Path(keep) / f"ui_{name}.png").write_bytes(picture)
    pixels = imread(io.BytesIO(picture), format="png")[..., :3]
    assert pixels.std() > 0.05, f"the {name} screenshot is blank"
    return pixels


def slider(tab, label: str):
    """The thumb of the page's slider labelled ``label``."""
    target = tab.locator("label").filter(has_text=re.compile(f"^{re.escape(label)}$")).first
    ident = target.get_attribute("for")
    return tab.locator(f"[id='{ident}'] [role=slider], [id='{ident}'][role=slider]").first


def field(tab, label: str):
    """The visible input in the page's row labelled exactly ``label`` (by the row: viser's
    text fields are not tied to their labels; other tabs have fields of the same name)."""
    name = tab.locator("label").filter(has_text=re.compile(f"^{re.escape(label)}$"))
    return tab.locator(".mantine-Flex-root").filter(has=name).filter(visible=True) \
        .locator("input:not([type=hidden]), textarea").first


def cli_json(argv: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return json.loads(out.getvalue())


def test_simulate_run_and_scrub(bench):
    page, tab, _ = bench
    sim = page.simulate
    tab.get_by_role("button", name="Run", exact=True).click()
    wait_for(lambda: sim.run is not None, LIMIT, "the run")
    tab.get_by_text("integral error [in·s]").wait_for()
    expected = cli_json(["ik", "simulate", "--json"])
    assert {k: v for k, v in sim.run.summary.items() if k != "step_us"} == \
        {k: v for k, v in expected.items() if k != "step_us"}
    last = sim.playback.frames - 1
    thumb = slider(tab, "Frame")
    wait_for(lambda: thumb.get_attribute("aria-valuemax") == str(last), LIMIT,
             "the frame slider to span the run")
    thumb.focus()
    thumb.press("End")
    wait_for(lambda: sim.playback.frame == last, LIMIT, lambda: f"frame {last} (at "
                                                               f"{sim.playback.frame})")
    for _ in range(3):
        thumb.press("ArrowLeft")
    wait_for(lambda: sim.playback.frame == last - 3, LIMIT,
             lambda: f"frame {last - 3} (at {sim.playback.frame})")
    box = thumb.locator("xpath=..").bounding_box()  # the track: click its middle
    tab.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    wait_for(lambda: abs(sim.playback.frame - last / 2) < 0.1 * last, LIMIT,
             lambda: f"a frame near the middle (at {sim.playback.frame})")
    tab.get_by_text(re.compile(rf"frame {sim.playback.frame} of {last}")).wait_for()

    first = sim.run  # keep it as the ghost, run the FIKM, compare
    tab.get_by_role("button", name="Keep as ghost").click()
    wait_for(lambda: sim.ghost is first, LIMIT, "the ghost")
    field(tab, "Method").click()
    tab.get_by_role("option", name="fikm", exact=True).click()
    wait_for(lambda: sim.method.value == "fikm", LIMIT, "the method choice")
    tab.get_by_role("button", name="Run", exact=True).click()
    wait_for(lambda: sim.run is not first and sim.run.summary["method"] == "fikm", LIMIT,
             "the second run")
    tab.get_by_text(re.compile(r"ghost: planar2 / dls")).first.wait_for()
    thumb.focus()
    thumb.press("End")
    wait_for(lambda: sim.playback.frame == sim.playback.frames - 1, LIMIT,
             "the second run scrubbed to its end")
    pixels = shot(tab, "simulate")
    blue = (pixels[..., 2] > 0.6) & (pixels[..., 0] < 0.45) & (pixels[..., 1] < 0.7)
    assert blue.mean() > 0.0005  # the arm's links


def test_flc_slider_edit_save_and_a_malformed_upload(bench, tmp_path):
    page, tab, _ = bench
    flc_page = page.flc
    tab.get_by_role("tab", name="FLC").click()
    field(tab, "Shipped").click()
    tab.get_by_role("option", name="friction/error_velocity", exact=True).click()
    wait_for(lambda: flc_page.source == "friction/error_velocity", LIMIT,
             "the shipped controller to load")
    thumb = slider(tab, "e")
    thumb.focus()
    for _ in range(12):
        thumb.press("ArrowRight")
    wait_for(lambda: flc_page.inputs()["e"] > 0.02, LIMIT, "the slider to move e")
    time.sleep(2.0)  # the last key presses reach the server
    point = flc_page.inputs()
    expected = cli_json(["flc", "eval", "friction/error_velocity", "--json",
                         *(f"--input={n}={v!r}" for n, v in point.items())])
    wait_for(lambda: flc_page.evaluation.outputs == expected, LIMIT,
             lambda: f"the output {expected} (shown: {flc_page.evaluation.outputs})")
    tab.get_by_text(f"u = {expected['u']:.12g}").wait_for()
    assert flc_page.evaluation.fired()  # and the fired rules with their degrees
    shot(tab, "flc")

    tab.get_by_text("Edit", exact=True).click()  # open the folder
    params = field(tab, "Parameters")  # of e's first term, a shoulder: moved outwards
    typed = " ".join(f"{2 * float(v):g}" for v in params.input_value().split())
    params.fill(typed)
    params.press("Enter")
    wait_for(lambda: flc_page.term_params.value == typed, LIMIT, "the typed parameters")
    before = flc_page.ctl
    tab.get_by_role("button", name="Apply term").click()
    wait_for(lambda: flc_page.ctl is not before, LIMIT, "the edited controller")
    tab.get_by_text("Save and compile", exact=True).click()
    name = field(tab, "File name")
    name.fill("edited.fis")
    name.press("Enter")
    wait_for(lambda: flc_page.save_name.value == "edited.fis", LIMIT, "the typed file name")
    tab.get_by_role("button", name="Save in work folder").click()
    saved = tmp_path / "edited.fis"
    wait_for(saved.exists, LIMIT, "the saved file")
    from fuzzyarm.fuzzy import load

    grid = {"e": np.linspace(-0.5, 0.5, 21), "vn": np.linspace(-2, 2, 21)}
    np.testing.assert_allclose(load(saved).evaluate(grid)["u"],
                               flc_page.ctl.evaluate(grid)["u"], atol=1e-12)
    assert not np.allclose(load(saved).evaluate(grid)["u"], before.evaluate(grid)["u"])

    with tab.expect_file_chooser() as chooser:
        tab.get_by_role("button", name="Upload .fcl/.fis/.fll").click()
    chooser.value.set_files(files=[{"name": "broken.fcl", "mimeType": "text/plain",
                                    "buffer": b"FUNCTION_BLOCK broken\nVAR_INPUT\n e : REAL"}])
    tab.get_by_text("Controller rejected").wait_for()
    assert flc_page.source == "friction/error_velocity (edited)"  # the page kept its controller


def test_teleop_part_starts_the_teleoperation_page(bench):
    """(Its own test, tests/teleop/test_browser.py, screenshots that page.)"""
    page, tab, browser = bench
    tab.get_by_role("tab", name="Teleop").click()
    tab.get_by_role("button", name="Start teleoperation").click()
    mount = page.teleop.mount
    wait_for(lambda: mount.running and mount.page is not None, LIMIT, "the teleop session")
    link = tab.get_by_role("link", name=mount.page.url)
    link.wait_for()
    shot(tab, "teleop_tab")
    # software WebGL shares one GPU process: leave the workbench while the other page draws
    tab.goto("about:blank")
    other = browser.new_page(viewport={"width": 1280, "height": 800})
    other.set_default_timeout(LIMIT * 1000)
    other.goto(mount.page.url)
    wait_for(lambda: mount.page.server.get_clients(), LIMIT, "the teleop page to connect")
    other.get_by_role("button", name="E-STOP").wait_for()  # its own panel, unchanged
    other.close()
    tab.goto(page.url)  # back: the workbench kept its state
    tab.get_by_role("tab", name="Teleop").click()
    tab.get_by_role("button", name="Stop", exact=True).click()
    wait_for(lambda: not mount.running, LIMIT, "the session to stop")
