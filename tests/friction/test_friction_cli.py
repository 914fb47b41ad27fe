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
    for joint in data["joints"]:  # the joint values are the means over both directions
        runs = [r for r in data["runs"] if r["joint"] == joint["joint"]]
        assert len(runs) == 2
        for key in ("steady_state_error_deg", "dynamic_error", "max_error_deg"):
            assert joint[key] == pytest.approx((runs[0][key] + runs[1][key]) / 2)
        assert joint["hunting"] == (runs[0]["hunting"] or runs[1]["hunting"])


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


@pytest.mark.parametrize("name", ["run.txt", "folder", "afile/run.png"])
def test_unwritable_plot_is_a_one_line_error_before_running(capsys, tmp_path, name):
    (tmp_path / "folder.png").mkdir()
    (tmp_path / "afile").write_text("not a folder")
    target = tmp_path / ("folder.png" if name == "folder" else name)
    assert main(["friction", "run", "--controller", "pd", "--plot", str(target)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # rejected before any simulation output
    assert captured.err.startswith("fuzzyarm: error: --plot") and captured.err.count("\n") == 1


def test_unwritable_study_folder_is_a_one_line_error(capsys, tmp_path):
    (tmp_path / "afile").write_text("not a folder")
    out = tmp_path / "afile" / "sub"
    assert main(["friction", "study", "--quick", "--no-progress", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fuzzyarm: error: --out") and err.count("\n") == 1


@pytest.mark.parametrize(("text", "message"), [
    ("{bad", ":1:2: "),                                           # file:line:column
    ('{"controllers": {"pd": [{"gains": {}}]}}', "one entry per joint"),
    ('{"controllers": {"pd": [{"gains": {"kp": 1}}, {}, {}]}}', "joint 1: missing gain"),
])
def test_bad_tuning_file_is_a_one_line_error(capsys, tmp_path, text, message):
    path = tmp_path / "tuned.json"
    path.write_text(text)
    assert main(["friction", "run", "--controller", "pd", "--tuned", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_report_parameter_set_runs_its_tuning_and_reports_the_limits(capsys):
    data = run_json(capsys, "--controller", "fuzzy-e", "--params", "report")
    default = run_json(capsys, "--controller", "fuzzy-e")
    assert data["params"] == "report" and default["params"] == "default"
    assert data["joints"] != default["joints"]
    for joint in (*data["joints"], *default["joints"]):
        for key in ("torque_ripple", "ripple_worst", "ripple_limit", "rest_stiffness",
                    "stiffness_limit"):
            assert joint[key] > 0.0
        assert set(joint["limits_broken"]) <= {"hunting", "ripple", "stiffness"}
        assert ("stiffness" in joint["limits_broken"]) == (
            joint["rest_stiffness"] > joint["stiffness_limit"])
    # K_j held at the report's value: the rest stiffness is far beyond the cap, and said so
    assert all("stiffness" in j["limits_broken"] for j in data["joints"])
    assert all(j["limits_broken"] == [] for j in default["joints"])
    assert all("rest_stiffness" in r and "torque_ripple" in r for r in data["runs"])
    assert main(["friction", "run", "--controller", "pd", "--params", "report"]) == 0
    assert "broken: none" in capsys.readouterr().out
