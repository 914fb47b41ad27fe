"""``fuzzyarm flc export``: files, the --json contract, --verify, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzyarm.cli import main


def test_export_json_lists_the_files_strategy_and_bound(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["flc", "export", "fikm_element", "--target", "c99-fixed", "--out", str(out),
                 "--name", "fikm", "--bits", "32", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["files"] == [str(out / f) for f in ("fikm.h", "fikm.c", "fikm_main.c")]
    assert info["strategy"] == "table" and info["exact"] is True and info["bits"] == 32
    assert set(info["max_error_bound"]) == {"dtheta"}
    assert 0 < info["max_error_bound"]["dtheta"] < 1e-8
    assert all((out / f).is_file() for f in ("fikm.h", "fikm.c", "fikm_main.c"))


def test_exact_float_export_states_a_zero_bound(tmp_path, capsys):
    assert main(["flc", "export", "joint1_error_only", "--target", "c99", "--out",
                 str(tmp_path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["max_error_bound"] == {"u": 0.0}
    assert [p.rsplit("/", 1)[1] for p in info["files"]] == [
        "joint1_error_only.h", "joint1_error_only.c", "joint1_error_only_main.c"]


def test_verify_through_the_console_script(cc, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "fuzzyarm", "flc", "export", "amplification",
                           "--target", "c99-fixed", "--out", str(tmp_path), "--verify", "200"],
                          capture_output=True, text=True, check=True)
    assert "strategy     table (exact)" in proc.stdout
    assert "rho:" in proc.stdout and ": ok" in proc.stdout
    proc = subprocess.run([sys.executable, "-m", "fuzzyarm", "flc", "export", "speed",
                           "--target", "c99", "--out", str(tmp_path), "--verify", "50", "--json"],
                          capture_output=True, text=True, check=True)
    checked = json.loads(proc.stdout)["verification"]
    assert all(checked["passed"].values()) and checked["points"] > 50


def test_a_file_in_the_way_is_one_line_error(tmp_path, capsys):
    (tmp_path / "x").write_text("")
    assert main(["flc", "export", "speed", "--target", "c99", "--out",
                 str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and "Traceback" not in err


@pytest.mark.parametrize("bits", ["8", "16", "32"])
def test_bits_choices(tmp_path, capsys, bits):
    assert main(["flc", "export", "speed", "--target", "c99-fixed", "--bits", bits, "--out",
                 str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["bits"] == int(bits)


@pytest.mark.parametrize("file", ["tipper_matlab.fis", "fan_jfuzzylogic.fcl"])
def test_other_tools_controllers_export_as_lookups_within_their_bound(cc, tmp_path, capsys,
                                                                      file):
    path = Path(__file__).parents[1] / "fuzzy" / "data" / file
    assert main(["flc", "export", str(path), "--target", "c99-fixed", "--out", str(tmp_path),
                 "--resolution", "41", "--verify", "200", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["exact"] is False
    for name, bound in info["max_error_bound"].items():
        assert info["verification"]["error"][name] <= bound  # the measured part holds here
