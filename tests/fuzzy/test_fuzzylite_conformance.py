"""fuzzylite's example suite (pyfuzzylite 8.0.6, read from its wheel): every controller loads
from FLL and reproduces its ``.fld`` table, except the known ones.

The wheel is downloaded once into ``$FUZZYARM_CACHE`` (default ``~/.cache/fuzzyarm``). Without
the package index (or with ``FUZZYARM_OFFLINE=1``) the test skips, except in CI (tests/conftest.py);
a failed download from an index that answers fails it.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "fuzzylite_conformance.py"


def _script():
    spec = importlib.util.spec_from_file_location("fuzzylite_conformance", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.mark.network
def test_fuzzylite_examples_load_and_reproduce_their_tables():
    conf = _script()
    cache = Path(os.environ.get("FUZZYARM_CACHE", Path.home() / ".cache" / "fuzzyarm"))
    wheel = conf.fetch_wheel(cache / "fuzzylite")
    results = conf.run(wheel)
    assert len(results) == 61
    failed = [r for r in results if not r.reproduced and r.name not in conf.KNOWN]
    assert not failed, [(r.name, r.error or f"{r.bad_rows}/{r.rows} rows") for r in failed]
    assert sum(r.reproduced for r in results) >= 60
    # exports that read back (measured 60 FCL, 42 FIS) and reproduce the table (59, 42)
    assert sum(r.fcl == "" for r in results) >= 60 and sum(r.fis == "" for r in results) >= 42
    assert sum(r.fcl_rows for r in results) >= 59 and sum(r.fis_rows for r in results) >= 42
