"""The closed-form 2-link IK (EQ 3-4, Figure 16): both configurations, the CLI method, and
the FIKM's converged pose against it."""

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments.fikm import data, runs
from fuzzyarm.ik import make_solver
from fuzzyarm.ik.analytic import reachable, solutions, solve
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset

JOINT_TOL = 1e-4
"""rad: the FIKM's final pose against the analytic solution. Its final tip error is below the
steady-state tolerance 1e-3 in (SPEC §4.7.4); at the benchmark targets 1e-3 in moves the
2-link joints by at most ≈ 1e-4 rad (measured 2.3e-5 rad at 2.2e-4 in on #3)."""


def _angle_gap(a, b) -> float:
    """Largest joint difference [rad] modulo 2π."""
    return float(np.abs(np.remainder(np.asarray(a) - b + np.pi, 2 * np.pi) - np.pi).max())


def test_both_solutions_reach_the_target_and_mirror_each_other():
    robot = preset("planar2")
    rng = np.random.default_rng(3)
    for _ in range(50):
        r, phi = rng.uniform(1.0, 79.9), rng.uniform(-np.pi, np.pi)
        x, y = r * np.cos(phi), r * np.sin(phi)
        both = solutions(40.0, 40.0, x, y)
        for q in both.values():
            np.testing.assert_allclose(robot.fk(q), [x, y], atol=1e-9)
        down, up = both["down"], both["up"]
        assert down[1] >= 0 >= up[1] and up[1] == -down[1]
        beta = np.arctan2(40 * np.sin(down[1]), 40 + 40 * np.cos(down[1]))
        assert _angle_gap(up[0], down[0] + 2 * beta) < 1e-12  # (θ1 + 2β, −θ2)
    # elbow up: for a target on +x the elbow lies above the axis
    assert robot.joint_positions(solve(40, 40, 60, 0, "up"))[1][1] > 0
    assert not reachable(40, 40, 90, 10) and reachable(40, 30, 10, 0)
    assert not reachable(40, 30, 5, 0)


def test_the_solver_needs_a_two_link_arm_and_a_known_elbow():
    with pytest.raises(InputError, match="planar 2-link arm"):
        make_solver("analytic", preset("planar3"))
    with pytest.raises(InputError, match="elbow"):
        make_solver("analytic", preset("planar2"), elbow="left")


@pytest.mark.parametrize("elbow", ["down", "up"])
def test_ik_simulate_analytic_tracks_exactly(elbow, capsys):
    assert main(["ik", "simulate", "--method", "analytic", "--elbow", elbow, "--target",
                 "30,30", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["method"] == "analytic" and doc["max_error"] < 1e-9


def test_ik_simulate_analytic_errors(capsys):
    assert main(["ik", "simulate", "--method", "analytic", "--target", "90,10"]) == 2
    assert "the target (90, 10) is unreachable" in capsys.readouterr().err
    assert main(["ik", "simulate", "--robot", "planar3", "--method", "analytic"]) == 2
    assert "planar 2-link arm" in capsys.readouterr().err
    assert main(["ik", "simulate", "--method", "dls", "--elbow", "up"]) == 2
    assert "--method analytic only" in capsys.readouterr().err


def test_the_fikm_converges_to_one_of_the_two_analytic_solutions():
    """Every 2-link benchmark, scheme 3: the final pose is an EQ 3-4 solution within
    JOINT_TOL; the FIKM keeps the start's elbow except on #4, which passes the folded pose."""
    configs = {}
    for bench in data.benchmarks("planar2"):
        q = runs.simulate_benchmark(bench, scheme=3).q[-1]
        gaps = {k: _angle_gap(q, v) for k, v in solutions(40.0, 40.0, *bench.target).items()}
        best = min(gaps, key=gaps.get)
        assert gaps[best] < JOINT_TOL, (bench.label, gaps)
        configs[bench.number] = best
    assert {k for k, v in configs.items() if v == "up"} == {4}
