"""Measuring exports: ns per call of generated C, object-file bytes, and the direct rule
evaluation in C that a table replaces (the report's §6.5 proposals; used by
``benchmarks/c_export.py`` and the reproduction's performance section).

Timing: a C main loops over 4096 seeded inputs in the input ranges (raw limits for the fixed
form), best of 25 rounds. Direct rules: fuzzify (shoulder–triangle partitions), product
rules, weighted average of singletons — what the report's ``libfuzzy.c`` does — for
controllers of the report's form (:func:`fuzzyarm.experiments.flc_peers.spec_of`).
"""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

from fuzzyarm.deploy.export import Export
from fuzzyarm.deploy.verify import CFLAGS, build

ARM = ("-std=c99", "-mcpu=cortex-m4", "-mthumb", "-Os", "-ffunction-sections")
"""Flags of the Cortex-M4 size measurement (``arm-none-eabi-gcc``)."""

_HARNESS = """\
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{header}"
#define M 4096
static unsigned long long s = 88172645463325252ULL;
static double uni(void)
{{
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return (double)(s >> 11) / 9007199254740992.0;
}}
int main(int argc, char **argv)
{{
    long reps = argc > 1 ? atol(argv[1]) : 100, r;
    int i, k;
    double best = 1e300;
{decls}    volatile double sink = 0.0;
    for (i = 0; i < M; ++i) {{
{fill}    }}
    for (k = 0; k < 25; ++k) {{
        struct timespec t0, t1;
        double ns;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (r = 0; r < reps; ++r)
            for (i = 0; i < M; ++i) {{
                {call};
                sink += {sum};
            }}
        clock_gettime(CLOCK_MONOTONIC, &t1);
        ns = ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / ((double)reps * M);
        if (ns < best)
            best = ns;
    }}
    printf("%.4f\\n", best);
    return 0;
}}
"""


def harness(func: str, header: str, ranges, n_out: int, raw: str | None = None,
             limits=None) -> str:
    """A timing main for ``func(in..., &out...)`` over 4096 seeded inputs (raw: fixed type)."""
    ctype = raw or "double"
    decls = "".join(f"    static {ctype} x{d}[M];\n" for d in range(len(ranges)))
    decls += f"    {ctype} " + ", ".join(f"y{k}" for k in range(n_out)) + ";\n"
    fill = ""
    for d, (lo, hi) in enumerate(limits or ranges):
        lo, hi = float(lo), float(hi)
        fill += f"        x{d}[i] = ({ctype})({lo!r} + {hi - lo!r} * uni());\n"
    args = ", ".join([f"x{d}[i]" for d in range(len(ranges))]
                     + [f"&y{k}" for k in range(n_out)])
    total = " + ".join(f"(double)y{k}" for k in range(n_out))
    return _HARNESS.format(header=header, decls=decls, fill=fill, call=f"{func}({args})",
                           sum=total)


def c_ns(folder: Path, sources: list[str], harness: str, reps: int) -> float:
    (folder / "bench.c").write_text(harness)
    exe = build(folder, [*sources, "bench.c"], "bench", CFLAGS)
    out = subprocess.run([str(exe), str(reps)], capture_output=True, text=True, check=True)
    return float(out.stdout)


def object_bytes(folder: Path, source: str, cc: str = "cc", flags=CFLAGS) -> int:
    """text + data bytes of ``source`` compiled to an object file."""
    obj = folder / (Path(source).stem + ".o")
    subprocess.run([cc, *flags, "-c", source, "-o", obj.name], cwd=folder, check=True,
                   capture_output=True)
    size = "arm-none-eabi-size" if cc.startswith("arm-") else "size"
    line = subprocess.run([size, obj.name], cwd=folder, capture_output=True, text=True,
                          check=True).stdout.splitlines()[1].split()
    return int(line[0]) + int(line[1])


def rules_source(ctl, name: str) -> tuple[str, str]:
    """(header, source) of direct rule evaluation in C for a report-form controller
    (shoulder/triangle partitions, one product rule per term combination, singletons)."""
    from fuzzyarm.experiments.flc_peers import spec_of

    spec = spec_of(ctl)
    names = list(spec["inputs"])
    (_, _, values), rules = spec["output"], spec["rules"]
    terms = {n: {t: i for i, t in enumerate(spec["inputs"][n][2])} for n in names}
    sig = (f"void {name}_rules(" + ", ".join(f"double x{d}" for d in range(len(names)))
           + ", double *out)")
    src = [f'#include "{name}_rules.h"\n\n']
    for d, n in enumerate(names):
        peaks = ", ".join(repr(float(p)) for p in spec["inputs"][n][1])
        src.append(f"static const double peaks{d}[] = {{{peaks}}};\n")
    cells = ", ".join("{" + ", ".join(str(terms[v][t]) for v, t in ante) + "}"
                      for ante, _ in rules)
    src.append(f"static const unsigned char rule_term[{len(rules)}][{len(names)}] = "
               f"{{{cells}}};\n")
    src.append(f"static const double rule_value[{len(rules)}] = {{"
               + ", ".join(repr(float(values[o])) for _, o in rules) + "};\n\n")
    src.append("""\
/* degrees of a shoulder-triangles-shoulder partition with peaks p at x */
static void degrees(const double *p, int n, double x, double *mu)
{
    int k;
    for (k = 0; k < n; ++k)
        mu[k] = 0.0;
    if (x <= p[0]) {
        mu[0] = 1.0;
        return;
    }
    if (x >= p[n - 1]) {
        mu[n - 1] = 1.0;
        return;
    }
    for (k = 0; k < n - 1; ++k)
        if (x < p[k + 1]) {
            double t = (x - p[k]) / (p[k + 1] - p[k]);
            mu[k] = 1.0 - t;
            mu[k + 1] = t;
            return;
        }
}

""")
    body = [sig + "\n{\n"]
    for d, n in enumerate(names):
        body.append(f"    double mu{d}[{len(spec['inputs'][n][1])}];\n")
    body.append("    double num = 0.0, den = 0.0;\n    int r;\n")
    for d, n in enumerate(names):
        body.append(f"    degrees(peaks{d}, {len(spec['inputs'][n][1])}, x{d}, mu{d});\n")
    prod = " * ".join(f"mu{d}[rule_term[r][{d}]]" for d in range(len(names)))
    body.append(f"    for (r = 0; r < {len(rules)}; ++r) {{\n        double a = {prod};\n"
                "        num += a * rule_value[r];\n        den += a;\n    }\n"
                "    *out = den > 0.0 ? num / den : 0.0;\n}\n")
    header = f"#ifndef {name.upper()}_RULES_H\n#define {name.upper()}_RULES_H\n{sig};\n#endif\n"
    return header, "".join(src + body)




def export_ns(export: Export, reps: int = 40) -> float:
    """ns per call of ``export``'s ``NAME_evaluate`` (compiled ``-O2``), see the module doc."""
    table, fixed = export.table, export.fixed
    limits = [(int(g[0]), int(g[-1])) for g in fixed.grids] if fixed else None
    main = harness(f"{export.name}_evaluate", f"{export.name}.h", table.ranges,
                   len(table.outputs), f"int{fixed.bits}_t" if fixed else None, limits)
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-time-") as tmp:
        export.write(tmp)
        return c_ns(Path(tmp), [f"{export.name}.c"], main, reps)


def rules_ns(ctl, reps: int = 40) -> float:
    """ns per call of :func:`rules_source`'s direct rule evaluation of ``ctl`` (``-O2``)."""
    header, source = rules_source(ctl, "bench")
    with tempfile.TemporaryDirectory(prefix="fuzzyarm-time-") as tmp:
        folder = Path(tmp)
        (folder / "bench_rules.h").write_text(header)
        (folder / "bench_rules.c").write_text(source)
        main = harness("bench_rules", "bench_rules.h", [v.range for v in ctl.inputs], 1)
        return c_ns(folder, ["bench_rules.c"], main, reps)
