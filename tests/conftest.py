"""Shared fixtures: a real headless browser for the page and report tests. The property-based
tests replay the same examples on every run, so a red CI can be reproduced; with
FUZZYARM_FUZZ_EXAMPLES set they draw fresh random ones instead (exploring, like the campaigns
in tests/fuzz/). Neither profile times an example (no deadline, no too-slow health check): a
busy machine must not fail a test. Tests marked ``network`` need the package index: they skip
when it does not answer, except in CI (``CI=true``), where they fail. With ``-n``, tests
of one ``xdist_group`` share a worker (``--dist loadgroup`` unless another ``--dist`` is given;
set here, not in addopts, so that ``-p no:xdist`` still parses)."""

from __future__ import annotations

import functools
import os
import shutil
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

UNTIMED = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow]}
settings.register_profile("replay", derandomize=True, **UNTIMED)
settings.register_profile("explore", derandomize=False, **UNTIMED)
settings.load_profile("explore" if os.environ.get("FUZZYARM_FUZZ_EXAMPLES") else "replay")


def pytest_configure(config: pytest.Config) -> None:
    chosen = any(arg.startswith("--dist") for arg in config.invocation_params.args)
    if getattr(config.option, "dist", None) == "load" and not chosen:
        config.option.dist = "loadgroup"  # xdist's default for -n, grouped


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


INDEX = os.environ.get("PIP_INDEX_URL", "https://pypi.org/simple").rstrip("/")


@functools.cache
def _index_unreachable() -> str:
    """Why the package index does not answer (a 5-s HEAD request for pip's page, once per
    session), or "" when it does."""
    if os.environ.get("FUZZYARM_OFFLINE") == "1":
        return "FUZZYARM_OFFLINE=1"
    try:
        urllib.request.urlopen(urllib.request.Request(f"{INDEX}/pip/", method="HEAD"),
                               timeout=5).close()
    except urllib.error.HTTPError:
        pass  # it answered
    except (urllib.error.URLError, OSError) as exc:
        return f"{INDEX} does not answer ({getattr(exc, 'reason', exc)})"
    return ""


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("network") is None:
        return
    why = _index_unreachable()
    if why:
        if os.environ.get("CI") == "true":
            pytest.fail(f"needs the package index, and in CI it must answer: {why}")
        pytest.skip(f"needs the package index: {why}")
