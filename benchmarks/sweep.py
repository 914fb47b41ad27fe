"""Benchmark: sweep throughput of the executors (serial, local processes, Dask LocalCluster).

The same 200-trajectory FIKM sweep (planar3, scheme 3, 40 Hz: ~7 ms tasks) and a small
friction grid (3 controllers × 8 plants, the 5-s experiment: ~70 ms tasks) on each executor:
start-up is reported apart, an untimed first map lets every worker load its numba kernels,
then the best of three maps counts. Prints tasks per second and the ratio to
serial, and checks that every executor gives the serial table. Targets (issue #10): local ≥
1.7× serial on 2 cores; Dask within 10 % of local on tasks of ≥ 50 ms.
Run: ``python benchmarks/sweep.py [--workers N]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time

from fuzzyarm.experiments.sweeps import (
    FikmSweep,
    FrictionSweep,
    fikm_task,
    friction_task,
    parse_param,
    warm_up_fikm,
)
from fuzzyarm.friction.tuning import warm_up
from fuzzyarm.infra.executor import make_executor
from fuzzyarm.plants.gains import load_tuned


def throughput(kind: str, workers: int, cases, repeats: int = 3) -> dict:
    """Start-up [s] and, per case, the best of ``repeats`` timed maps [tasks/s] after an
    untimed one (in which every worker loads its kernels), with the rows."""
    start = time.perf_counter()
    with make_executor(kind, workers=workers) as ex:
        out = {"start_s": time.perf_counter() - start}
        for label, fn, spec in cases:
            tasks = spec.tasks()
            rows = ex.map(fn, tasks, shared=spec)
            best = 0.0
            for _ in range(repeats):
                t0 = time.perf_counter()
                again = ex.map(fn, tasks, shared=spec)
                best = max(best, len(tasks) / (time.perf_counter() - t0))
                assert again == rows
            out[label] = (best, rows)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    fikm = FikmSweep(robot="planar3", trajectories=200, methods=("fikm:3",))
    friction = FrictionSweep(params=(parse_param("friction_scale=0.8:1.2:4"),
                                     parse_param("payload=1,3")), tuned=load_tuned())
    warm_up_fikm(fikm)
    warm_up()
    cases = [("fikm", fikm_task, fikm), ("friction", friction_task, friction)]
    kinds = ["serial", "local"]
    try:
        import distributed  # noqa: F401

        kinds.append("dask")
    except ImportError:
        print("(dask skipped: pip install 'fuzzyarm[dask]')")
    with tempfile.TemporaryDirectory():
        results = {kind: throughput(kind, 1 if kind == "serial" else args.workers, cases)
                   for kind in kinds}
    print(f"{'executor':<10}{'start [s]':>10}{'fikm tasks/s':>14}{'× serial':>10}"
          f"{'friction tasks/s':>18}{'× serial':>10}")
    for kind, r in results.items():
        print(f"{kind:<10}{r['start_s']:>10.2f}"
              + "".join(f"{r[c][0]:>{w}.1f}{r[c][0] / results['serial'][c][0]:>10.2f}"
                        for c, w in (("fikm", 14), ("friction", 18))))
        for case in ("fikm", "friction"):
            assert r[case][1] == results["serial"][case][1], f"{kind} {case} table differs"
    if "dask" in results:
        local, dask = results["local"]["friction"][0], results["dask"]["friction"][0]
        print(f"Dask overhead on ~70-ms tasks: {100 * (local / dask - 1):+.1f} % of local "
              f"(target ≤ 10 %)")
    print("every executor gave the serial tables")


if __name__ == "__main__":
    main()
