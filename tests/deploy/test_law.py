"""``fuzzyarm friction export``: a joint's whole tuned law as C, equal to the numba law cycle by
cycle and in the closed-loop standard experiment."""

from __future__ import annotations

import json
import math
import re
import subprocess

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.deploy.law import compare_experiment, compare_steps, export_law, load_law
from fuzzyarm.deploy.verify import build
from fuzzyarm.friction.controllers import CONTROLLERS, JointController
from fuzzyarm.infra.errors import InputError


@pytest.mark.parametrize("name", CONTROLLERS)
def test_every_law_compiles_and_matches_the_numba_law_exactly(cc, name):
    export = export_law(name, joint=2)
    law = load_law(export)  # -std=c99 -Wall -Wextra -pedantic -Werror
    checked = compare_steps(law, 400)
    assert checked["max_abs_difference"] == 0.0 < checked["max_abs_torque"]
    assert export.max_error_bound == 0.0
    assert ("_flc.c" in " ".join(export.files)) == name.startswith("fuzzy")


def test_pid_state_is_the_callers_and_reset_clears_it(cc):
    law = load_law(export_law("pid", joint=1))
    ref = JointController(law.export.config)
    state = np.zeros(1)
    for e in (0.01, 0.02, -0.005):
        assert law(state, e, 0.0, 0.0, 0.0, 0.002) == ref.step(e, 0.0, 0.0, 0.0, 0.002)
    assert state[0] == pytest.approx(0.025 * 0.002)
    assert not re.search(r"^static (?!const)[^(\n]*[=;]", law.export.files["pid_j1.c"], re.M)


def test_driver_reads_rows_and_keeps_the_state(cc, tmp_path):
    export = export_law("pid", joint=1, name="law")
    export.write(tmp_path)
    exe = build(tmp_path, ["law.c", "law_main.c"], "drv")
    done = subprocess.run([str(exe)], input="0.01 0 0 0 0.002\n0.01 0 0 0 0.002\n",
                          capture_output=True, text=True, check=True)
    first, second = (float(v) for v in done.stdout.split())
    ref = JointController(export.config)
    assert [first, second] == [ref.step(0.01, 0, 0, 0, 0.002), ref.step(0.01, 0, 0, 0, 0.002)]
    bad = subprocess.run([str(exe)], input="0.01 0 0 0 0.002\n0.01 x\n", capture_output=True,
                         text=True)
    assert bad.returncode == 1 and "row 2" in bad.stderr


def test_standard_experiment_runs_on_the_c_law_with_identical_errors(cc):
    law = load_law(export_law("fuzzy-e", joint=1))
    result = compare_experiment(law)
    assert [r["direction"] for r in result["runs"]] == ["N1->N2", "N2->N1"]
    for run in result["runs"]:
        assert run["max_abs_error_difference"] == 0.0
        assert run["max_abs_torque_difference"] == 0.0
        numba, c = run["steady_state_error_deg"]
        assert c == numba and math.isfinite(c)


def test_cli_writes_the_files_and_json(cc, tmp_path, capsys):
    assert main(["friction", "export", "--controller", "fuzzy-evd", "--joint", "3", "--out",
                 str(tmp_path), "--verify", "100", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    names = [p.rsplit("/", 1)[1] for p in info["files"]]
    assert names == ["fuzzy_evd_j3.h", "fuzzy_evd_j3.c", "fuzzy_evd_j3_flc.h",
                     "fuzzy_evd_j3_flc.c", "fuzzy_evd_j3_main.c"]
    assert info["joint"] == 3 and set(info["gains"]) == {"kp", "kd", "k_scale"}
    assert info["max_error_bound"] == {"tau": 0.0}
    assert info["flc"]["exact"] is True
    assert info["verification"]["max_abs_difference"] == 0.0


def test_bad_arguments_are_input_errors():
    with pytest.raises(InputError, match="`joint`"):
        export_law("fuzzy-e", joint=0)
    with pytest.raises(InputError, match="`controller`"):
        export_law("fuzzy-x")
    with pytest.raises(InputError, match="`name`"):
        export_law("pd", name="a b")
