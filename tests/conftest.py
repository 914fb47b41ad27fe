"""Shared fixtures: a real headless browser for the page and report tests. The property-based
tests replay the same examples on every run, so a red CI can be reproduced; with
FUZZYARM_FUZZ_EXAMPLES set they draw fresh random ones instead (exploring, like the campaigns
in tests/fuzz/)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("replay", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile("explore" if os.environ.get("FUZZYARM_FUZZ_EXAMPLES") else "replay")

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
BROWSER_FLAGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]


@pytest.fixture
def headless_chromium():
    """Debian's chromium driven by Playwright (never a downloaded browser). Skips when it is
    missing, unless FUZZYARM_BROWSER_TESTS=1 (set by .ci/run), where it fails."""
    def missing(why: str):
        if os.environ.get("FUZZYARM_BROWSER_TESTS") == "1":
            pytest.fail(f"browser test required but {why}")
        pytest.skip(why)

    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing("playwright is not installed (pip install -e '.[test]')")
    if not Path(CHROMIUM).exists():
        missing(f"no chromium at {CHROMIUM} (apt-get install chromium)")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True,
                                    args=BROWSER_FLAGS)
        yield browser
        if browser.is_connected():
            browser.close()
