"""compile(): exact multilinear detection, lookup fallback, kernels and fast calls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from fuzzyarm.fuzzy import (
    Controller,
    Gaussian,
    InputVariable,
    LeftShoulder,
    OutputVariable,
    RightShoulder,
    RuleBlock,
    Singleton,
    Term,
    Triangle,
    parse_rule,
)
from fuzzyarm.fuzzy.kernels import interp1, interp2
from fuzzyarm.infra.errors import DefinitionError, InputError

RNG = np.random.default_rng(7)


def _agree(ctl, compiled, n=5000):
    pts = {
        v.name: RNG.uniform(
            v.range[0] - 0.1 * np.ptp(v.range), v.range[1] + 0.1 * np.ptp(v.range), n
        )
        for v in ctl.inputs
    }
    ref, got = ctl.evaluate(pts), compiled.evaluate(pts)
    return max(float(np.max(np.abs(ref[o] - got[o]))) for o in ctl.output_names)


def test_joint1_compiles_exactly(joint1):
    c = joint1.compile()
    assert c.kind == "multilinear" and c.reason == ""
    np.testing.assert_array_equal(
        c.grids[0], [-0.0873, -0.0175, -0.0025, 0.0, 0.0026, 0.0175, 0.0873]
    )
    np.testing.assert_allclose(c.tables["u"], [-1, -0.667, -0.333, 0, 0.333, 0.667, 1], atol=1e-15)
    assert _agree(joint1, c) <= 1e-12
    assert c.max_error <= 1e-12
    assert c.evaluate({"e": 0.001})["u"] == pytest.approx(0.12808, abs=5e-6)
    assert c.memory_bytes == c.grids[0].nbytes + c.tables["u"].nbytes


def test_fikm_compiles_exactly(fikm):
    c = fikm.compile()
    assert c.kind == "multilinear"
    assert [len(g) for g in c.grids] == [7, 11]
    assert c.tables["dtheta"].shape == (7, 11)
    assert _agree(fikm, c) <= 1e-12
    assert c(0.55, 0.015) == pytest.approx(0.0328125, abs=1e-12)


def test_max_accumulation_with_overlapping_rules_falls_back(build):
    ctl = build.fikm(accumulation="max")
    c = ctl.compile(resolution=101)
    assert c.kind == "lookup"
    assert "max" in c.reason
    assert 0 < c.max_error < 0.01
    # the reported error was measured: an independent check does not exceed it by much
    assert _agree(ctl, c, 3000) <= 2 * c.max_error


def test_max_accumulation_with_one_rule_per_term_stays_exact(build):
    assert build.joint1(accumulation="max").compile().kind == "multilinear"


def test_min_and_over_two_inputs_falls_back_and_converges(build):
    ctl = build.fikm(and_op="min")
    coarse, fine = ctl.compile(resolution=41), ctl.compile(resolution=321)
    assert coarse.kind == fine.kind == "lookup"
    assert "MIN" in coarse.reason
    assert fine.max_error < coarse.max_error
    assert fine.memory_bytes > coarse.memory_bytes
    expected = sum(g.nbytes for g in fine.grids) + fine.tables["dtheta"].nbytes
    assert fine.memory_bytes == expected


def test_non_partition_terms_are_detected():
    # two triangles that do not sum to one: the weighted average is a ratio, not multilinear
    x = InputVariable(
        "x", (0.0, 1.0), [Term("A", Triangle(0.0, 0.2, 0.6)), Term("B", Triangle(0.3, 0.8, 1.0))]
    )
    u = OutputVariable("u", (0, 1), [Term("P", Singleton(0.1)), Term("Q", Singleton(0.9))])
    rules = [parse_rule("IF x IS A THEN u IS P"), parse_rule("IF x IS B THEN u IS Q")]
    ctl = Controller("np", [x], [u], [RuleBlock("r", rules)])
    c = ctl.compile(resolution=201)
    assert c.kind == "lookup" and "varies" in c.reason
    assert c.max_error > 1e-6  # a ratio of linear functions between nodes is not exact


def test_gaussian_terms_use_lookup_with_measured_error():
    x = InputVariable("x", (-3, 3), [Term("A", Gaussian(-1, 1)), Term("B", Gaussian(1, 1))])
    u = OutputVariable("u", (-1, 1), [Term("N", Singleton(-1.0)), Term("P", Singleton(1.0))])
    rules = [parse_rule("IF x IS A THEN u IS N"), parse_rule("IF x IS B THEN u IS P")]
    ctl = Controller("g", [x], [u], [RuleBlock("r", rules)])
    c51, c401 = ctl.compile(resolution=51), ctl.compile(resolution=401)
    assert c51.kind == "lookup" and "not continuous piecewise-linear" in c51.reason
    assert c401.max_error < c51.max_error / 30  # second-order convergence of interpolation
    assert _agree(ctl, c401) <= 1.5 * c401.max_error


def test_three_inputs_exact_multilinear():
    terms = [Term("LO", LeftShoulder(-1, 1)), Term("HI", RightShoulder(-1, 1))]
    ins = [InputVariable(n, (-1, 1), terms) for n in ("a", "b", "c")]
    vals = {f"V{i}": float(v) for i, v in enumerate(RNG.uniform(-5, 5, 8))}
    u = OutputVariable("u", (-5, 5), [Term(k, Singleton(v)) for k, v in vals.items()])
    rules = []
    for i in range(8):
        la, lb, lc = ("HI" if i & 1 else "LO"), ("HI" if i & 2 else "LO"), ("HI" if i & 4 else "LO")
        rules.append(parse_rule(f"IF a IS {la} AND b IS {lb} AND c IS {lc} THEN u IS V{i}"))
    ctl = Controller("tri", ins, [u], [RuleBlock("r", rules)])
    comp = ctl.compile()
    assert comp.kind == "multilinear"
    assert _agree(ctl, comp) <= 1e-12
    assert comp(0.1, -0.2, 0.3) == pytest.approx(ctl.evaluate({"a": 0.1, "b": -0.2, "c": 0.3})["u"])


def test_discontinuous_controller(amplification):
    c = amplification.compile()
    assert c.kind == "lookup"
    for (e, n), rho in {(0.001, 0.0): 1.0, (0.03, 0.0): 1.76, (0.0125, 5.0): 0.4}.items():
        assert c(e, n) == pytest.approx(rho, rel=1e-12)


def test_compiled_calls_and_input_errors(fikm):
    c = fikm.compile()
    assert type(c(0.3, 0.01)) is float
    assert type(c.evaluate({"c": 0.3, "dx": 0.01})["dtheta"]) is float
    out = c.evaluate({"c": np.full((2, 3), 0.3), "dx": 0.01})["dtheta"]
    assert out.shape == (2, 3) and np.all(out == c(0.3, 0.01))
    arr = c(np.array([0.3, 0.8]), np.array([0.01, 0.005]))
    np.testing.assert_allclose(arr, [fikm.evaluate({"c": 0.3, "dx": 0.01})["dtheta"], 0.00625])
    with pytest.raises(InputError, match="input 'c' is not finite"):
        c(math.nan, 0.0)
    with pytest.raises(InputError, match="input 'dx' is not finite"):
        c.evaluate({"c": 0.0, "dx": np.array([0.0, math.inf])})
    with pytest.raises(InputError, match="missing input 'dx'"):
        c.evaluate({"c": 0.0})
    with pytest.raises(InputError, match="unknown input 'q'"):
        c.evaluate({"c": 0.0, "dx": 0.0, "q": 1.0})
    assert c(5.0, 1.0) == c(1.0, 0.1)  # clamped to the grid ends
    assert math.isnan(c.kernel(math.nan, 0.0))


def test_out_of_range_raise_policy_is_kept(joint1):
    strict = Controller(
        joint1.name, joint1.inputs, joint1.outputs, joint1.blocks, out_of_range="raise"
    )
    c = strict.compile()
    with pytest.raises(InputError, match="outside its range"):
        c(0.5)
    with pytest.raises(InputError, match="outside its range"):
        c.evaluate({"e": np.array([0.0, 0.5])})
    assert c(0.001) == pytest.approx(0.12808, abs=5e-6)


def test_multi_output_compiled():
    x = InputVariable(
        "x", (0, 1), [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    )
    pair = [Term("N", Singleton(-1.0)), Term("P", Singleton(1.0))]
    outs = [OutputVariable("u", (-1, 1), pair), OutputVariable("v", (-1, 1), pair)]
    rules = [
        parse_rule("IF x IS LO THEN u IS N AND v IS P"),
        parse_rule("IF x IS HI THEN u IS P AND v IS N"),
    ]
    ctl = Controller("m", [x], outs, [RuleBlock("r", rules)])
    c = ctl.compile()
    assert c.kind == "multilinear"
    assert c(0.25) == pytest.approx((-0.5, 0.5))
    assert c.evaluate({"x": 0.25}) == pytest.approx({"u": -0.5, "v": 0.5})


def test_tables_are_read_only_and_guarded(fikm):
    c = fikm.compile()
    with pytest.raises(ValueError, match="read-only"):
        c.tables["dtheta"][0, 0] = 1.0
    with pytest.raises(DefinitionError, match="resolution"):
        fikm.compile(resolution=1)


def test_kernels_are_callable_from_numba_code(fikm, joint1):
    c2, c1 = fikm.compile(), joint1.compile()
    g0, g1 = c2.grids
    t2 = c2.tables["dtheta"]

    @njit
    def loop(g0, g1, t, xs, ys):
        total = 0.0
        for k in range(xs.shape[0]):
            total += interp2(g0, g1, t, xs[k], ys[k])
        return total

    xs, ys = RNG.uniform(-1, 1, 200), RNG.uniform(-0.05, 0.05, 200)
    expected = fikm.evaluate({"c": xs, "dx": ys})["dtheta"].sum()
    assert loop(g0, g1, t2, xs, ys) == pytest.approx(expected, abs=1e-12)
    assert interp1(c1.grids[0], c1.tables["u"], 0.001) == pytest.approx(0.12808, abs=5e-6)
    assert interp1(c1.grids[0], c1.tables["u"], -9.0) == -1.0

    kernel = c2.kernel

    @njit
    def via_kernel(xs, ys):
        total = 0.0
        for k in range(xs.shape[0]):
            total += kernel(xs[k], ys[k])
        return total

    assert via_kernel(xs, ys) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("n", [2, 3, 9, 40, 20000])
def test_batch_kernels_match_the_scalar_kernels(n):
    from fuzzyarm.fuzzy.kernels import interp1_batch, interp2_batch

    rng = np.random.default_rng(n)
    # geometric spacing: cells from 1e-6 to 1 wide (exercises the bucket index and its cap)
    grid = np.unique(np.concatenate([[0.0], np.cumsum(np.geomspace(1e-6, 1.0, n - 1))]))
    table = rng.normal(size=grid.size)
    x = np.concatenate([rng.uniform(-0.5, grid[-1] + 0.5, 3000), grid, grid[:-1] + 1e-12])
    out = np.empty_like(x)
    interp1_batch(grid, table, x, out)
    np.testing.assert_allclose(out, [interp1(grid, table, v) for v in x], rtol=0, atol=1e-12)
    table2 = rng.normal(size=(grid.size, 4))
    g1 = np.array([-1.0, 0.0, 0.5, 2.0])
    y = rng.uniform(-2, 3, x.size)
    out2 = np.empty_like(x)
    interp2_batch(grid, g1, table2, x, y, out2)
    assert np.array_equal(
        out2, [interp2(grid, g1, table2, a, b) for a, b in zip(x, y, strict=True)]
    )


@pytest.mark.parametrize("accumulation", ["sum", "bsum", "nsum"])
def test_additive_accumulations_compile_exactly(build, accumulation):
    ctl = build.fikm(accumulation=accumulation)
    c = ctl.compile(check_points=2000)
    assert c.kind == "multilinear", c.reason
    assert _agree(ctl, c, 2000) <= 1e-12


def test_numpy_scalars_and_ints_take_the_scalar_path(fikm):
    c = fikm.compile()
    expected = fikm.evaluate({"c": 0.55, "dx": 0.015})["dtheta"]
    got = c.evaluate({"c": np.float64(0.55), "dx": np.float32(0.015)})["dtheta"]
    assert type(got) is float and got == pytest.approx(expected, abs=1e-9)
    assert type(c(np.float64(0.55), 0)) is float
    assert c(1, 0) == c(1.0, 0.0)
    assert type(fikm.evaluate({"c": np.float64(0.55), "dx": 0})["dtheta"]) is float
