"""The exported C measured: the report's §6.5 proposals (lookup table, integer arithmetic).

In one process, on this machine:

1. **Speed** — ns per call of the exported C (``cc -O2``; double, fixed 16- and 32-bit)
   against direct rule evaluation written in C (fuzzify, product rules, weighted average: what
   the report's ``libfuzzy.c`` does), the engine (numba kernel in a compiled loop, positional
   call and interpreter from Python), the C called from Python (ctypes) and the peers that
   import here (simpful, scikit-fuzzy), for the two peer-benchmark controllers (joint-1
   error-only FLC, 7 rules; FIKM element, 45 rules). C timings: a loop of 4096 seeded inputs
   inside the C program, best of 25 rounds (the least disturbed by other load).
2. **Memory** — code + table bytes (``size`` of the object file, text + data) of the exact
   table, of plain uniform lookup tables of growing resolution (with their measured error)
   and of direct rule evaluation, for the report's four controllers.
3. **Word length** — fixed-point bound and measured error for 8, 16 and 32 bits.
4. **Cortex-M** — text + data bytes for ``-mcpu=cortex-m4 -mthumb -Os`` when
   ``arm-none-eabi-gcc`` is installed (Debian: ``apt-get install gcc-arm-none-eabi``).

    PYTHONPATH=src python benchmarks/c_export.py [--quick] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import ctypes
import json
import shutil
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
from numba import njit

from fuzzyarm.deploy import export_controller, verify
from fuzzyarm.deploy.measure import ARM, c_ns, harness, object_bytes, rules_source
from fuzzyarm.deploy.verify import CFLAGS, build
from fuzzyarm.experiments.flc_peers import PEERS, per_call, spec_of
from fuzzyarm.fuzzy import load
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import DefinitionError

sys.path.insert(0, str(Path(__file__).resolve().parent))
from flc_peers import hand_1d, hand_2d  # the hand-written numba kernels (a sibling script)

SPEED = ("joint1_error_only", "fikm_element")
REPORT = ("speed", "joint1_error_only", "fikm_element", "amplification")

# ------------------------------------------------------------------ the three measurements


@njit(cache=False)
def _loop1(kernel, xs):
    s = 0.0
    for x in xs:
        s += kernel(x)
    return s


@njit(cache=False)
def _loop2(kernel, xs, ys):
    s = 0.0
    for k in range(xs.shape[0]):
        s += kernel(xs[k], ys[k])
    return s


def _kernel_ns(kernel, cols, reps: int) -> float:
    import time

    loop = _loop1 if len(cols) == 1 else _loop2
    loop(kernel, *cols)  # compile
    best = np.inf
    for _ in range(25):  # best round: the least disturbed by other load
        t = time.perf_counter()
        for _ in range(reps):
            loop(kernel, *cols)
        best = min(best, (time.perf_counter() - t) / (reps * len(cols[0])))
    return best * 1e9


def speed(name: str, folder: Path, quick: bool) -> dict:
    """ns per call of every evaluator of one controller (see the module docstring)."""
    ctl = load(shipped.controller(name))
    ranges = [v.range for v in ctl.inputs]
    rng = np.random.default_rng(0)
    cols = [rng.uniform(lo, hi, 4096) for lo, hi in ranges]
    singles = [tuple(float(c[k]) for c in cols) for k in range(1000)]
    reps = 5 if quick else 40
    budget = 0.2 if quick else 1.0
    ns: dict[str, float] = {}
    sub = folder / name
    sub.mkdir()
    for target, bits, label in (("c99", 16, "C table, double"),
                                ("c99-fixed", 16, "C table, fixed 16-bit"),
                                ("c99-fixed", 32, "C table, fixed 32-bit")):
        ex = export_controller(ctl, target, bits=bits, name="flc")
        ex.write(sub)
        limits = None
        if ex.fixed is not None:
            limits = [(int(g[0]), int(g[-1])) for g in ex.fixed.grids]
        main_c = harness("flc_evaluate", "flc.h", ranges, len(ctl.outputs),
                         f"int{bits}_t" if ex.fixed else None, limits)
        ns[label] = c_ns(sub, ["flc.c"], main_c, reps)
    header, source = rules_source(ctl, "flc")
    (sub / "flc_rules.h").write_text(header)
    (sub / "flc_rules.c").write_text(source)
    ns["C direct rule evaluation"] = c_ns(
        sub, ["flc_rules.c"], harness("flc_rules", "flc_rules.h", ranges, 1), reps)
    comp = ctl.compile()
    ns["engine: numba kernel in an njit loop"] = _kernel_ns(comp.kernel, cols,
                                                            1 if quick else 4)
    spec = spec_of(ctl)
    peaks = [np.array(spec["inputs"][n][1]) for n in spec["inputs"]]
    values = spec["table"]
    p0, p1 = peaks[0], peaks[-1]
    if len(peaks) == 1:
        @njit
        def hand_kernel(x):
            return hand_1d(p0, values, x)
    else:
        @njit
        def hand_kernel(x0, x1):
            return hand_2d(p0, p1, values, x0, x1)
    ns["rules: hand-written numba in an njit loop"] = _kernel_ns(hand_kernel, cols,
                                                                 1 if quick else 4)
    ns["engine: compiled, positional call from Python"] = per_call(comp, singles, budget) * 1e9
    dicts = [(dict(zip(ctl.input_names, x, strict=True)),) for x in singles]
    ns["engine: interpreter from Python"] = per_call(ctl.evaluate, dicts, budget) * 1e9
    export_controller(ctl, "c99", name="flc").write(sub)
    lib = build(sub, ["flc.c"], "libflc.so", (*CFLAGS, "-fPIC", "-shared"))
    fn = ctypes.CDLL(str(lib)).flc_evaluate
    fn.restype = None
    fn.argtypes = [ctypes.c_double] * len(ranges) + [ctypes.POINTER(ctypes.c_double)]
    out = ctypes.c_double()
    ref = ctypes.byref(out)
    ns["C table via ctypes from Python"] = per_call(lambda *x: fn(*x, ref), singles,
                                                    budget) * 1e9
    for peer, builder in PEERS.items():
        try:
            single, _ = builder(spec)
        except ImportError:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ns[f"peer: {peer} from Python"] = per_call(single, singles[:200],
                                                       budget / 4) * 1e9
    return ns


def memory(name: str, folder: Path, resolutions, arm: str | None) -> list[dict]:
    """Code + table bytes (and measured error) of the exact table, uniform lookups and
    direct rules for one controller."""
    ctl = load(shipped.controller(name))
    sub = folder / f"mem_{name}"
    sub.mkdir()
    rows = []
    variants = [("exact table", {}), *(
        (f"lookup {r}/input", {"lookup": True, "resolution": r}) for r in resolutions)]
    for label, kw in variants:
        for target in ("c99", "c99-fixed"):
            ex = export_controller(ctl, target, name="m", **kw)
            if not kw and not ex.table.exact:
                break
            ex.write(sub)
            row = {"controller": name, "variant": label, "target": target,
                   "nodes": int(np.prod([len(g) for g in ex.table.grids])),
                   "bytes": object_bytes(sub, "m.c"),
                   "error": max(ex.max_error_bound.values())}
            if arm:
                row["cortex_m4_bytes"] = object_bytes(sub, "m.c", arm, ARM)
            rows.append(row)
    try:
        header, source = rules_source(ctl, "m")
    except ValueError:
        return rows
    (sub / "m_rules.h").write_text(header)
    (sub / "m_rules.c").write_text(source)
    row = {"controller": name, "variant": "direct rules", "target": "c99", "nodes": 0,
           "bytes": object_bytes(sub, "m_rules.c"), "error": 0.0}
    if arm:
        row["cortex_m4_bytes"] = object_bytes(sub, "m_rules.c", arm, ARM)
    rows.append(row)
    return rows


def word_length(name: str, points: int) -> list[dict]:
    """Fixed-point bound and measured error per word length (8, 16, 32 bits)."""
    ctl = load(shipped.controller(name))
    rows = []
    for bits in (8, 16, 32):
        try:
            ex = export_controller(ctl, "c99-fixed", bits=bits)
        except DefinitionError:
            rows.append({"controller": name, "bits": bits, "bound": None, "measured": None})
            continue
        checked = verify(ex, points)
        rows.append({"controller": name, "bits": bits,
                     "bound": max(ex.max_error_bound.values()),
                     "measured": max(checked.error.values()), "ok": checked.ok})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--json", metavar="OUT.json", help="also write the numbers here")
    args = parser.parse_args()
    arm = shutil.which("arm-none-eabi-gcc")
    result: dict = {"speed": {}, "memory": [], "word_length": []}
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-bench-") as tmp:
        folder = Path(tmp)
        for name in SPEED:
            ns = speed(name, folder, args.quick)
            result["speed"][name] = ns
            base = ns["C table, double"]
            print(f"\n{name}: ns per call (ratio to the exported C table, double)")
            for label, value in ns.items():
                print(f"  {label:<46} {value:12.1f} ns  {value / base:10.1f} x")
        resolutions = (11, 51, 201)
        for name in REPORT:
            result["memory"].extend(memory(name, folder, resolutions, arm))
    print("\ncode + table bytes (object file text + data, cc -O2"
          + (", Cortex-M4 -Os" if arm else "; no arm-none-eabi-gcc") + ") and error bound")
    for row in result["memory"]:
        m4 = f"{row['cortex_m4_bytes']:9d}" if "cortex_m4_bytes" in row else ""
        print(f"  {row['controller']:<18} {row['variant']:<16} {row['target']:<10} "
              f"{row['nodes']:8d} nodes {row['bytes']:9d} B {m4} B   error {row['error']:.3g}")
    print("\nfixed point: proven bound and measured error against word length")
    for name in REPORT:
        rows = word_length(name, 500 if args.quick else 3000)
        result["word_length"].extend(rows)
        for row in rows:
            if row["bound"] is None:
                print(f"  {name:<18} {row['bits']:2d} bits: breakpoints collide (not exported)")
            else:
                print(f"  {name:<18} {row['bits']:2d} bits: bound {row['bound']:.3g}, "
                      f"measured {row['measured']:.3g}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
