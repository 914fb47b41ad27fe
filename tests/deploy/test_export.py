"""C99 export: every shipped controller and small built ones, both forms, compiled with the
system C compiler and compared with the engine (fuzzyarm.deploy.verify)."""

from __future__ import annotations

import math
import re
import subprocess

import numpy as np
import pytest

from fuzzyarm.deploy import export_controller, verify
from fuzzyarm.deploy.fixed import fixed_table
from fuzzyarm.deploy.table import export_table
from fuzzyarm.deploy.verify import build, run_rows
from fuzzyarm.fuzzy import (
    And,
    Controller,
    InputVariable,
    Is,
    OutputVariable,
    Rule,
    RuleBlock,
    Singleton,
    Term,
)
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError, InputError

FORMS = (("c99", None), ("c99-fixed", 16), ("c99-fixed", 32))
NAMES = (*shipped.CONTROLLERS, "gappy", "smooth", "cube")  # conftest.BUILT


@pytest.mark.parametrize("target,bits", FORMS, ids=["c99", "fixed16", "fixed32"])
@pytest.mark.parametrize("name", NAMES)
def test_export_compiles_strictly_and_agrees_with_the_engine(exported, controller, name, target,
                                                            bits):
    export, checked = exported(name, target, bits)
    assert checked.ok, checked.as_dict()
    assert set(checked.error) == set(controller(name).output_names)
    for out, bound in export.max_error_bound.items():
        if export.table.exact and target == "c99":
            assert bound == 0.0
            lo, hi = controller(name).variable(out).range
            assert checked.error[out] <= 1e-9 * (hi - lo)  # the "within 1e-9 of range"
        else:
            assert checked.error[out] <= bound + 1e-12
    assert checked.points > 400  # random + breakpoints + corners + range edges


@pytest.mark.parametrize("name", NAMES)
def test_fixed_point_sources_hold_no_floating_point_type(controller, name):
    export = export_controller(controller(name), "c99-fixed", bits=16, resolution=41)
    for file in (f"{export.name}.c", f"{export.name}.h"):
        tokens = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", export.files[file]))
        assert not tokens & {"float", "double", "NAN", "math"}, file
        assert "#include <math.h>" not in export.files[file]
        assert "malloc" not in tokens


def test_sources_have_no_mutable_globals_and_const_tables(controller):
    export = export_controller(controller("fikm_element"), "c99")
    source = export.files["fikm_element.c"]
    top_level = [line for line in source.splitlines()
                 if re.match(r"^(static\s+)?[A-Za-z_][\w\s\*]*\[.*\]\s*=", line)]
    assert top_level and all(" const " in line for line in top_level)
    assert "malloc" not in source


def test_the_bound_is_not_vacuous_at_a_steep_edge(exported):
    # amplification's oscillation terms switch over 0.002 (3.499..3.501): 16-bit input rounding
    # moves a point across much of that edge, and the probes at ±0.499 step find it
    export, checked = exported("amplification", "c99-fixed", 16)
    bound = export.max_error_bound["rho"]
    assert 0.5 * bound < checked.error["rho"] <= bound


def test_more_bits_give_a_smaller_bound(controller):
    table = export_table(controller("fikm_element"))
    bounds = [fixed_table(table, bits).bound["dtheta"] for bits in (8, 16, 32)]
    assert bounds[0] > 100 * bounds[1] > 100 * 100 * bounds[2] > 0


# ------------------------------------------------------------------ drivers, NaN, clamping


def _driver(cc, tmp_path, export):
    export.write(tmp_path)
    return build(tmp_path, [f"{export.name}.c", f"{export.name}_main.c"], "drv")


@pytest.mark.parametrize("target", ["c99", "c99-fixed"])
def test_no_rule_fired_prints_nan_and_inputs_are_clamped(cc, controller, tmp_path, target):
    ctl = controller("gappy")
    export = export_controller(ctl, target, resolution=41)
    exe = _driver(cc, tmp_path, export)
    rows = np.array([[0.75], [1.0], [5.0], [-0.9], [-7.0], [0.25]])
    got = run_rows(exe, rows)[:, 0]
    assert np.isnan(got[:3]).all()  # x >= 0.5: no rule fires; out of range clamps to 1
    step = 2.0 ** -14 if target == "c99-fixed" else 1e-12
    assert got[3] == pytest.approx(-2.0, abs=step) and got[4] == got[3]  # clamped to -1
    assert got[5] == pytest.approx(2.0, abs=step)
    text = (tmp_path / "gappy_main.c").read_text()
    assert "nan" in text and "stdin" in text


def test_finite_default_is_written_where_no_rule_fires(cc, controller, tmp_path):
    ctl = controller("gappy")
    u = ctl.outputs[0]
    filled = Controller("filled", list(ctl.inputs),
                        [OutputVariable("u", u.range, list(u.terms), default=0.5)],
                        list(ctl.blocks))
    export = export_controller(filled, "c99", resolution=41)
    got = run_rows(_driver(cc, tmp_path, export), np.array([[0.75], [1.0]]))
    assert got[:, 0] == pytest.approx([0.5, 0.5])


def test_nan_input_gives_nan_output_in_both_drivers(cc, controller, tmp_path):
    for target in ("c99", "c99-fixed"):
        name = "j_" + target.replace("-", "_")
        export = export_controller(controller("joint1_error_only"), target, name=name)
        got = run_rows(_driver(cc, tmp_path, export), np.array([[math.nan], [0.0]]))
        assert np.isnan(got[0, 0]) and got[1, 0] == pytest.approx(0.0, abs=1e-3)


def test_driver_reports_a_malformed_line(cc, controller, tmp_path):
    export = export_controller(controller("fikm_element"), "c99")
    exe = _driver(cc, tmp_path, export)
    done = subprocess.run([str(exe)], input="0.1 0.01\n\n0.2 oops\n", capture_output=True,
                          text=True)
    assert done.returncode == 1
    assert "line 3: expected 2 numbers" in done.stderr
    assert len(done.stdout.splitlines()) == 1  # the good first row was answered, blank skipped


def test_multi_output_order_and_names(cc, controller, tmp_path):
    export = export_controller(controller("speed"), "c99")
    header = export.files["speed.h"]
    assert "void speed_evaluate(double in_" in header
    outs = re.findall(r"double \*out_(\w+)", header)
    assert outs == list(controller("speed").output_names)
    got = run_rows(_driver(cc, tmp_path, export), np.array([[0.3]]))
    ref = controller("speed").evaluate({controller("speed").input_names[0]: 0.3})
    assert got[0] == pytest.approx([ref[o] for o in outs], abs=1e-12)


def test_lookup_header_states_the_reason_and_measured_error(controller):
    export = export_controller(controller("smooth"), "c99", resolution=41)
    header = " ".join(export.files["smooth.h"].replace(" * ", " ").split())
    assert "lookup (41 x 41 grid points, resolution 41)" in header
    assert "not continuous piecewise-linear" in header
    assert "measured, not proven" in header
    assert export.max_error_bound["u"] == export.table.table_error["u"] > 0
    fixed = export_controller(controller("smooth"), "c99-fixed", resolution=41)
    assert fixed.max_error_bound["u"] > fixed.fixed.proven["u"] > 0


def test_awkward_names_become_distinct_identifiers(cc):
    x = InputVariable.partition("x-rate", (-1.0, 1.0), (-1.0, 1.0), ("T0", "T1"))
    y = InputVariable.partition("X_rate", (-1.0, 1.0), (-1.0, 1.0), ("T0", "T1"))
    u = OutputVariable("u", (-1.0, 1.0), [Term("A", Singleton(-1.0)), Term("B", Singleton(1.0))])

    rules = [Rule(And(Is("x-rate", f"T{i}"), Is("X_rate", f"T{j}")), (("u", "AB"[i ^ j]),))
             for i in range(2) for j in range(2)]
    ctl = Controller("my-controller.2", [x, y], [u], [RuleBlock("r", rules)])
    export = export_controller(ctl, "c99-fixed")
    assert export.name == "my_controller_2"
    assert export.table.c_inputs[0] != export.table.c_inputs[1]
    assert verify(export, 50).ok


def test_user_mistakes_are_input_errors(controller):
    ctl = controller("joint1_error_only")
    with pytest.raises(InputError, match="`target`"):
        export_controller(ctl, "c89")
    for bad in ("1x", "int", "a-b", "", "fa", "FA"):
        with pytest.raises(InputError, match="`name`"):
            export_controller(ctl, "c99", name=bad)
    with pytest.raises(InputError, match="`bits`"):
        export_controller(ctl, "c99-fixed", bits=12)
    with pytest.raises(InputError, match="`resolution`"):
        export_controller(ctl, "c99", resolution=1)
    with pytest.raises(DefinitionError, match="one 8-bit step"):
        export_controller(ctl, "c99-fixed", bits=8)  # breakpoints 0.0025 and 0 collide


def test_write_reports_an_unwritable_folder(controller, tmp_path):
    export = export_controller(controller("joint1_error_only"), "c99")
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="cannot write there"):
        export.write(tmp_path / "file" / "sub")


def test_a_plain_lookup_table_can_be_asked_for(cc, controller):
    # the report's §6.5 proposal: a uniform table, no breakpoints, so a measured error
    export = export_controller(controller("fikm_element"), "c99", resolution=21, lookup=True)
    assert not export.table.exact and "uniform lookup" in export.table.reason
    assert [len(g) for g in export.table.grids] == [21, 21]
    assert export.max_error_bound["dtheta"] > 0
    assert verify(export, 200).ok
