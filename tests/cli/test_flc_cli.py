"""The `fuzzyarm flc` commands: eval (single and CSV batch), convert, compile, plot, errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.fuzzy import load
from fuzzyarm.infra import shipped

EXAMPLES = shipped.DATA / "controllers"
JOINT1 = str(EXAMPLES / "joint1_error_only.fcl")
FIKM = str(EXAMPLES / "fikm_element.fcl")


def test_eval_json_prints_one_object_with_the_report_value():
    # through the console script, as a user types it
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyarm", "flc", "eval", JOINT1, "--input", "e=0.001", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    result = json.loads(proc.stdout)
    assert list(result) == ["u"]
    assert result["u"] == pytest.approx(0.12808, abs=5e-6)


def test_eval_two_inputs_plain_text_and_negative_values(capsys):
    assert main(["flc", "eval", FIKM, "--input", "c=-0.3", "--input", "dx=0.01"]) == 0
    assert capsys.readouterr().out == "dtheta = -0.0291666666667\n"
    assert main(["flc", "eval", JOINT1, "--input", "e=-0.05", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["u"] == pytest.approx(-0.82205, abs=5e-6)


def test_eval_batch_csv_to_file_and_stdout(tmp_path, capsys):
    src = tmp_path / "in.csv"
    src.write_text("dx,c\n0.005,0.8\n0.015,0.55\n0.01,-1.0\n")  # any column order
    out = tmp_path / "out.csv"
    assert main(["flc", "eval", FIKM, "--csv", str(src), "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "c,dx,dtheta"  # inputs in controller order, then outputs
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    assert [r[:2] for r in rows] == [[0.8, 0.005], [0.55, 0.015], [-1.0, 0.01]]
    assert [r[2] for r in rows] == pytest.approx([0.00625, 0.0328125, -0.0145833], abs=1e-7)
    assert "wrote" in capsys.readouterr().err
    assert main(["flc", "eval", FIKM, "--csv", str(src)]) == 0
    assert capsys.readouterr().out.splitlines() == lines


def test_convert_round_trip_preserves_behaviour(tmp_path, capsys):
    fis = tmp_path / "joint1.fis"
    back = tmp_path / "joint1.fcl"
    assert main(["flc", "convert", JOINT1, str(fis)]) == 0
    assert main(["flc", "convert", str(fis), str(back)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert "Type='sugeno'" in fis.read_text()
    original, again = load(JOINT1), load(back)
    assert again.outputs == original.outputs and again.rules == original.rules
    xs = np.linspace(*original.inputs[0].range, 1001)  # shoulders read back as ramps
    for s, t in zip(again.inputs[0].terms, original.inputs[0].terms, strict=True):
        np.testing.assert_array_equal(s.mf.degrees(xs), t.mf.degrees(xs))
    for e in (-0.3, -0.01, 0.0, 0.001, 0.0026, 0.05):
        assert again.evaluate({"e": e}) == original.evaluate({"e": e})


def test_compile_reports_kind_error_and_memory(capsys):
    assert main(["flc", "compile", FIKM]) == 0
    out = capsys.readouterr().out
    assert "multilinear (exact)" in out and "c 7 x dx 11 points" in out
    assert main(["flc", "compile", FIKM, "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "multilinear" and info["exact"] is True
    assert info["max_error"] < 1e-12 and info["memory_bytes"] > 0
    assert info["grid"] == {"c": 7, "dx": 11}


def test_compile_lookup_for_a_mamdani_controller(capsys):
    fan = str(Path(__file__).resolve().parents[1] / "fuzzy" / "data" / "fan_jfuzzylogic.fcl")
    assert main(["flc", "compile", fan, "--resolution", "41", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "lookup" and info["exact"] is False
    assert info["reason"]
    assert 0 < info["max_error"] < 100  # measured, in the output's unit (fan speed, %)


def test_plot_writes_memberships_and_surface(tmp_path, capsys):
    out = tmp_path / "fikm.png"
    assert main(["flc", "plot", FIKM, "-o", str(out)]) == 0
    surface = tmp_path / "fikm_surface.png"
    for path in (out, surface):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert capsys.readouterr().out.split() == ["wrote", str(out), "wrote", str(surface)]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["flc", "eval", JOINT1, "--input", "x=1"], "unknown input 'x' (inputs: e)"),
        (["flc", "eval", JOINT1, "--input", "e=nan"], "the value must be finite"),
        (["flc", "eval", JOINT1, "--input", "e=abc"], "expected a number after '='"),
        (["flc", "eval", JOINT1, "--input", "e"], "expected NAME=VALUE"),
        (["flc", "eval", JOINT1, "--input", "e=1", "--input", "e=2"], "given twice"),
        (["flc", "eval", FIKM, "--input", "c=1"], "missing --input for dx"),
        (["flc", "eval", FIKM], "give the inputs (--input c=VALUE --input dx=VALUE)"),
        (["flc", "eval", "nope.fcl", "--input", "e=1"], "nope.fcl: no such file"),
        (["flc", "eval", "ctl.xml", "--input", "e=1"], "unknown controller file type '.xml'"),
        (["flc", "convert", FIKM, "x.yaml"], "unknown controller file type '.yaml'"),
        (["flc", "compile", FIKM, "--resolution", "1"], "--resolution must be at least 2"),
        (["flc", "plot", FIKM, "-o", "x.png", "--output", "zz"], "unknown output 'zz'"),
    ],
)
def test_user_mistakes_are_one_line_errors(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("fuzzyarm: error: ")
    assert message in err


def test_malformed_file_and_csv_errors_name_the_place(tmp_path, capsys):
    bad = tmp_path / "bad.fcl"
    bad.write_text(Path(JOINT1).read_text().replace("TERM PS := (0, 0)", "TERM PS = (0, 0)"))
    assert main(["flc", "eval", str(bad), "--input", "e=0"]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:27:13: expected ':=' after TERM name, got '='" in err
    csv = tmp_path / "in.csv"
    for text, message in [
        ("e\n0.1\nx\n", "in.csv:3: e: expected a number, got 'x'"),
        ("e\n0.1\nnan\n", "in.csv:3: e: the value must be finite"),
        ("f\n0.1\n", "in.csv:1: header must name each input once (e); got f"),
        ("e\n0.1,2\n", "in.csv:2: expected 1 values, got 2"),
        ("", "empty file"),
    ]:
        csv.write_text(text)
        assert main(["flc", "eval", JOINT1, "--csv", str(csv)]) == 2
        assert message in capsys.readouterr().err
    assert main(["flc", "eval", JOINT1, "--csv", str(csv), "--json"]) == 2
    assert "without --input and --json" in capsys.readouterr().err
    assert main(["flc", "eval", JOINT1, "--input", "e=0", "--out", "o.csv"]) == 2
    assert "--out needs --csv" in capsys.readouterr().err
