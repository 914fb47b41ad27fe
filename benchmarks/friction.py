"""Friction simulation speed: simulated seconds per wall-clock second (ratios, same process).

    python benchmarks/friction.py

Compares, at 10 kHz physics and a 500 Hz controller (fuzzy error-only, LuGre friction):
the compiled single-joint closed loop (two-mass flexible joint, one-cycle delay, encoder
jitter; and with those effects off), the same loop written as a plain NumPy/Python
explicit loop, and the MuJoCo SM² arm (joints 1–3 driven). Also times one full standard
experiment (7 controllers × 2 directions × 2 durations × 3 joints) on the joint plant.
"""

from __future__ import annotations

import time

import numpy as np

from fuzzyarm.friction.controllers import ControllerConfig, JointController
from fuzzyarm.friction.experiment import reference
from fuzzyarm.plants.joint import JointPlant, simulate_joint

PHYSICS = 10000.0


def numpy_loop(plant: JointPlant, controller: JointController, q_ref, v_ref, a_ref) -> None:
    """Baseline: the same two-mass plant (LuGre on the motor side, explicit Euler, one-cycle
    delay, encoder jitter, no numba) stepped in Python."""
    p = plant.friction.params.as_array()[0]
    fc, fs, vs, b, s0, s1 = p[:6]
    jm, jl, k, c, _ = plant.drive(0)
    h = 1.0 / plant.physics_rate
    q, v, z, ql, vl = float(q_ref[0]), 0.0, 0.0, float(q_ref[0]), 0.0
    dt = h * plant.substeps
    res = 2 * np.pi / plant.encoder_counts
    noise = np.random.default_rng(0).normal(0.0, plant.encoder_noise * res, len(q_ref))
    peak = float(plant.peak_torque[0])
    controller.reset()
    q_prev, applied = q, 0.0
    for i in range(len(q_ref)):
        q_meas = round((q + noise[i]) / res) * res
        v_meas = (q_meas - q_prev) / dt
        q_prev = q_meas
        tau = float(np.clip(controller.step(q_ref[i] - q_meas, v_meas, v_ref[i], a_ref[i], dt),
                            -peak, peak))
        for _ in range(plant.substeps):
            g = fc + (fs - fc) * np.exp(-abs(v) / vs)
            zdot = v - s0 * abs(v) * z / g
            friction = s0 * z + s1 * zdot + b * v
            spring = k * (q - ql) + c * (v - vl)
            z += h * zdot
            v += h * (applied - spring - friction) / jm
            vl += h * spring / jl
            q += h * v
            ql += h * vl
        applied = tau


def speed(fn, simulated: float, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return simulated / best


def main() -> None:
    plant = JointPlant(physics_rate=PHYSICS)
    ref = reference("N1->N2", 5.0, plant.control_rate)
    q, v, a = ref.q[:, 0], ref.v[:, 0], ref.a[:, 0]
    cfg = ControllerConfig("fuzzy-e", {"kp": 200.0, "kd": 40.0}, inertia=plant.joint_inertia(0),
                           k_fuzzy=45.0)
    ctl = JointController(cfg)
    simulate_joint(plant, 0, ctl, q, v, a)  # compile
    compiled = speed(lambda: simulate_joint(plant, 0, ctl, q, v, a), ref.t[-1])
    n_short = round(1.0 * plant.control_rate)
    baseline = speed(lambda: numpy_loop(plant, ctl, q[:n_short], v[:n_short], a[:n_short]),
                     1.0, repeat=1)
    simple = plant.with_(flexible=False, delay_cycles=0, encoder_noise=0.0)
    rigid = speed(lambda: simulate_joint(simple, 0, ctl, q, v, a), ref.t[-1])
    print(f"single-joint plant, compiled     : {compiled:10.0f} x real time")
    print(f"  same, rigid/prompt/noise-free  : {rigid:10.0f} x real time")
    print(f"single-joint plant, NumPy loop   : {baseline:10.2f} x real time")
    print(f"  speed-up compiled / NumPy      : {compiled / baseline:10.0f} x")
    try:
        from fuzzyarm.plants.mujoco_arm import ArmConfig, MujocoArm
    except ImportError:
        print("MuJoCo arm: mujoco not installed")
    else:
        arm = MujocoArm(ArmConfig(joint=JointPlant(), physics_rate=PHYSICS))
        n = round(1.0 * arm.config.joint.control_rate)
        controllers = [JointController(cfg) for _ in range(3)]
        arm_speed = speed(lambda: arm.run(controllers, ref.q[:n], ref.v[:n], ref.a[:n]), 1.0,
                          repeat=1)
        print(f"MuJoCo SM² arm (3 driven), 10 kHz: {arm_speed:10.2f} x real time")
        print(f"  compiled joint plant / MuJoCo  : {compiled / arm_speed:10.0f} x")
    from fuzzyarm.friction.experiment import run_experiment
    from fuzzyarm.plants.gains import tuned_configs

    nominal = JointPlant()
    start = time.perf_counter()
    runs = 0
    for name in ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-tune"):
        for duration in (5.0, 10.0):
            runs += len(run_experiment(nominal, tuned_configs(name), duration))
    wall = time.perf_counter() - start
    print(f"standard experiment, all 7 controllers, both durations ({runs} joint runs of 15 s,"
          f" {nominal.physics_rate:g} Hz physics): {wall:.2f} s "
          f"= {runs * 15 / wall:.0f} x real time")


if __name__ == "__main__":
    main()
