"""Shared fixtures: a real headless browser for the page and report tests."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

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
