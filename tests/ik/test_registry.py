"""The solver registry: names, options, lazy FIKM entry."""

import pytest

from fuzzyarm.ik import SOLVERS, make_solver, solver_options
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset


def test_registered_methods():
    assert set(SOLVERS) == {"pinv", "dls", "dls-adaptive", "sdls", "transpose", "fikm",
                            "analytic"}
    assert SOLVERS["fikm"] == "fuzzyarm.ik.fikm:FIKM"


def test_unknown_method_lists_valid_ones():
    with pytest.raises(InputError, match=r"unknown IK method 'newton'.*dls-adaptive"):
        make_solver("newton", preset("planar2"))


def test_unknown_option_lists_valid_ones():
    with pytest.raises(InputError, match=r"unknown option\(s\) \['lambda'\].*damping"):
        make_solver("dls", preset("planar2"), **{"lambda": 1.0})
    assert solver_options("sdls") == ("max_angle", "orientation_scale")


def test_options_reach_the_solver():
    solver = make_solver("dls", preset("planar2"), damping=2.5)
    assert solver.damping == 2.5


def test_fikm_is_built_or_reports_a_clear_error():
    """The FIKM module is optional for the registry: either it builds, or InputError."""
    try:
        solver = make_solver("fikm", preset("planar2"), scheme=3)
    except InputError as exc:
        assert "fikm" in str(exc)
    else:
        assert solver.name == "fikm"
