"""The FIKM solver (SPEC §4): FM vectors, the single-step example, schemes, guards, spatial case."""


import numpy as np
import pytest

from fuzzyarm.experiments.flc_vectors import VECTORS as SPEC_VECTORS
from fuzzyarm.fuzzy import load
from fuzzyarm.ik import make_solver
from fuzzyarm.ik.base import IKSolver
from fuzzyarm.ik.fikm import FIKM, SCHEMES, make_config
from fuzzyarm.ik.fikm_flc import (
    TABLE_8,
    amplification_controller,
    element_controller,
    output_singletons,
)
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset
from fuzzyarm.sim import ellipse3, simulate

EXAMPLES = shipped.DATA / "controllers"

FM_VECTORS = [  # SPEC §4.3.3: (c̃, dx̃, FM), from the project's one table of SPEC vectors
    (x["c"], x["dx"], fm) for _, x, fm, _ in SPEC_VECTORS["fikm_element.fcl"][1]
]
RHO_VECTORS = [  # SPEC §4.6.3: (ẽ, n_flags, ρ)
    (x["error"], x["oscillation"], rho) for _, x, rho, _ in SPEC_VECTORS["amplification.fcl"][1]
]


@pytest.fixture(scope="module")
def planar2():
    return preset("planar2")


def test_table_8_keeps_the_legible_ns_row_and_the_sign_rule():
    assert TABLE_8["NS"] == ("PVB", "PB", "PM", "PS", "ZE", "NS", "NM", "NB", "NVB")
    values = output_singletons()
    c_sign = {"NM": -1, "NS": -1, "ZE": 0, "PS": 1, "PM": 1}
    dx_sign = [-1, -1, -1, -1, 0, 1, 1, 1, 1]
    for row, entries in TABLE_8.items():
        for k, term in enumerate(entries):
            assert np.sign(values[term]) == c_sign[row] * dx_sign[k]
    assert values["PS"] == pytest.approx(0.014583, abs=1e-6)
    assert values["PVB"] == pytest.approx(0.133333, abs=1e-6)


def test_partition_ratio_and_table_9_reading_are_parameters(planar2):
    """The reconstructed factor-2 dx spacing and Table 9's ON row can change; the defaults
    are the reconstruction."""
    wide = output_singletons(ratio=3.0)
    assert wide["PVS"] == pytest.approx(0.005 / 0.8)  # d1 does not depend on the ratio
    assert wide["PVB"] == pytest.approx(0.005 * 27 / 0.3)
    q, dx = np.array([-2.0, 2.2]), np.array([0.3, 0.2])
    default = FIKM(planar2).step(q, dx)
    assert np.array_equal(FIKM(planar2, dx_ratio=2.0, table9_on=("VS", "S", "VVS")).step(q, dx),
                          default)
    assert not np.allclose(FIKM(planar2, dx_ratio=3.0).step(q, dx), default)
    alternative = amplification_controller(on_row=("VS", "VS", "VVS"))
    assert alternative.evaluate({"error": 0.0125, "oscillation": 5})["rho"] == pytest.approx(0.1)
    with pytest.raises(InputError, match="table9_on"):
        FIKM(planar2, table9_on=("VS", "XL", "VVS"))
    with pytest.raises(InputError, match="ratio"):
        FIKM(planar2, dx_ratio=1.0)


@pytest.mark.parametrize(("c", "dx", "expected"), FM_VECTORS)
def test_fm_vectors_through_the_compiled_table(planar2, c, dx, expected):
    solver = FIKM(planar2)
    assert solver.element_mapping(c, dx) == pytest.approx(expected, abs=1e-7)
    compiled = element_controller().compile()
    assert compiled.kind == "multilinear"
    assert compiled.evaluate({"c": c, "dx": dx})["dtheta"] == pytest.approx(expected, abs=1e-7)


def test_shipped_example_controllers_match_the_programmatic_ones():
    rng = np.random.default_rng(0)
    c, dx = rng.uniform(-1.2, 1.2, 500), rng.uniform(-0.06, 0.06, 500)
    shipped = load(EXAMPLES / "fikm_element.fcl").evaluate({"c": c, "dx": dx})["dtheta"]
    built = element_controller().evaluate({"c": c, "dx": dx})["dtheta"]
    np.testing.assert_allclose(shipped, built, atol=1e-12)
    amp = load(EXAMPLES / "amplification.fcl")
    for e, n, rho in RHO_VECTORS:
        assert amp.evaluate({"error": e, "oscillation": n})["rho"] == pytest.approx(rho)
    mine = amplification_controller()
    for e, n, rho in RHO_VECTORS:
        assert mine.evaluate({"error": e, "oscillation": n})["rho"] == pytest.approx(rho)


def test_solver_from_the_shipped_fcl_files_equals_the_default(planar2):
    q, dx = np.array([-2.0, 2.2]), np.array([0.3, 0.2])
    shipped = FIKM(planar2, scheme=1, element=EXAMPLES / "fikm_element.fcl",
                   amplifier=EXAMPLES / "amplification.fcl")
    np.testing.assert_allclose(shipped.step(q, dx), FIKM(planar2, scheme=1).step(q, dx))


def test_single_step_two_link_example(planar2):
    """SPEC §7 item 5: L = [40, 40], θ = [−2, 2.2], dx = [0.3, 0.2] in."""
    q, dx = np.array([-2.0, 2.2]), np.array([0.3, 0.2])
    np.testing.assert_allclose(planar2.jacobian(q), [[28.4251, -7.9468], [22.5568, 39.2027]],
                               atol=1e-4)
    for scheme in (0, 1, 2):  # ρ(0, 0) = 1 and no filter on the first step
        dq = FIKM(planar2, scheme=scheme).step(q, dx)
        np.testing.assert_allclose(dq, [0.0070772, 0.0027652], atol=5e-8)
    achieved = planar2.fk(q + dq) - planar2.fk(q)
    np.testing.assert_allclose(achieved, [0.1777, 0.2686], atol=1e-4)
    # with the dx filter the first applied displacement is c·dx (filter starts at rest)
    filtered = FIKM(planar2, scheme=3).step(q, dx)
    np.testing.assert_allclose(filtered, FIKM(planar2, scheme=1).step(q, 0.4 * dx), atol=1e-15)


def test_amplification_uses_the_reconstructed_last_move_error(planar2):
    solver = FIKM(planar2, scheme=1, rho_filter=False)
    q = np.array([-2.0, 2.2])
    dx = np.array([0.3, 0.2])
    dq = solver.step(q, dx)
    x_ref_next = planar2.fk(q) + dx
    q1 = q + dq
    solver.step(q1, np.zeros(2))
    diag = solver.diagnostics
    assert diag["error"] == pytest.approx(np.linalg.norm(x_ref_next - planar2.fk(q1)))
    expected = amplification_controller().evaluate(
        {"error": diag["error"] / planar2.l_max, "oscillation": diag["n_flags"]})["rho"]
    assert diag["rho"] == pytest.approx(expected) and diag["rho_filtered"] == diag["rho"]
    # a miss of 0.5 in (ẽ = 0.0125) gives the full amplification B = 2.6
    miss = FIKM(planar2, scheme=1, rho_filter=False)
    miss.step(q, dx)
    x_ref = planar2.fk(q) + dx
    q_miss = q + dq
    shift = 0.5 - np.linalg.norm(x_ref - planar2.fk(q_miss))
    J = planar2.jacobian(q_miss)
    direction = (planar2.fk(q_miss) - x_ref) / np.linalg.norm(planar2.fk(q_miss) - x_ref)
    q_miss = q_miss + np.linalg.solve(J, shift * direction)
    miss.step(q_miss, np.zeros(2))
    assert miss.diagnostics["error"] == pytest.approx(0.5, abs=1e-3)
    assert miss.diagnostics["rho"] == pytest.approx(2.6, abs=0.01)


def test_schemes_switch_the_steps():
    assert SCHEMES[1] == {"amplification": True, "oscillation_detection": False,
                          "dx_filter": False}
    cfg = make_config(2, dx_filter=True, c_dx=0.3)
    assert cfg.oscillation_detection and cfg.dx_filter and cfg.c_dx == 0.3
    assert make_config(3).dither is False and make_config(3).compensate_links is False


@pytest.mark.parametrize(("kwargs", "word"), [
    ({"scheme": 7}, "scheme"), ({"bogus": 1}, "bogus"), ({"c_dx": 0.0}, "c_dx"),
    ({"s": -1.0}, "s"), ({"l_max": float("nan")}, "l_max"), ({"s": "abc"}, "`s` must be"),
    ({"error_breakpoints": 1}, "error_breakpoints"), ({"rho_singletons": 1}, "rho_singletons"),
    ({"dither": "maybe"}, "dither"), ({"orientation_scale": "x"}, "orientation_scale"),
    ({"link_lengths": "a", "compensate_links": True}, "link_lengths"),
])
def test_bad_options_raise_input_errors_naming_them(planar2, kwargs, word):
    with pytest.raises(InputError, match=word):
        FIKM(planar2, **kwargs)


def test_registry_builds_every_scheme_for_every_preset():
    for name in ("planar2", "planar3", "sm2-planar3", "sm2"):
        robot = preset(name)
        for scheme in (1, 2, 3):
            solver = make_solver("fikm", robot, scheme=scheme)
            dx = np.zeros(robot.m)
            dx[0] = 0.2
            dq = solver.step(robot.q_home, dx)
            assert dq.shape == (robot.n,) and np.all(np.isfinite(dq))
            assert set(solver.diagnostics) >= {"rho", "rho_filtered", "n_flags", "oscillating"}
            assert isinstance(solver, IKSolver)


def test_no_nan_at_singular_poses_and_for_bad_inputs(planar2):
    solver = FIKM(planar2)
    for q in ([0.0, 0.0], [0.3, np.pi], [1.0, 1e-12]):  # stretched, folded, nearly stretched
        for dx in ([1.0, 0.0], [0.0, 1.0], [50.0, -50.0], [0.0, 0.0]):
            dq = solver.step(np.array(q), np.array(dx))
            assert np.all(np.isfinite(dq))
    assert np.all(solver.step(np.array([np.nan, 0.0]), np.array([1.0, 0.0])) == 0.0)
    assert solver.diagnostics["finite"] == 0.0
    assert np.all(solver.step(np.array([0.1, 0.2]), np.array([np.inf, 0.0])) == 0.0)
    with pytest.raises(InputError):
        solver.step(np.zeros(3), np.zeros(2))


def test_aligned_links_do_not_move_unless_dithering_is_on(planar2):
    q, dx = np.array([0.0, 0.0]), np.array([0.5, 0.0])  # links along x, dx along the links
    assert np.all(FIKM(planar2).step(q, dx) == 0.0)
    dithered = FIKM(planar2, dither=True, dither_amplitude=1e-3)
    dq = dithered.step(q, dx)
    assert np.abs(dq).max() == pytest.approx(1e-3) and dithered.diagnostics["dithered"] == 1.0


def test_per_link_compensation_changes_the_mapping_for_short_links():
    robot = preset("planar3")
    q, dx = np.array([-1.6, 2.4, 0.6]), np.array([0.3, -0.2])
    plain = FIKM(robot, scheme=0).step(q, dx)
    compensated = FIKM(robot, scheme=0, compensate_links=True).step(q, dx)
    assert np.all(np.isfinite(compensated)) and not np.allclose(plain, compensated)
    with pytest.raises(InputError, match="link_lengths"):
        FIKM(preset("sm2"), compensate_links=True)


def test_sm2_uses_orientation_priorities_and_tracks_a_6d_target():
    robot = preset("sm2")
    solver = FIKM(robot)
    C = solver.coefficients(robot.jacobian(robot.q_home))
    np.testing.assert_allclose(C[3], [0, -10, -20, -30, 0, -100, 0])
    np.testing.assert_allclose(C[4], [38.23, 0, 0, 0, 38.23, 0, 0])
    np.testing.assert_allclose(C[5], [0, 0, 0, 0, 0, 0, 38.23])
    # servo to a nearby 6-D target: position and orientation errors vanish
    q = robot.q_home.copy()
    target = robot.fk(q + np.array([0.1, -0.1, 0.15, -0.05, 0.1, 0.2, -0.1]))
    for _ in range(600):
        q = q + solver.step(q, target - robot.fk(q))
    assert np.linalg.norm((target - robot.fk(q))[:3]) < 1e-3
    assert np.abs((target - robot.fk(q))[3:]).max() < 1e-3


def test_oscillation_detector_band_is_relative_to_the_step(planar2):
    """A sign-alternating step is an oscillation however small it is (near convergence the
    steps shrink to ~1e-10 rad); round-off next to real steps is still ignored."""
    q = np.array([-2.0, 2.2])
    for size in (1.0, 1e-9):  # dx in inches; 1e-9 in gives |dθ| ~ 1e-11 rad
        solver = FIKM(planar2, scheme=2)
        for k in range(10):
            dq = solver.step(q, size * np.array([1.0, 1.0]) * (-1) ** k)
        assert np.abs(dq).max() < 0.1 * size
        assert solver.diagnostics["n_flags"] >= 4 and solver.diagnostics["oscillating"] == 1.0
    with pytest.raises(InputError, match="osc_deadband"):
        FIKM(planar2, osc_deadband=1.0)


def test_reconstruction_sanity_table_regression(planar2):
    """SPEC §5.6.4: 2-link Example 3 at 40 Hz (a run of the reconstruction, not report data)."""
    q0 = np.array([-2.0, 2.2])
    traj = ellipse3(planar2.fk(q0), [60.0, 0.0], [30.0, 30.0], t_set=5.0)
    expected = {1: (1.85, 5.07, 0.92), 2: (2.23, 1.97, 0.0), 3: (0.46, 1.44, 0.0)}
    for scheme, (max_e, int_e, final_e) in expected.items():
        m = simulate(planar2, FIKM(planar2, scheme=scheme), traj, q0).metrics()
        assert m["max_error"] == pytest.approx(max_e, abs=0.02)
        assert m["integral_error"] == pytest.approx(int_e, abs=0.03)
        assert m["final_error"] == pytest.approx(final_e, abs=0.01)
    for rate, (max_e, int_e) in {60.0: (0.26, 0.91), 80.0: (0.23, 0.67)}.items():
        m = simulate(planar2, FIKM(planar2), traj, q0, rate=rate).metrics()
        assert m["max_error"] == pytest.approx(max_e, abs=0.01)
        assert m["integral_error"] == pytest.approx(int_e, abs=0.01)


def test_ramp_oscillation_input_blends_off_and_on():
    ctl = amplification_controller(ramp=True)
    assert ctl.evaluate({"error": 0.001, "oscillation": 4})["rho"] == pytest.approx(0.55)
    assert ctl.evaluate({"error": 0.001, "oscillation": 3})["rho"] == pytest.approx(1.0)
    assert ctl.evaluate({"error": 0.001, "oscillation": 5})["rho"] == pytest.approx(0.1)


def test_filter_order_and_rho_filter_options(planar2):
    q, dx = np.array([-2.0, 2.2]), np.array([0.3, 0.2])
    amp_first, filt_first = FIKM(planar2), FIKM(planar2, filter_first=True)
    # first step: ρ̄ = 1, so both orders give c·dx
    np.testing.assert_allclose(amp_first.step(q, dx), filt_first.step(q, dx))
    np.testing.assert_allclose(amp_first.applied_dx, 0.4 * dx)
    raw = FIKM(planar2, scheme=1, rho_filter=False)
    raw.step(q, dx)
    q1 = q + np.array([0.02, -0.01])  # a large miss: error ≈ 0.9 in (B region)
    raw.step(q1, dx)
    d = raw.diagnostics
    assert d["rho_filtered"] == d["rho"] and d["rho"] < 2.6
    smooth = FIKM(planar2, scheme=1)
    smooth.step(q, dx)
    smooth.step(q1, dx)
    s = smooth.diagnostics
    assert s["rho_filtered"] == pytest.approx(0.4 * s["rho"] + 0.6 * 1.0)
    start = FIKM(planar2, scheme=1, rho_initial=0.5)  # ρ̄_0 (SPEC §4.6.3: 1.0) is a parameter
    for _ in range(2):  # also after reset
        start.step(q, dx)
        first = start.diagnostics
        assert first["rho"] == 1.0 and first["rho_filtered"] == pytest.approx(0.4 + 0.6 * 0.5)
        start.reset(q)


def test_closed_loop_servo_reaches_the_target_with_every_scheme(planar2):
    target = np.array([30.0, 30.0])
    for scheme in (0, 2, 3):
        solver, q = FIKM(planar2, scheme=scheme), np.array([-2.0, 2.2])
        for _ in range(400):
            q = q + solver.step(q, target - planar2.fk(q))
        assert np.linalg.norm(target - planar2.fk(q)) < 1e-6
