"""Closed-loop runner bookkeeping, statuses, metrics and result persistence."""

import os

import numpy as np
import pytest

from fuzzyarm.ik import make_solver
from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.kinematics import planar, preset
from fuzzyarm.sim import SimResult, ellipse3, linear, linear_profile, simulate

Q0 = np.array([-2.0, 2.2])


class Recorder:
    """A solver that records what the runner gives it and returns a fixed increment."""

    name = "recorder"

    def __init__(self, dq):
        self.dq, self.calls, self.resets, self.diagnostics = np.asarray(dq), [], [], {}

    def reset(self, q0):
        self.resets.append(np.array(q0))

    def step(self, q, dx):
        self.calls.append((np.array(q), np.array(dx)))
        self.diagnostics = {"call": float(len(self.calls))}
        return self.dq


def test_mode2_bookkeeping_and_closed_loop_dx():
    robot = preset("planar2")
    traj = linear_profile(robot.fk(Q0), [30, 30], 5.0)
    solver = Recorder([0.001, -0.002])
    res = simulate(robot, solver, traj, Q0, rate=40, t_end=7)
    assert res.cycles == 280 == len(solver.calls)
    assert len(res.t) == 281 and res.t[-1] == pytest.approx(7.0)
    np.testing.assert_allclose(solver.resets[0], Q0)
    for k in (0, 100, 279):  # dx_k = x_ref(t_{k+1}) − f(q_k); q_{k+1} = q_k + dq_k
        q_k, dx_k = solver.calls[k]
        np.testing.assert_allclose(q_k, Q0 + k * solver.dq)
        np.testing.assert_allclose(dx_k, traj(res.t[k + 1]) - robot.fk(q_k))
    np.testing.assert_allclose(res.q[-1], Q0 + 280 * solver.dq)
    np.testing.assert_allclose(res.x, robot.fk(res.q))
    np.testing.assert_array_equal(res.diagnostics["call"], np.arange(1, 281))
    assert np.all(res.diagnostics["step_us"] >= 0)


def test_reference_holds_after_t_set():
    robot = preset("planar2")
    res = simulate(robot, make_solver("dls", robot), linear(robot.fk(Q0), [30, 30], 5.0), Q0,
                   rate=60, t_end=7)
    assert res.cycles == 420
    after = res.t >= 5.0
    np.testing.assert_allclose(res.x_ref[after], [[30, 30]] * int(after.sum()))


def test_mode1_fixed_number_of_steps():
    robot = preset("planar2")
    solver = Recorder([0.0, 0.0])
    res = simulate(robot, solver, linear(robot.fk(Q0), [30, 30], 5.0), Q0, mode=1, steps=50)
    assert res.cycles == 50 and res.t[-1] == pytest.approx(5.0)
    np.testing.assert_allclose(solver.calls[0][1], (np.array([30, 30]) - robot.fk(Q0)) / 50)


def test_open_loop_increments():
    robot = preset("planar2")
    traj = linear(robot.fk(Q0), [30, 30], 5.0)
    solver = Recorder([0.01, 0.0])
    simulate(robot, solver, traj, Q0, mode=1, steps=10, closed_loop=False)
    for k, (_, dx) in enumerate(solver.calls):
        np.testing.assert_allclose(dx, traj(0.5 * (k + 1)) - traj(0.5 * k))


def test_dls_tracks_report_example3_to_zero_final_error():
    robot = preset("planar2")
    traj = ellipse3(robot.fk(Q0), [60, 0], [30, 30], 5.0)
    res = simulate(robot, make_solver("dls", robot), traj, Q0)
    m = res.metrics()
    assert res.status == "ok" and m["status"] == "ok"
    assert m["final_error"] < 1e-3 and m["max_error"] < 0.05
    assert m["settling_time"] == pytest.approx(0.0)
    assert 0 <= m["integral_error"] < 0.1 and m["step_us"] > 0
    assert m["max_path_deviation"] <= m["max_error"] + 1e-12


def test_unreachable_target_is_reported_not_raised():
    robot = preset("planar2")
    res = simulate(robot, make_solver("dls", robot), linear_profile(robot.fk(Q0), [95, 0], 5.0),
                   Q0)
    assert res.status == "unreachable"
    m = res.metrics()
    assert m["settling_time"] is None and np.isfinite(m["final_error"])
    assert m["final_error"] >= 15.0 - 1e-9  # the target lies 15 in beyond the reach
    assert np.all(np.isfinite(res.q)) and np.all(np.isfinite(res.x))


def test_nan_command_stops_the_run():
    robot = preset("planar2")
    res = simulate(robot, Recorder([np.nan, 0.0]), linear(robot.fk(Q0), [30, 30], 5.0), Q0)
    assert res.status == "nan" and res.cycles == 1 and np.all(np.isfinite(res.q))


def test_joint_limits_clip_and_report():
    robot = planar([40, 40], q_min=[-2.1, 2.0], q_max=[0.0, 2.25], q_home=Q0, name="limited")
    res = simulate(robot, Recorder([0.0, 0.01]), linear(robot.fk(Q0), [30, 30], 5.0), Q0)
    assert res.status == "joint-limit"
    assert res.q[:, 1].max() == pytest.approx(2.25)


def test_oscillating_solver_is_flagged():
    """Jacobian transpose with a too-large fixed gain overshoots back and forth."""
    robot = preset("planar2")
    solver = make_solver("transpose", robot, gain=1.4e-3)
    res = simulate(robot, solver, linear_profile(robot.fk(Q0), [30, 30], 5.0), Q0)
    assert res.metrics()["oscillation"] == "*"
    calm = simulate(robot, make_solver("dls", robot),
                    linear_profile(robot.fk(Q0), [30, 30], 5.0), Q0)
    assert calm.metrics()["oscillation"] == ""


def test_time_lag_is_separated_from_path_deviation():
    """A solver that moves along the path but only halfway each cycle lags, on the path."""

    class Lagging:
        name = "lagging"

        def __init__(self, robot):
            self.inner, self.diagnostics = make_solver("pinv", robot), {}

        def reset(self, q0):
            pass

        def step(self, q, dx):
            return 0.3 * self.inner.step(q, dx)

    robot = preset("planar2")
    traj = linear(robot.fk(np.array([-1.0, 1.5])), robot.fk(np.array([-0.4, 1.2])), 5.0)
    m = simulate(robot, Lagging(robot), traj, np.array([-1.0, 1.5])).metrics()
    assert m["max_time_lag"] > 0.05
    assert m["max_path_deviation"] < 0.05 * m["max_error"]


@pytest.mark.parametrize("suffix", [".csv", ".json", ".npz"])
def test_save_and_load_round_trip(tmp_path, suffix):
    robot = preset("sm2")
    x0 = robot.fk(robot.q_home)
    traj = linear_profile(x0, x0 + np.array([5, -3, 2, 0.1, 0, 0]), 2.0)
    res = simulate(robot, make_solver("dls", robot), traj, robot.q_home, t_end=3)
    path = res.save(tmp_path / f"run{suffix}")
    back = SimResult.load(path)
    for key in ("t", "x_ref", "x", "q", "dx", "dq"):
        np.testing.assert_allclose(getattr(back, key), getattr(res, key), rtol=0, atol=0)
    assert back.diagnostics.keys() == res.diagnostics.keys()
    assert back.metrics() == res.metrics()
    assert (back.status, back.robot_name, back.method) == ("ok", "sm2", "dls")
    assert not list(tmp_path.glob(".*"))  # no temporary files left
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask  # not mkstemp's private 0600


def test_loading_a_damaged_result_names_the_file(tmp_path):
    robot = preset("planar2")
    res = simulate(robot, make_solver("dls", robot), linear(robot.fk(Q0), [30, 30], 1.0), Q0,
                   t_end=1.0)
    good = res.save(tmp_path / "run.csv").read_text().splitlines()
    damaged = {
        "header.csv": "t,x0\n0,1\n",
        "number.csv": "\n".join([*good[:5], good[5].replace(",", ",x", 1), *good[6:]]),
        "list.json": "[1, 2]",
        "short.json": res.save(tmp_path / "ok.json").read_text().replace('"dq": [[', '"dq": [['
                                                                         "0, 0], [", 1),
        "junk.npz": "not a zip file",
    }
    for name, text in damaged.items():
        (tmp_path / name).write_text(text)
        with pytest.raises(ParseError, match=name):
            SimResult.load(tmp_path / name)
    with pytest.raises(ParseError) as info:
        SimResult.load(tmp_path / "number.csv")
    assert info.value.line == 6
    with pytest.raises(InputError, match="not found"):
        SimResult.load(tmp_path / "missing.npz")


def test_bad_inputs_raise_input_errors():
    robot = preset("planar2")
    traj = linear(robot.fk(Q0), [30, 30], 5.0)
    solver = make_solver("dls", robot)
    with pytest.raises(InputError, match="q0"):
        simulate(robot, solver, traj, [0.0, np.nan])
    with pytest.raises(InputError, match="rate"):
        simulate(robot, solver, traj, Q0, rate=0)
    with pytest.raises(InputError, match="steps"):
        simulate(robot, solver, traj, Q0, mode=1)
    with pytest.raises(InputError, match="size 2"):
        simulate(robot, solver, linear([0, 0, 0], [1, 1, 1], 5.0), Q0)
    with pytest.raises(InputError, match="cannot save"):
        simulate(robot, solver, traj, Q0, t_end=0.1).save("out.xlsx")
    with pytest.raises(InputError, match="cycles"):
        simulate(robot, solver, traj, Q0, rate=1e9)
    for steps in (0, 2.5, np.nan, "10"):
        with pytest.raises(InputError, match="steps"):
            simulate(robot, solver, traj, Q0, mode=1, steps=steps)
