"""`fuzzyarm ik simulate`: the issue's example, JSON fields, defaults, files and errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.cli.ik_simulate import METHODS, parse_option
from fuzzyarm.ik import SOLVERS
from fuzzyarm.sim import SimResult

EXAMPLE = ["ik", "simulate", "--robot", "planar2", "--q0=-2.0,2.2", "--via", "60,0",
           "--target", "30,30", "--trajectory", "ellipse3", "--method", "dls", "--rate", "40",
           "--t-set", "5", "--t-end", "7"]
FIELDS = {"max_error", "integral_error", "final_error", "settling_time", "status", "step_us"}


def run_json(capsys, argv):
    assert main([*argv, "--json"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1
    return json.loads(out[0])


def test_methods_mirror_the_solver_registry():
    assert METHODS == tuple(SOLVERS)


def test_issue_example_with_plot_and_save(capsys, tmp_path):
    plot, save = tmp_path / "run.png", tmp_path / "run.csv"
    doc = run_json(capsys, [*EXAMPLE, "--plot", str(plot), "--save", str(save)])
    assert FIELDS <= set(doc)
    assert doc["status"] == "ok" and doc["cycles"] == 280
    assert doc["final_error"] < 1e-3 and doc["settling_time"] == 0.0 and doc["step_us"] > 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert SimResult.load(save).metrics()["max_error"] == pytest.approx(doc["max_error"])


def test_negative_vectors_in_both_forms(capsys):
    spaced = [a for a in EXAMPLE if not a.startswith("--q0")] + ["--q0", "-2.0,2.2"]
    assert run_json(capsys, spaced)["max_error"] == run_json(capsys, EXAMPLE)["max_error"]
    target = ["ik", "simulate", "--robot", "planar2", "--trajectory", "linear", "--target"]
    a = run_json(capsys, [*target, "-35,15"])
    b = run_json(capsys, [*target[:-1], "--target=-35,15"])
    assert a["status"] == "ok" and a["final_error"] < 1e-3
    assert a["max_error"] == b["max_error"] and a["integral_error"] == b["integral_error"]


@pytest.mark.parametrize("robot", ["planar2", "planar3", "sm2-planar3", "sm2"])
def test_every_preset_has_a_default_demo(capsys, robot):
    doc = run_json(capsys, ["ik", "simulate", "--robot", robot, "--method", "dls"])
    assert doc["status"] == "ok" and doc["final_error"] < 1e-3 and doc["robot"] == robot


def test_a_user_target_gets_a_straight_path(capsys):
    doc = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--target=-35,15"])
    assert doc["trajectory"] == "linear-profile"
    doc = run_json(capsys, ["ik", "simulate", "--robot", "planar3", "--via", "70,0",
                            "--target", "40,30"])
    assert doc["trajectory"] == "ellipse3" and doc["status"] == "ok"


def test_sm2_targets_with_three_or_six_values(capsys):
    base = ["ik", "simulate", "--robot", "sm2", "--trajectory", "linear-profile"]
    three = run_json(capsys, [*base, "--target", "60,20,10"])
    assert three["status"] == "ok" and three["final_orientation_error"] < 1e-6
    six = run_json(capsys, [*base, "--target", "60,20,10,4.9,0.1,0.2"])
    assert six["status"] == "ok" and six["final_orientation_error"] < 1e-6


def test_unreachable_target_is_a_status(capsys):
    doc = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--target", "90,10",
                            "--trajectory", "linear", "--method", "pinv"])
    assert doc["status"] == "unreachable" and doc["settling_time"] is None


def test_joint_interpolation_and_options(capsys):
    doc = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--interp", "joint",
                            "--target", "-1.0,1.5", "--method", "dls", "--option",
                            "damping=2"])
    assert doc["status"] == "ok" and doc["interp"] == "joint"


def test_final_position_in_joint_space(capsys):
    cart = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--target-q=-1.0,1.5"])
    joint = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--interp", "joint",
                              "--target-q=-1.0,1.5"])
    assert cart["interp"] == "cartesian" and joint["interp"] == "joint"
    for doc in (cart, joint):
        assert doc["status"] == "ok" and doc["final_error"] < 1e-3
    assert cart["max_path_deviation"] < joint["max_path_deviation"]  # a straight line is easier


def test_mode_1_fixed_number_of_steps(capsys):
    doc = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--steps", "50"])
    assert doc["mode"] == 1 and doc["cycles"] == 50 and doc["t_end"] == doc["t_set"] == 5.0
    assert doc["rate"] == pytest.approx(10.0)


def test_the_ramp_time_shapes_the_velocity_profile(capsys, tmp_path):
    """--t-ramp: a longer ramp reaches the same target with a slower start (the reference
    at t = 0.5 s has moved less), for the Cartesian, three-point and joint paths."""
    for extra in ([], ["--via", "60,0", "--trajectory", "ellipse3"],
                  ["--interp", "joint", "--target-q", "-1.0,1.5"]):
        moved = []
        for ramp in ("0.2", "2.0"):
            saved = tmp_path / f"run{ramp}.npz"
            doc = run_json(capsys, ["ik", "simulate", "--robot", "planar2", "--q0=-2.0,2.2",
                                    *(["--target", "30,30"] if not extra else []), *extra,
                                    "--t-ramp", ramp, "--save", str(saved)])
            assert doc["status"] == "ok"
            run = SimResult.load(saved)
            k = int(np.searchsorted(run.t, 0.5))
            moved.append(np.linalg.norm(run.x_ref[k] - run.x_ref[0]))
        assert moved[1] < 0.5 * moved[0]


@pytest.mark.parametrize("ramp", ["3", "-1", "nan"])
def test_a_ramp_beyond_half_the_motion_time_is_refused(capsys, ramp):
    assert main(["ik", "simulate", "--robot", "planar2", "--t-ramp", ramp]) == 2
    assert "t_ramp must be in [0, t_set/2]" in capsys.readouterr().err


def test_a_saved_run_is_re_evaluated_and_re_plotted(capsys, tmp_path):
    saved = tmp_path / "run.npz"
    fresh = run_json(capsys, [*EXAMPLE, "--method", "fikm", "--save", str(saved)])
    plot = tmp_path / "again.svg"
    again = run_json(capsys, ["ik", "simulate", "--load", str(saved), "--plot", str(plot)])
    for key in ("max_error", "integral_error", "final_error", "settling_time", "oscillation"):
        assert again[key] == fresh[key]
    assert again["method"] == "fikm" and plot.read_text().lstrip().startswith("<?xml")


@pytest.mark.parametrize("scheme", ["1", "2", "3"])
@pytest.mark.parametrize("robot", ["planar2", "planar3", "sm2-planar3", "sm2"])
def test_fikm_every_scheme_on_every_preset(capsys, robot, scheme):
    doc = run_json(capsys, ["ik", "simulate", "--robot", robot, "--method", "fikm",
                            "--scheme", scheme])
    assert doc["status"] == "ok" and doc["method"] == "fikm" and doc["cycles"] == 280
    assert np.isfinite(doc["max_error"]) and doc["step_us"] > 0
    if scheme != "1":  # schemes 2 and 3 servo to the target (scheme 1 may keep oscillating)
        assert doc["final_error"] < 1e-3


def test_file_robot(capsys, tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text("type: planar\nlengths: [30, 20, 10]\nq_home: [0.3, 0.6, 0.4]\n")
    doc = run_json(capsys, ["ik", "simulate", "--robot", str(path), "--method", "sdls"])
    assert doc["status"] == "ok" and doc["robot"] == "arm"


TREE_URDF = """<?xml version="1.0"?>
<robot name="tree">
  <link name="base"/><link name="upper"/><link name="fore"/><link name="camera"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="40 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="mount" type="fixed"><parent link="base"/><child link="camera"/></joint>
</robot>
"""


def test_urdf_tree_needs_and_takes_a_tip(capsys, tmp_path):
    pytest.importorskip("yourdfpy")
    path = tmp_path / "tree.urdf"
    path.write_text(TREE_URDF)
    assert main(["ik", "simulate", "--robot", str(path)]) == 2
    assert "choose a tip link" in capsys.readouterr().err
    doc = run_json(capsys, ["ik", "simulate", "--robot", str(path), "--tip", "fore",
                            "--q0", "0.3,0.5"])
    assert doc["status"] == "ok" and doc["robot"] == "tree"
    assert main(["ik", "simulate", "--tip", "fore"]) == 2
    assert "URDF robots only" in capsys.readouterr().err


def test_human_readable_output(capsys):
    assert main(["ik", "simulate", "--robot", "planar2", "--t-end", "6"]) == 0
    out = capsys.readouterr().out
    assert "max error" in out and "240 cycles" in out


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "puma"], "neither a preset"),
    (["--target", "1,2,3"], "needs 2 values"),
    (["--q0", "1,2,3"], "has 2 joints"),
    (["--robot", "planar3", "--trajectory", "ellipse3", "--target", "30,30"], "--via"),
    (["--interp", "joint", "--trajectory", "ellipse3"], "Cartesian only"),
    (["--scheme", "2"], "fikm only"),
    (["--option", "damping"], "KEY=VALUE"),
    (["--option", "dampnig=1"], "unknown option"),
    (["--t-end", "3"], "--t-end"),
    (["--rate", "1e9"], "cycles"),
    (["--target", "30,30", "--target-q", "1,1"], "either"),
    (["--interp", "joint"], "--target-q"),
    (["--steps", "0"], "steps"),
    (["--load", "missing.npz"], "not found"),
    (["--method", "fikm", "--option", "s=abc"], "`s` must be a number"),
    (["--method", "fikm", "--option", "error_breakpoints=0.01,0.02"], "3 numbers"),
])
def test_user_errors_are_one_line(capsys, argv, message):
    assert main(["ik", "simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_unwritable_outputs_are_one_line_errors(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    for option, name in (("--save", "run.csv"), ("--plot", "run.png")):
        assert main(["ik", "simulate", option, str(blocker / name)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"fuzzyarm: error: {option}") and err.count("\n") == 1


def test_parse_option_types():
    assert parse_option("damping=0.5") == ("damping", 0.5)
    assert parse_option("max-steps=3") == ("max_steps", 3)
    assert parse_option("filter=off") == ("filter", False)
    assert parse_option("name=abc") == ("name", "abc")
    assert np.isinf(parse_option("x=inf")[1])
    assert parse_option("error_breakpoints=0.002,0.01,0.05") == (
        "error_breakpoints", (0.002, 0.01, 0.05))
