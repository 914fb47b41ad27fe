"""The interchange suites of ``benchmarks/``: MATLAB's semantics against an independent naive
reference (always), GNU Octave's fuzzy-logic-toolkit (where Octave is installed: skips cleanly
otherwise, fails under ``FUZZYARM_OCTAVE_TESTS=1`` as .ci/run sets it), fuzzylite's own FCL and
FIS exports of its examples (where its repository can be had: ``FUZZYLITE_REPO`` or a clone)
and the published MATLAB files of ``benchmarks/matlab_fis_corpus.txt`` (``FUZZYARM_FIS_CORPUS``
or a download)."""

from __future__ import annotations

import importlib
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.fuzzy import loads_fis

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


def bench(name: str):
    """The benchmark module ``name`` (its folder on the path, for its sibling imports)."""
    if str(BENCHMARKS) not in sys.path:
        sys.path.insert(0, str(BENCHMARKS))
    return importlib.import_module(name)


# .fis files with what MATLAB evaluates in its own way (written for the test)
DEGENERATE = """\
[System]
Name='degenerate'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=5
AndMethod='prod'
OrMethod='probor'
ImpMethod='min'
AggMethod='probor'
DefuzzMethod='METHOD'

[Input1]
Name='x one'
Range=[0 10]
NumMFs=4
MF1='spike':'trimf',[5 5 5]
MF2='foot':'trapmf',[0 0 2 6]
MF3='step':'pimf',[3 3 6 9]
MF4='dip':'gbellmf',[2 -1.5 5]

[Input2]
Name='x two'
Range=[-1 1]
NumMFs=2
MF1='low':'zmf',[0 0]
MF2='high':'smf',[-0.5 0.5]

[Output1]
Name='y'
Range=[0 1]
NumMFs=3
MF1='a':'trimf',[0 0.25 0.5]
MF2='b':'gaussmf',[-0.1 0.6]
MF3='c':'trapmf',[0.5 0.8 1 1]

[Rules]
1 0, 3 (1) : 1
2 -1, 1 (0.7) : 1
3 2, -2 (1) : 2
4 0, 2 (0.5) : 1
0 0, 1 (0.2) : 1
"""


def test_fuzzyarm_evaluates_fis_files_as_the_matlab_reference():
    octave = bench("octave_conformance")
    reference = bench("matlab_reference")
    files = octave.own() + octave.generated(40, seed=11)
    files += [(f"degenerate-{m}", DEGENERATE.replace("METHOD", m))
              for m in ("centroid", "bisector", "mom", "som", "lom")]  # fmt: skip
    rng = np.random.default_rng(3)
    compared = 0
    for name, text in files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ctl = loads_fis(text, file=name)
            rows = np.column_stack(  # inside the ranges and up to 10 % beyond (as given)
                [rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), 80)
                 for lo, hi in (v.range for v in ctl.inputs)]
            )  # fmt: skip
            got = ctl.evaluate({v.name: rows[:, i] for i, v in enumerate(ctl.inputs)})
        want = reference.evaluate(text, rows)
        for j, var in enumerate(ctl.outputs):
            width = var.range[1] - var.range[0]
            np.testing.assert_allclose(got[var.name], want[:, j], rtol=0, atol=1e-9 * width,
                                       err_msg=f"{name}: {var.name}")  # fmt: skip
        compared += 1
    assert compared == len(files) >= 50


def _required(why: str, variable: str):
    if os.environ.get(variable) == "1":
        pytest.fail(f"required by {variable}=1, but {why}")
    pytest.skip(why)


def test_octave_agrees_but_for_its_known_departures():
    octave = bench("octave_conformance")
    why = octave.available()
    if why:
        _required(why, "FUZZYARM_OCTAVE_TESTS")
    results = octave.run(30)
    totals: dict[str, int] = {}
    for _, result in results:
        for key, value in result.items():
            if key != "reason":
                totals[key] = totals.get(key, 0) + value
    assert totals.get("fuzzyarm off", 0) == 0  # fuzzyarm is MATLAB's semantics, row for row
    assert totals.get("unexplained", 0) == 0, [r for r in results if r[1].get("unexplained")]
    assert totals["equal"] >= 1200  # measured 1514 of 2280 rows (30 generated + own files)


def _fuzzylite_repo() -> Path | None:
    given = os.environ.get("FUZZYLITE_REPO")
    if given:
        return Path(given)
    exports = bench("fuzzylite_exports")
    cache = Path(os.environ.get("FUZZYARM_CACHE", Path.home() / ".cache/fuzzyarm"))
    try:
        return exports.clone(cache / "fuzzylite-cpp")
    except Exception:  # no git, no network: nothing to measure
        return None


def test_fuzzylites_own_fcl_and_fis_exports_reproduce_their_tables():
    exports = bench("fuzzylite_exports")
    repo = _fuzzylite_repo()
    if repo is None:
        pytest.skip("the fuzzylite repository is not available (set FUZZYLITE_REPO)")
    outcomes = exports.run(exports.Repo(repo))
    fcl, fis = exports.totals(outcomes, "fcl"), exports.totals(outcomes, "fis")
    assert (fcl.files, fis.files) == (39, 39)
    # measured: every FCL export loads; the 3 FIS exports of chained controllers are refused
    # (fuzzylite writes their chained rules without the output they read)
    assert fcl.loaded == 39 and fis.loaded >= 36
    refused = [o for o in outcomes if o.fmt == "fis" and not o.loaded]
    assert all("fuzzylite writes a chained rule so" in o.error for o in refused)
    assert fcl.agree >= 0.99 * fcl.rows and fis.agree >= 0.99 * fis.rows


def _corpus() -> Path | None:
    given = os.environ.get("FUZZYARM_FIS_CORPUS")
    if given:
        return Path(given)
    corpus = bench("matlab_fis")
    cache = Path(os.environ.get("FUZZYARM_CACHE", Path.home() / ".cache/fuzzyarm"))
    try:
        return corpus.fetch(BENCHMARKS / "matlab_fis_corpus.txt", cache / "matlab-fis")
    except Exception:  # no network: nothing to measure
        return None


def test_published_matlab_files_load_and_agree_with_matlabs_semantics():
    corpus = bench("matlab_fis")
    root = _corpus()
    if root is None:
        pytest.skip("the published .fis files are not available (set FUZZYARM_FIS_CORPUS)")
    outcomes = corpus.run(root)
    assert len(outcomes) >= 85
    loaded = [o for o in outcomes if o.loaded]
    assert len(loaded) >= 74  # measured 74 of 85; the 11 refused are classed in the docs
    rows = sum(o.rows for o in loaded)
    assert rows - sum(o.bad_rows for o in loaded) >= 0.995 * rows
