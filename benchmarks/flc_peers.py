"""FLC speed against peer libraries and a hand-written numba kernel, in one process.

Two of the report's controllers, loaded from the project's example files, are rebuilt in every
library from the same parameters (``spec_of``): the joint-1 error-only friction FLC
(shipped ``joint1_error_only.fcl``, SPEC §3.3.1: 1 input, 7 rules) and the FIKM element
mapping (shipped ``fikm_element.fcl``, SPEC §4.3: 2 inputs, 45 rules), both product AND +
singleton weighted average.
For each it prints the single-call latency and the throughput on 100,000 inputs, the ratios
of fuzzyarm to each peer, and the largest output difference to fuzzyarm (exactness).

pyfuzzylite 8 needs NumPy < 2, so the peers live in their own environment::

    bash benchmarks/setup_peers.sh && bench-env/bin/python benchmarks/flc_peers.py

A peer that is not importable is skipped. ``--quick`` uses fewer repetitions.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from numba import njit

from fuzzyarm.experiments.flc_peers import EXACT, PEERS, per_batch, per_call, spec_of
from fuzzyarm.fuzzy import Controller, load
from fuzzyarm.infra import shipped

# ------------------------------------------------------------------ the two controllers

EXAMPLES = shipped.DATA / "controllers"
CONTROLLERS = (
    ("joint-1 error-only FLC (SPEC §3.3.1)", "joint1_error_only.fcl"),
    ("FIKM element mapping (SPEC §4.3)", "fikm_element.fcl"),
)


# ------------------------------------------------------------------ hand-written numba kernels


@njit(cache=True)
def _partition_degrees(peaks, x, out):
    """Degrees of a shoulder–triangles–shoulder partition with the given peaks at x."""
    n = peaks.shape[0]
    for k in range(n):
        out[k] = 0.0
    if x <= peaks[0]:
        out[0] = 1.0
        return
    if x >= peaks[n - 1]:
        out[n - 1] = 1.0
        return
    for k in range(n - 1):
        if x < peaks[k + 1]:
            t = (x - peaks[k]) / (peaks[k + 1] - peaks[k])
            out[k] = 1.0 - t
            out[k + 1] = t
            return


@njit(cache=True)
def hand_1d(peaks, values, x):
    """Joint-1 FLC written by hand: fuzzify, product rules, weighted average (x clamped)."""
    mu = np.empty(peaks.shape[0])
    _partition_degrees(peaks, x, mu)
    num = 0.0
    den = 0.0
    for k in range(mu.shape[0]):
        num += mu[k] * values[k]
        den += mu[k]
    return num / den if den > 0 else 0.0


@njit(cache=True)
def hand_2d(peaks0, peaks1, values, x0, x1):
    """FIKM FLC written by hand: values[i, j] is the singleton of rule (row i, column j)."""
    m0 = np.empty(peaks0.shape[0])
    m1 = np.empty(peaks1.shape[0])
    _partition_degrees(peaks0, x0, m0)
    _partition_degrees(peaks1, x1, m1)
    num = 0.0
    den = 0.0
    for i in range(m0.shape[0]):
        if m0[i] == 0.0:
            continue
        for j in range(m1.shape[0]):
            a = m0[i] * m1[j]
            num += a * values[i, j]
            den += a
    return num / den if den > 0 else 0.0


@njit(cache=True)
def hand_1d_batch(peaks, values, xs, out):
    for p in range(xs.shape[0]):
        out[p] = hand_1d(peaks, values, xs[p])


@njit(cache=True)
def hand_2d_batch(peaks0, peaks1, values, x0, x1, out):
    for p in range(x0.shape[0]):
        out[p] = hand_2d(peaks0, peaks1, values, x0[p], x1[p])


def build_hand(spec):
    """(single, batch) calls of the hand-written kernel; inputs beyond the outer peaks
    saturate exactly as clamping to the range does."""
    names = list(spec["inputs"])
    peaks = [np.array(spec["inputs"][n][1]) for n in names]
    vals = spec["table"]
    if len(names) == 1:

        def single(x):
            return hand_1d(peaks[0], vals, x)

        def batch(x):
            out = np.empty(len(x))
            hand_1d_batch(peaks[0], vals, x, out)
            return out
    else:

        def single(x0, x1):
            return hand_2d(peaks[0], peaks[1], vals, x0, x1)

        def batch(x0, x1):
            out = np.empty(len(x0))
            hand_2d_batch(peaks[0], peaks[1], vals, x0, x1, out)
            return out

    return single, batch


def fmt_time(seconds: float) -> str:
    if seconds < 1e-3:
        return f"{seconds * 1e6:9.2f} µs"
    if seconds < 1:
        return f"{seconds * 1e3:9.2f} ms"
    return f"{seconds:9.2f} s "


def run(name: str, ctl: Controller, n_batch: int, quick: bool) -> dict:
    """Time every evaluator of ``ctl`` on seeded uniform inputs between the outer term peaks
    (where the rule base acts; beyond them every evaluator saturates); print and return the
    ratios."""
    spec = spec_of(ctl)
    rng = np.random.default_rng(0)
    names = list(spec["inputs"])
    cols = [rng.uniform(spec["inputs"][n][1][0], spec["inputs"][n][1][-1], n_batch) for n in names]
    singles = [tuple(float(c[k]) for c in cols) for k in range(1000)]
    comp = ctl.compile()
    budget = 0.3 if quick else 1.0
    oname = spec["output"][0]
    ref = ctl.evaluate(dict(zip(names, cols, strict=True)))[oname]

    rows = []  # (label, single s, batch s per input, max |diff|, batch note)
    dicts = [(dict(zip(names, x, strict=True)),) for x in singles]
    ours_single = per_call(comp.evaluate, dicts, budget)
    ours_batch = (
        per_batch(
            lambda *c: comp.evaluate(dict(zip(names, c, strict=True))), cols, 3 if quick else 7
        )
        / n_batch
    )
    diff = float(np.max(np.abs(comp.evaluate(dict(zip(names, cols, strict=True)))[oname] - ref)))
    rows.append((f"fuzzyarm compiled ({comp.kind})", ours_single, ours_batch, diff, "vectorized"))
    positional = per_call(comp, singles, budget)
    rows.append(("fuzzyarm compiled, positional", positional, ours_batch, diff, ""))
    kernel_single = per_call(comp.kernel, singles, budget)
    rows.append(("fuzzyarm compiled .kernel (numba)", kernel_single, ours_batch, diff, ""))
    interp_single = per_call(ctl.evaluate, dicts, budget)
    interp_batch = (
        per_batch(lambda *c: ctl.evaluate(dict(zip(names, c, strict=True))), cols, 3) / n_batch
    )
    rows.append(("fuzzyarm interpreter", interp_single, interp_batch, 0.0, "vectorized"))

    hand_single, hand_batch = build_hand(spec)
    hb = per_batch(hand_batch, cols, 3 if quick else 7) / n_batch
    hand_s = per_call(hand_single, singles, budget)
    rows.append(
        (
            "hand-written numba kernel",
            hand_s,
            hb,
            float(np.max(np.abs(hand_batch(*cols) - ref))),
            "compiled loop",
        )
    )

    peers = {}
    for peer, builder in PEERS.items():
        try:
            single, vector = builder(spec)
        except ImportError as exc:
            print(f"  (skipping {peer}: {exc})")
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            slow = peer == "scikit-fuzzy"
            s = per_call(single, singles[: 50 if slow else 1000], budget * (2 if slow else 1))
            if vector is not None:
                b = per_batch(vector, cols, 3) / n_batch
                got = np.asarray(vector(*cols), dtype=float)
                note = "vectorized"
            else:
                m = 100 if slow else 300
                got = np.array([single(*singles[k]) for k in range(min(m, len(singles)))])
                t0 = time.perf_counter()
                for k in range(m):
                    single(*singles[k % len(singles)])
                b = (time.perf_counter() - t0) / m
                note = f"loop (timed on {m})"
            diff = float(np.max(np.abs(got - ref[: len(got)])))
        peers[peer] = (s, b)
        rows.append((peer, s, b, diff, note))

    print(f"\n== {name}: {len(names)} input(s), {len(spec['rules'])} rules; batch of {n_batch:,}")
    print(
        f"  {'evaluator':34s} {'single call':>12s} {'batch / input':>14s} "
        f"{'batch total':>12s} {'max |Δu|':>9s}  batch path"
    )
    for label, s, b, d, note in rows:
        print(
            f"  {label:34s} {fmt_time(s):>12s} {fmt_time(b):>14s} {fmt_time(b * n_batch):>12s} "
            f"{d:9.1e}  {note}"
        )
    exact = {p: v for p, v in peers.items() if p in EXACT}
    ratios = {"controller": name}
    print("  ratios (how many times faster fuzzyarm compiled is):")
    if exact:
        fastest = min(exact, key=lambda p: exact[p][0])
        ratios["single_vs_fastest_exact_peer"] = exact[fastest][0] / ours_single
        print(
            f"    single call vs fastest exact peer ({fastest}): "
            f"{ratios['single_vs_fastest_exact_peer']:8.1f}×   (target ≥ 30)"
        )
    for peer, (s, b) in peers.items():
        print(f"    vs {peer:13s}: single {s / ours_single:9.1f}×   batch {b / ours_batch:9.1f}×")
    if "pyfuzzylite" in peers:
        ratios["batch_vs_pyfuzzylite"] = peers["pyfuzzylite"][1] / ours_batch
        print(
            f"    batch vs pyfuzzylite vectorized: {ratios['batch_vs_pyfuzzylite']:8.1f}×   "
            "(target ≥ 10)"
        )
    ratios["single_time_over_hand_kernel"] = {
        "evaluate": ours_single / hand_s,
        "positional": positional / hand_s,
        "kernel": kernel_single / hand_s,
    }
    print(
        "    single-call time / hand-written kernel's (Python → numba call): "
        + ", ".join(f"{k} {v:.2f}" for k, v in ratios["single_time_over_hand_kernel"].items())
    )
    ratios["batch_time_over_hand_kernel"] = ours_batch / hb
    print(
        f"    batch time / hand-written kernel's: {ratios['batch_time_over_hand_kernel']:6.2f}"
        "    (target ≤ 2)"
    )
    print(f"    interpreter single call vs compiled: {interp_single / ours_single:6.1f}× slower")
    return ratios


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--batch", type=int, default=100_000, help="batch size (inputs)")
    args = parser.parse_args(argv)
    import numba

    print(f"numpy {np.__version__}, numba {numba.__version__}")
    for name, file in CONTROLLERS:
        run(name, load(EXAMPLES / file), args.batch, args.quick)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
