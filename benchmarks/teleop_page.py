"""Benchmark: the 40-Hz loop's deadlines beside the browser page, in one process.

Three 8-s real-time sessions of the sm2 with the bird: the page served but no browser, the
page open in headless chromium (software WebGL: the browser takes both cores), and the same
with the loop under SCHED_FIFO priority 10 (needs root or CAP_SYS_NICE; skipped otherwise).
Prints start jitter p99/max, missed deadlines and compute p99, and the ratio of each jitter
to the run without a browser. Needs the ``ui`` and ``test`` extras and /usr/bin/chromium.
Run: ``python benchmarks/teleop_page.py``.
"""

from __future__ import annotations

import threading
import time

import numpy as np

from fuzzyarm.teleop import SessionConfig
from fuzzyarm.teleop.browser import TeleopPage

FLAGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run"]


def session(browser: bool, priority: int | None, seconds: float = 8.0):
    page = TeleopPage(SessionConfig(robot="sm2", input="bird", priority=priority))
    stop, result = threading.Event(), {}
    runner = threading.Thread(target=lambda: result.setdefault("log", page.run(stop=stop)))
    runner.start()
    if browser:
        from playwright.sync_api import sync_playwright

        with sync_playwright() as p:
            chromium = p.chromium.launch(executable_path="/usr/bin/chromium", headless=True,
                                         args=FLAGS)
            tab = chromium.new_page(viewport={"width": 1280, "height": 800})
            tab.goto(page.url)
            time.sleep(seconds)
            chromium.close()
    else:
        time.sleep(seconds)
    stop.set()
    runner.join()
    return result.get("log")


def main() -> None:
    rows = {}
    for label, browser, priority in (("page, no browser", False, None),
                                     ("page in chromium", True, None),
                                     ("page in chromium, SCHED_FIFO 10", True, 10)):
        try:
            log = session(browser, priority)
        except Exception as exc:  # report and go on (e.g. no permission for the priority)
            print(f"{label:<34} skipped: {exc}")
            continue
        jitter = log.column("jitter_us")
        s = log.summary()
        rows[label] = float(np.percentile(jitter, 99))
        print(f"{label:<34} jitter p99 {rows[label]:8.0f} µs, max {jitter.max():8.0f} µs, "
              f"missed {s['missed_deadlines']}, compute p99 {s['compute_us_p99']:.0f} µs")
    base = rows.get("page, no browser")
    if base:
        for label, value in rows.items():
            print(f"  jitter p99 / no-browser run: {label}: {value / base:.1f}×")


if __name__ == "__main__":
    main()
