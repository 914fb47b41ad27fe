"""IK substeps: N solver steps per cycle on the commanded model, and the 6-D tracking it buys."""

import numpy as np
import pytest

from fuzzyarm.experiments.teleop.data import SPATIAL_EXAMPLES
from fuzzyarm.experiments.teleop_tracking import MAX_SHARE, REST_ERROR, brisk_moves, run
from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop.substeps import SubstepSolver, substeps_for


def test_one_substep_is_the_solver_and_n_substeps_chain_from_the_reached_pose():
    robot = preset("sm2")
    q = robot.q_home.copy()
    dx = np.array([1.0, -0.5, 0.5, 0.05, 0.0, -0.05])
    bare, wrapped = make_solver("dls", robot), SubstepSolver(make_solver("dls", robot), robot, 1)
    np.testing.assert_array_equal(wrapped.step(q, dx), bare.step(q, dx))
    solver, reference = SubstepSolver(make_solver("dls", robot), robot, 3), make_solver("dls",
                                                                                       robot)
    target, q_k = robot.fk(q) + dx, q.copy()
    for _ in range(3):
        q_k = q_k + reference.step(q_k, target - robot.fk(q_k))
    np.testing.assert_allclose(solver.step(q, dx), q_k - q, atol=1e-12)


def test_non_finite_substep_is_passed_on_and_counts_are_validated():
    class Broken:
        name, diagnostics = "broken", {}

        def reset(self, q0):
            pass

        def step(self, q, dx):
            return np.full(q.shape, np.nan)

    robot = preset("planar2")
    assert np.isnan(SubstepSolver(Broken(), robot, 4).step(robot.q_home, np.ones(2))).all()
    with pytest.raises(InputError, match="1 … 64"):
        SubstepSolver(Broken(), robot, 0)
    assert substeps_for(40.0, 160.0) == 4 and substeps_for(40.0, 161.0) == 5
    assert substeps_for(1000.0, 160.0) == 1


def test_brisk_moves_are_seeded_and_long_enough():
    moves = brisk_moves(3)
    assert moves == brisk_moves(3) and moves != brisk_moves(4)
    assert all(10.0 <= np.linalg.norm(m[:3]) <= 30.0 for m in moves)


@pytest.mark.slow
def test_fikm_substeps_follow_brisk_6d_moves_at_40_hz():
    one = run(SPATIAL_EXAMPLES[1], "fikm", 40.0, 1)
    assert one["max_error_share"] > 0.25  # the 33 % lag with one step per cycle
    for moves in (SPATIAL_EXAMPLES[1], brisk_moves(0)):
        eight = run(moves, "fikm", 40.0, 8)  # IK at 320 Hz
        assert eight["max_error_share"] <= MAX_SHARE and eight["worst_rest_error"] <= REST_ERROR
