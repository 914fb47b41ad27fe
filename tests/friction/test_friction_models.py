"""Friction models: stick below breakaway, bounded bristles, dissipation, LuGre benchmark."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fuzzyarm.friction.models import (
    MODELS,
    FrictionParams,
    JointFriction,
    friction_step,
    lugre_bristle_update,
    sm2_friction,
    sm2_gravity_residual,
    sm2_variation,
    steady_friction,
    stribeck_curve,
)
from fuzzyarm.infra.errors import DefinitionError
from fuzzyarm.plants.joint import JointPlant, open_loop


def plain_plant(model: str, flexible: bool = False) -> JointPlant:
    """Joint plant with variation and GC residual off (friction levels exactly the defaults);
    rigid unless ``flexible`` (the friction laws are defined on one rigid inertia)."""
    fr = JointFriction(params=sm2_friction(model), variation=sm2_variation(on=False),
                       gravity=sm2_gravity_residual(on=False))
    return JointPlant(friction=fr, flexible=flexible)


def test_defaults_give_static_friction_30_percent_of_peak():
    p = sm2_friction()
    np.testing.assert_allclose(p.fs, 0.3 * np.array([45.0, 28.0, 28.0]))
    np.testing.assert_allclose(p.fc, 0.7 * p.fs)
    np.testing.assert_allclose(stribeck_curve(0.0, p), p.fs)
    np.testing.assert_allclose(steady_friction(10.0, p), p.fc + p.b * 10.0, rtol=1e-9)
    assert np.all(steady_friction(-0.5, p) == -steady_friction(0.5, p))


def test_invalid_parameters_are_rejected():
    with pytest.raises(DefinitionError, match="static level"):
        replace(sm2_friction(), fs=np.array([1.0, 1.0, 1.0]))
    with pytest.raises(DefinitionError, match="model"):
        sm2_friction("dahl")
    with pytest.raises(DefinitionError, match="finite"):
        replace(sm2_friction(), b=np.array([np.nan, 1.0, 1.0]))


@pytest.mark.parametrize("flexible", [False, True])
@pytest.mark.parametrize("model", ["coulomb", "stribeck", "karnopp", "stick-slip"])
def test_no_motion_below_breakaway(model, flexible):
    plant = plain_plant(model, flexible)
    p = plant.friction.params
    breakaway = p.fc[0] if model == "coulomb" else p.fs[0]
    second = int(plant.physics_rate)
    still = open_loop(plant, 0, np.full(second, 0.95 * breakaway))
    assert np.max(np.abs(still["q"])) == 0.0
    moving = open_loop(plant, 0, np.full(second, 1.05 * breakaway))
    assert moving["q"][-1] > 1e-3


def test_lugre_only_presliding_below_coulomb_level_and_breaks_away_above_static():
    plant = plain_plant("lugre")
    p = plant.friction.params
    half = int(0.5 * plant.physics_rate)  # 0.5-s ramp, then 0.5 s held
    ramp = np.concatenate([np.linspace(0, 0.65 * p.fs[0], half), np.full(half, 0.65 * p.fs[0])])
    still = open_loop(plant, 0, ramp)
    assert np.max(np.abs(still["q"])) <= 1.5 * p.fs[0] / p.sigma0[0]  # presliding only
    assert abs(still["v"][-1]) < 1e-5 and abs(still["z"][-1]) <= p.fs[0] / p.sigma0[0]
    moving = open_loop(plant, 0, np.full(2 * half, 1.05 * p.fs[0]))
    assert moving["q"][-1] > 1e-2


@pytest.mark.parametrize("model", MODELS)
def test_energy_is_dissipated_while_coasting(model):
    plant = plain_plant(model)
    out = open_loop(plant, 0, np.zeros(20000), v0=0.5)
    p = plant.friction.params
    energy = 0.5 * plant.joint_inertia(0) * out["v"] ** 2 + 0.5 * p.sigma0[0] * out["z"] ** 2
    assert np.all(np.diff(energy) <= 1e-12)  # kinetic + bristle energy never grows
    assert out["v"][-1] == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("model", ["stribeck", "lugre"])
def test_flexible_joint_dissipates_its_total_energy(model):
    plant = plain_plant(model, flexible=True)
    out = open_loop(plant, 0, np.zeros(int(4 * plant.physics_rate)), v0=0.5, deflection=2e-3)
    p = plant.friction.params
    energy = (0.5 * plant.rotor_inertia[0] * out["v"] ** 2
              + 0.5 * plant.link_inertia(0) * out["v_link"] ** 2
              + 0.5 * plant.stiffness(0) * (out["q"] - out["q_link"]) ** 2
              + (0.5 * p.sigma0[0] * out["z"] ** 2 if model == "lugre" else 0.0))
    assert energy[-1] < 1e-3 * energy[0]       # spring + both inertias lose their energy
    blocks = energy.reshape(8, -1).max(axis=1)  # 0.5-s blocks: the envelope only decays
    assert np.all(np.diff(blocks) < 0)


def test_bristle_state_stays_bounded_under_random_torque():
    plant = plain_plant("lugre")
    rng = np.random.default_rng(4)
    tau = np.repeat(rng.uniform(-30, 30, 400), 50)
    out = open_loop(plant, 0, tau)
    p = plant.friction.params
    assert np.max(np.abs(out["z"])) <= p.fs[0] / p.sigma0[0] * (1 + 1e-9)


def test_closed_form_bristle_update_matches_the_ode():
    p = FrictionParams(fc=[1.0], fs=[1.5], vs=[1e-3], b=[0.4], sigma0=[1e5], sigma1=[316.0],
                       delta=[2.0], dv=[0.0])
    for v in (2e-4, -3e-3, 0.05):
        g = stribeck_curve(v, p)[0]
        ode = solve_ivp(lambda t, z, v=v, g=g: [v - 1e5 * abs(v) * z[0] / g], (0, 2e-3),
                        [2e-6], method="Radau", rtol=1e-10, atol=1e-14)
        assert lugre_bristle_update(2e-6, v, 2e-3, p)[0] == pytest.approx(ode.y[0, -1],
                                                                           rel=1e-6)


def canudas_reference():
    """LuGre stick–slip (Canudas de Wit et al. 1995) integrated with a stiff ODE solver."""
    s0, s1, s2, fc, fs, vs, k, vp = 1e5, np.sqrt(1e5), 0.4, 1.0, 1.5, 1e-3, 2.0, 0.1

    def rhs(t, y):
        x, v, z = y
        g = fc + (fs - fc) * np.exp(-((v / vs) ** 2))
        zd = v - s0 * abs(v) * z / g
        return [v, k * (vp * t - x) - (s0 * z + s1 * zd + s2 * v), zd]

    sol = solve_ivp(rhs, (0, 15), [0, 0, 0], method="Radau", rtol=1e-8, atol=1e-10,
                    dense_output=True, max_step=1e-2)
    t = np.linspace(0, 15, 150001)
    x, v, _ = sol.sol(t)
    return t, x, v


def slip_onsets(t, x, v):
    on = np.flatnonzero((v[1:] > 0.05) & (v[:-1] <= 0.05))
    return t[on], 2.0 * (0.1 * t[on] - x[on])


def test_lugre_stick_slip_benchmark_canudas_de_wit_1995():
    fp = FrictionParams(fc=[1.0], fs=[1.5], vs=[1e-3], b=[0.4], sigma0=[1e5],
                        sigma1=[np.sqrt(1e5)], delta=[2.0], dv=[0.0]).as_array()[0]  # classic
    h = 1e-3  # coarse step: the implicit update must stay accurate
    n = 15000
    x = v = z = 0.0
    xs, vs = np.zeros(n + 1), np.zeros(n + 1)
    for i in range(n):
        v, z, _, _ = friction_step(3, fp, 1.0, 1.0, 1.0, v, z, 2.0 * (0.1 * i * h - x), h)
        x += h * v
        xs[i + 1], vs[i + 1] = x, v
    t_sim, f_sim = slip_onsets(np.arange(n + 1) * h, xs, vs)
    t_ref, f_ref = slip_onsets(*canudas_reference())
    assert len(t_ref) == len(t_sim) == 2
    np.testing.assert_allclose(t_sim, t_ref, atol=0.03)               # slip instants [s]
    np.testing.assert_allclose(f_sim, f_ref, rtol=0.003)              # breakaway force ≈ Fs
    assert f_ref[0] == pytest.approx(1.5, rel=0.01)
    stick = (np.arange(n + 1) * h > 11.0) & (np.arange(n + 1) * h < 13.5)
    assert np.max(np.abs(vs[stick])) < 1e-3                            # it really sticks


@pytest.mark.parametrize("model", MODELS)
def test_friction_scale_zero_leaves_a_free_inertia(model):
    plant = plain_plant(model).with_(friction_scale=0.0)
    out = open_loop(plant, 0, np.zeros(1000), v0=0.2)
    np.testing.assert_allclose(out["v"], 0.2)
    assert np.all(out["friction"] == 0.0)
