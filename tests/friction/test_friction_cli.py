"""``fuzzyarm friction run``: JSON fields, options and errors."""

import json

import pytest

from fuzzyarm.cli import main


def run_json(capsys, *args):
    assert main(["friction", "run", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_reports_every_driven_joint(capsys):
    data = run_json(capsys, "--controller", "fuzzy-e", "--duration", "5")
    assert [j["joint"] for j in data["joints"]] == [1, 2, 3]
    for joint in data["joints"]:
        for key in ("steady_state_error_deg", "dynamic_error", "max_error_deg"):
            assert joint[key] >= 0.0
        assert isinstance(joint["hunting"], bool)
    assert {r["direction"] for r in data["runs"]} == {"N1->N2", "N2->N1"}


def test_friction_scale_changes_the_plant_not_the_controller(capsys, tmp_path):
    nominal = run_json(capsys, "--controller", "pd", "--duration", "10")
    scaled = run_json(capsys, "--controller", "pd", "--duration", "10",
                      "--friction-scale", "1.3", "--payload", "3")
    assert nominal["joints"] != scaled["joints"]
    plot = tmp_path / "run.png"
    assert main(["friction", "run", "--controller", "pid", "--plot", str(plot)]) == 0
    assert plot.stat().st_size > 1000
    assert "average" in capsys.readouterr().out


@pytest.mark.parametrize("args", [["--friction-scale", "-1"], ["--payload", "nan"]])
def test_bad_values_are_one_line_errors(capsys, args):
    assert main(["friction", "run", "--controller", "pd", *args]) == 2
    assert "error" in capsys.readouterr().err
