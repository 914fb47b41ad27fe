"""The example controllers: golden tables, the SPEC's published vectors, and an independent
re-computation of each controller from the SPEC's own tables (not from the FCL files)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.experiments.flc_vectors import VECTORS as SPEC_VECTORS
from fuzzyarm.fuzzy import load
from fuzzyarm.infra import shipped

EXAMPLES = shipped.DATA / "controllers"
STEMS = ["speed", "joint1_error_only", "fikm_element", "amplification"]


def golden(stem: str) -> dict[str, np.ndarray]:
    with open(shipped.golden(stem), newline="") as handle:
        rows = list(csv.reader(handle))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def lookup(table: dict[str, np.ndarray], **inputs: float) -> dict[str, float]:
    """The golden row with exactly these inputs."""
    mask = np.logical_and.reduce([table[k] == v for k, v in inputs.items()])
    assert mask.sum() == 1, f"golden table has no single row for {inputs}"
    return {k: float(v[mask][0]) for k, v in table.items()}


@pytest.mark.parametrize("stem", STEMS)
def test_golden_table_matches_the_engine_and_its_compiled_form(stem):
    ctl = load(EXAMPLES / f"{stem}.fcl")
    table = golden(stem)
    assert list(table) == list(ctl.input_names + ctl.output_names)
    inputs = {n: table[n] for n in ctl.input_names}
    compiled = ctl.compile()
    assert compiled.kind == "multilinear"
    for evaluator in (ctl, compiled):
        result = evaluator.evaluate(inputs)
        for name in ctl.output_names:
            np.testing.assert_allclose(result[name], table[name], rtol=0, atol=1e-12)


# ---- SPEC vectors, with the digits the SPEC publishes, on both encodings of each controller:
# the example FCL file and the controller built in Python (tests/fuzzy/conftest.py).


SPEED = [  # §2.6: speed [mph] -> (mu_slow, mu_medium, mu_fast)
    (70.0, (0.0, 0.25, 0.75)),
    (55.0, (0.0, 1.0, 0.0)),
    (47.5, (0.5, 0.5, 0.0)),
    (80.0, (0.0, 0.0, 1.0)),
]
JOINT1_PEAKS = (-0.0873, -0.0175, -0.0025, 0.0, 0.0026, 0.0175, 0.0873)  # e [rad]
JOINT1_VALUES = (-1.0, -0.667, -0.333, 0.0, 0.333, 0.667, 1.0)  # u at the peaks
JOINT1 = [  # §3.3.1: e [rad] -> (u, tau_F = 4500 u)
    (0.0026, 0.333, 1498.5),
    (0.001, 0.12808, 576.35),
    (0.01, 0.49888, 2244.96),
    (-0.05, -0.82205, -3699.23),
    (0.2, 1.000, 4500),
]
FIKM = [  # §4.3.3: (c, dx) -> FM, from the project's one table of SPEC vectors
    (x["c"], x["dx"], fm) for _, x, fm, _ in SPEC_VECTORS["fikm_element.fcl"][1]
]
RHO = [  # §4.6.3: (error, flags) -> rho
    (x["error"], x["oscillation"], rho) for _, x, rho, _ in SPEC_VECTORS["amplification.fcl"][1]
]


@pytest.fixture(params=["fcl", "python"])
def encoding(request, build):
    """``encoding(stem)``: the example controller from its FCL file or built in Python."""
    builders = {
        "joint1_error_only": build.joint1,
        "fikm_element": build.fikm,
        "amplification": build.amplification,
    }
    if request.param == "fcl":
        return lambda stem: load(EXAMPLES / f"{stem}.fcl")
    return lambda stem: builders[stem]()


def test_speed_vectors():
    ctl, table = load(EXAMPLES / "speed.fcl"), golden("speed")
    for v, degrees in SPEED:
        expected = dict(zip(("slow", "medium", "fast"), degrees, strict=True))
        got = ctl.evaluate({"speed": v})
        row = lookup(table, speed=v)
        for name, mu in expected.items():
            assert got[name] == pytest.approx(mu, abs=1e-12)
            assert row[name] == pytest.approx(mu, abs=1e-12)


def test_joint1_vectors_and_torque(encoding):
    ctl, table = encoding("joint1_error_only"), golden("joint1_error_only")
    for e, u, tau in JOINT1:
        got = ctl.evaluate({"e": e})["u"]
        # exact: the piecewise-linear interpolation through the partition peaks
        exact = float(np.interp(e, JOINT1_PEAKS, JOINT1_VALUES))
        assert got == pytest.approx(exact, rel=1e-12, abs=1e-15)
        # and the printed table, to its printed precision
        assert got == pytest.approx(u, abs=5e-6)
        assert 4500 * got == pytest.approx(tau, abs=0.02)
        assert lookup(table, e=e)["u"] == pytest.approx(u, abs=5e-6)
    assert 4500 * ctl.evaluate({"e": 0.001})["u"] == pytest.approx(576.35, abs=0.01)


def test_fikm_vectors(encoding):
    ctl, table = encoding("fikm_element"), golden("fikm_element")
    for c, dx, fm in FIKM:
        assert ctl.evaluate({"c": c, "dx": dx})["dtheta"] == pytest.approx(fm, abs=5e-8)
        assert lookup(table, c=c, dx=dx)["dtheta"] == pytest.approx(fm, abs=5e-8)


def test_amplification_vectors(encoding):
    ctl, table = encoding("amplification"), golden("amplification")
    for e, n, rho in RHO:
        got = ctl.evaluate({"error": e, "oscillation": n})["rho"]
        assert got == pytest.approx(rho, abs=1e-12)
        assert got == pytest.approx(rho, rel=1e-12)
        assert lookup(table, error=e, oscillation=n)["rho"] == pytest.approx(rho, abs=1e-12)


def test_oscillation_sets_are_crisp_on_every_flag_count():
    ctl = load(EXAMPLES / "amplification.fcl")
    osc = ctl.variable("oscillation")
    for n in range(11):
        off, on = (osc.term(t).mf(float(n)) for t in ("OFF", "ON"))
        assert (off, on) == ((1.0, 0.0) if n < 4 else (0.0, 1.0))


# ---- independent re-computation from the SPEC tables (numpy only, no engine)


def hats(x: np.ndarray, peaks: list[float]) -> np.ndarray:
    """Degrees (len(peaks), *x.shape) of the standard partition peaking at ``peaks``
    (triangles between neighbours, shoulders at both ends)."""
    eye = np.eye(len(peaks))
    return np.stack([np.interp(x, peaks, eye[k]) for k in range(len(peaks))])


def test_joint1_table_is_the_interpolation_through_the_term_peaks():
    t = golden("joint1_error_only")
    np.testing.assert_allclose(t["u"], np.interp(t["e"], JOINT1_PEAKS, JOINT1_VALUES), atol=1e-12)


def test_speed_table_from_the_figure_breakpoints():
    t = golden("speed")
    mu = hats(t["speed"], [40.0, 55.0, 75.0])
    for k, name in enumerate(("slow", "medium", "fast")):
        np.testing.assert_allclose(t[name], mu[k], atol=1e-12)


def test_fikm_table_from_table8_and_the_singleton_design_rule():
    s = 0.005
    d = [s * 2**k for k in range(4)]
    mag = {
        "ZE": 0.0,
        "VS": d[0] / 0.8,
        "S": (d[1] / 0.8 + d[0] / 0.3) / 2,
        "M": (d[2] / 0.8 + d[1] / 0.3) / 2,
        "B": (d[3] / 0.8 + d[2] / 0.3) / 2,
        "VB": d[3] / 0.3,
    }
    value = {"ZE": 0.0} | {
        p + k: sg * mag[k] for k in mag if k != "ZE" for p, sg in (("P", 1), ("N", -1))
    }
    table8 = {  # rows c: NM, NS, ZE, PS, PM; columns dx: NB … PB
        "NM": "PB PM PS PVS ZE NVS NS NM NB",
        "NS": "PVB PB PM PS ZE NS NM NB NVB",
        "ZE": "ZE ZE ZE ZE ZE ZE ZE ZE ZE",
        "PS": "NVB NB NM NS ZE PS PM PB PVB",
        "PM": "NB NM NS NVS ZE PVS PS PM PB",
    }
    w = np.array([[value[o] for o in table8[r].split()] for r in ("NM", "NS", "ZE", "PS", "PM")])
    t = golden("fikm_element")
    mc = hats(t["c"], [-0.8, -0.3, 0.0, 0.3, 0.8])
    mdx = hats(t["dx"], [-8 * s, -4 * s, -2 * s, -s, 0.0, s, 2 * s, 4 * s, 8 * s])
    alpha = mc[:, None, :] * mdx[None, :, :]  # product AND, all 45 rules
    fm = (alpha * w[:, :, None]).sum(axis=(0, 1)) / alpha.sum(axis=(0, 1))
    np.testing.assert_allclose(t["dtheta"], fm, atol=1e-15)


def test_amplification_table_from_table9_at_every_flag_count():
    t = golden("amplification")
    assert set(t["oscillation"]) == set(range(11))  # a flag count
    e, n = t["error"], t["oscillation"]
    s, m, b = hats(e, [0.0025, 0.0125, 0.05])
    on = (n >= 4).astype(float)
    off = 1.0 - on
    rho = off * (s * 1.0 + m * 2.6 + b * 0.8) + on * (s * 0.1 + m * 0.4 + b * 0.03)
    np.testing.assert_allclose(t["rho"], rho, atol=1e-12)


def test_quickstart_script_runs():
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, str(Path(__file__).resolve().parents[2] / "examples"
                             / "flc_quickstart.py")],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "u(e = 0.001 rad) = 0.12808  ->  tau_F = 4500 u = 576.35" in proc.stdout
    assert "RULE 3 : if speed is fast then throttle is closed;" in proc.stdout
    assert "cruise.fis: throttle(70 mph) = 0.125" in proc.stdout
