"""Benchmark: the 7-DOF FIKM teleoperation loop, kinematic and MuJoCo arms, in one process.

1. Cycle compute (input sample → validated target → dx → FIKM step → safety → setpoint) of
   the ``sm2`` loop with the emulated bird, in simulated time (hot) and in real time at
   1 kHz, against a bare ``FIKM.step`` and the same loop with DLS measured in the same run.
2. The MuJoCo arm with its servos at 1 kHz: simulated seconds per wall second.
3. The highest loop rate held for ``--seconds`` s (default 10) in real time with zero missed
   deadlines, against the report's 15 Hz (7-DOF) and 30 Hz (3-link).

Targets (issue #8): kinematic p99 ≤ 100 µs, ≥ 1 kHz sustained, MuJoCo arm faster than real
time at 1 kHz. Run: ``python benchmarks/teleop.py [--seconds S]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fuzzyarm.ik import make_solver
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop import SessionConfig, WallClock, build_loop, run_session


def bare_step_us(method: str, calls: int = 5000) -> float:
    """Median time of one solver step alone [µs] on the sm2 at home."""
    robot = preset("sm2")
    solver = make_solver(method, robot)
    q, dx = robot.q_home.copy(), np.full(robot.m, 1e-3)
    solver.step(q, dx)
    times = np.empty(calls)
    for k in range(calls):
        start = time.perf_counter()
        solver.step(q, dx)
        times[k] = time.perf_counter() - start
    return float(np.median(times) * 1e6)


def loop_compute(method: str, realtime: bool, seconds: float, rate: float = 1000.0) -> dict:
    config = SessionConfig(robot="sm2", method=method, scheme=3 if method == "fikm" else None,
                           rate=rate, realtime=realtime)
    return run_session(config, seconds).summary()


def mujoco_real_time_factor(seconds: float = 5.0) -> float | None:
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return None
    config = SessionConfig(robot="sm2", rate=40.0, arm="mujoco", servo_rate=1000.0)
    loop = build_loop(config)
    start = time.perf_counter()
    log = loop.run(seconds)
    wall = time.perf_counter() - start
    summary = log.summary()
    print(f"  MuJoCo arm, servos at 1 kHz, loop at 40 Hz: {seconds:g} s simulated in "
          f"{wall:.2f} s; per loop cycle compute p50 {summary['compute_us_p50']:.0f} µs, arm "
          f"p50 {summary['arm_us_p50']:.0f} µs")
    return seconds / wall


def highest_rate(seconds: float,
                 rates=(40.0, 250.0, 1000.0, 2000.0, 4000.0, 8000.0)) -> list[dict]:
    """Real-time runs at rising rates [Hz], up to the first one that misses a deadline."""
    rows = []
    for rate in rates:
        loop = build_loop(SessionConfig(robot="sm2", rate=rate, realtime=True),
                          clock=WallClock())
        s = loop.run(seconds).summary()
        rows.append({"rate": rate, **s})
        print(f"  {rate:>6g} Hz for {seconds:g} s: {s['missed_deadlines']} missed, compute "
              f"p50/p99 {s['compute_us_p50']:.0f}/{s['compute_us_p99']:.0f} µs, jitter p99 "
              f"{s['jitter_us_p99']:.0f} µs")
        if s["missed_deadlines"]:
            break
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0,
                        help="real-time run length per rate [s] (default 10)")
    args = parser.parse_args()
    print("1. Cycle compute of the 7-DOF loop (bird input, kinematic arm), µs")
    bare = {m: bare_step_us(m) for m in ("fikm", "dls")}
    hot = {m: loop_compute(m, False, 10.0) for m in ("fikm", "dls")}
    live = loop_compute("fikm", True, min(args.seconds, 5.0))
    print(f"  bare FIKM step {bare['fikm']:.1f}, bare DLS step {bare['dls']:.1f}")
    for m in ("fikm", "dls"):
        print(f"  loop with {m}: p50 {hot[m]['compute_us_p50']:.1f}, p99 "
              f"{hot[m]['compute_us_p99']:.1f} (simulated time, 1 kHz)")
    print(f"  loop with fikm in real time at 1 kHz: p50 {live['compute_us_p50']:.1f}, p99 "
          f"{live['compute_us_p99']:.1f}, {live['missed_deadlines']} missed")
    print(f"  ratios: loop p50 / bare FIKM step {hot['fikm']['compute_us_p50'] / bare['fikm']:.1f}"
          f"; FIKM loop / DLS loop (p50) "
          f"{hot['fikm']['compute_us_p50'] / hot['dls']['compute_us_p50']:.2f}; p99 in real "
          f"time / 100-µs target {live['compute_us_p99'] / 100.0:.2f}")
    print("2. MuJoCo arm")
    factor = mujoco_real_time_factor()
    if factor is None:
        print("  skipped: MuJoCo is not installed (pip install 'fuzzyarm[sim]')")
    else:
        print(f"  real-time factor {factor:.1f}× (target > 1)")
    print(f"3. Highest rate with zero missed deadlines over {args.seconds:g} s (real time)")
    rows = highest_rate(args.seconds)
    held = [r["rate"] for r in rows if r["missed_deadlines"] == 0]
    if not held:
        print(f"  no rate held: {rows[0]['rate']:g} Hz already missed a deadline (target ≥ 1 kHz)")
        return
    best = max(held)
    print(f"  highest: {best:g} Hz = {best / 15:.0f}× the report's 7-DOF 15 Hz, "
          f"{best / 30:.0f}× its 3-link 30 Hz (target ≥ 1 kHz)")


if __name__ == "__main__":
    main()
