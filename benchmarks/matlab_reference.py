"""A deliberately naive, independent reference of MATLAB's ``evalfis`` for ``.fis`` files.

It shares no code with ``fuzzyarm.fuzzy``: its own reader (indices only, no names), the
membership functions as MATLAB documents their formulas (degenerate parameters included:
``trimf [a a a]`` is 1 at exactly ``a``, ``smf``/``zmf`` with ``a ≥ b`` are steps at their
middle, ``gbellmf`` takes any sign of ``b``), and the inference of MATLAB's ``fis.c``, one
point at a time: a don't-care input counts 1 under AND and 0 under OR, NOT is 1 − μ, the
weight multiplies the strength; Mamdani outputs are sampled at ``points`` (101) points of their
range, implied (min/prod), aggregated (max/sum/probor) and defuzzified on the samples
(centroid Σ xμ/Σ μ, bisector the first sample where the running sum reaches half, mean /
smallest / largest of the samples of the largest degree); Sugeno outputs are the weighted
average (``wtaver``) or sum (``wtsum``) of their rules; an output no rule reaches (zero
strength, or zero sampled area) is the middle of its range (or the ``Default=`` that
fuzzylite's and fuzzyarm's writers add, which MATLAB's files do not have); inputs are used as
given.

``departures`` reproduce GNU Octave's fuzzy-logic-toolkit 0.4.6 instead, one known difference
from MATLAB each (``OCTAVE`` holds them all): ``"no_default"`` — no middle of the range when
no rule fires, the empty set is defuzzified as it is (a centroid or weighted average 0/0 = NaN,
the mean of maximum the middle, the smallest/largest of maximum the range ends);
``"trapz"`` — centroids by ``trapz``; ``"bisector_index"`` — the bisector is the sample index
its halving search stops at; ``"merge_locations"`` — Sugeno rules with the same output value
are first merged with ``AggMethod`` (``max`` in most files) rather than each weighted.

``evaluate(text, rows)`` → outputs (N, outputs) for input rows (N, inputs);
``UnsupportedFis`` for what the reference does not implement (custom functions …).
"""

from __future__ import annotations

import itertools
import math
import re

import numpy as np

__all__ = ["OCTAVE", "UnsupportedFis", "evaluate", "parse"]

OCTAVE = ("no_default", "trapz", "bisector_index", "merge_locations")


class UnsupportedFis(ValueError):
    """The file uses something this reference does not implement."""


def parse(text: str) -> dict:
    """{"system": {key: value}, "inputs": [...], "outputs": [...], "rules": [(ante, cons,
    weight, connective)]}; each variable {"range": (lo, hi), "mfs": [(type, params)]}."""
    sections: list[tuple[str, dict, list]] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line[0] in "%#":
            continue
        head = re.fullmatch(r"\[(\w+?)(\d*)\]", line)
        if head:
            sections.append((head.group(1).lower(), {}, []))
        elif sections and sections[-1][0] == "rules":
            sections[-1][2].append(line)
        elif sections and "=" in line:
            key, value = line.split("=", 1)
            sections[-1][1][key.strip()] = value.strip().strip("'\"")
    system = next(s[1] for s in sections if s[0] == "system")

    def variable(items: dict) -> dict:
        lo, hi = (float(v) for v in items["Range"].strip("[]").replace(",", " ").split())
        mfs = []
        for k in range(1, int(items["NumMFs"]) + 1):
            m = re.fullmatch(r"'?[^']*'?\s*:\s*'?([^',]*)'?\s*,\s*\[(.*)\]", items[f"MF{k}"])
            params = [float(v) for v in m.group(2).replace(",", " ").split()]
            mfs.append((m.group(1).strip().lower(), params))
        default = float(items["Default"]) if "Default" in items else (lo + hi) / 2
        return {"range": (lo, hi), "mfs": mfs, "default": default}

    inputs = [variable(s[1]) for s in sections if s[0] == "input"]
    outputs = [variable(s[1]) for s in sections if s[0] == "output"]
    rules = []
    for line in next((s[2] for s in sections if s[0] == "rules"), []):
        m = re.fullmatch(r"([^(:]*)\(([^)]*)\)\s*:\s*(\d)", line)
        numbers = [float(v) for v in m.group(1).replace(",", " ").split()]
        rules.append((numbers[: len(inputs)], numbers[len(inputs) :], float(m.group(2)),
                      int(m.group(3))))  # fmt: skip
    return {"system": system, "inputs": inputs, "outputs": outputs, "rules": rules}


def _smf(x: float, a: float, b: float) -> float:
    if a >= b:
        return float(x >= (a + b) / 2)
    if x <= a:
        return 0.0
    if x <= (a + b) / 2:
        return 2 * ((x - a) / (b - a)) ** 2
    if x <= b:
        return 1 - 2 * ((b - x) / (b - a)) ** 2
    return 1.0


def _zmf(x: float, a: float, b: float) -> float:
    if a >= b:
        return float(x <= (a + b) / 2)
    return 1.0 - _smf(x, a, b)


def _sig(x: float, a: float, c: float) -> float:
    z = -a * (x - c)
    return 0.0 if z > 700 else 1.0 / (1.0 + math.exp(z))


def _gauss(x: float, s: float, c: float) -> float:
    return math.exp(-((x - c) ** 2) / (2 * s * s))


def mf(kind: str, p: list[float], x: float) -> float:
    """MATLAB's membership function ``kind`` with parameters ``p`` at ``x``."""
    if kind == "trimf":
        a, b, c = p
        y = 0.0
        if a != b and a < x < b:
            y = (x - a) / (b - a)
        if b != c and b < x < c:
            y = (c - x) / (c - b)
        return 1.0 if x == b else y
    if kind == "trapmf":
        a, b, c, d = p
        y1 = 1.0 if x >= b else (0.0 if x < a else ((x - a) / (b - a) if a != b else 0.0))
        y2 = 1.0 if x <= c else (0.0 if x > d else ((d - x) / (d - c) if c != d else 0.0))
        return min(y1, y2)
    if kind == "gaussmf":
        return _gauss(x, p[0], p[1])
    if kind == "gauss2mf":
        y1 = _gauss(x, p[0], p[1]) if x <= p[1] else 1.0
        y2 = _gauss(x, p[2], p[3]) if x >= p[3] else 1.0
        return y1 * y2
    if kind == "gbellmf":
        u = abs((x - p[2]) / p[0])
        power = math.inf if u == 0 and p[1] < 0 else u ** (2 * p[1])
        return 1.0 / (1.0 + power)
    if kind == "sigmf":
        return _sig(x, p[0], p[1])
    if kind == "dsigmf":
        return abs(_sig(x, p[0], p[1]) - _sig(x, p[2], p[3]))
    if kind == "psigmf":
        return _sig(x, p[0], p[1]) * _sig(x, p[2], p[3])
    if kind == "smf":
        return _smf(x, *p)
    if kind == "zmf":
        return _zmf(x, *p)
    if kind == "pimf":
        return _smf(x, p[0], p[1]) * _zmf(x, p[2], p[3])
    if kind == "linsmf":
        return min(1.0, max(0.0, (x - p[0]) / (p[1] - p[0])))
    if kind == "linzmf":
        return min(1.0, max(0.0, (p[1] - x) / (p[1] - p[0])))
    raise UnsupportedFis(f"membership function {kind!r}")


def _strengths(fis: dict, x: list[float]) -> list[float]:
    system = fis["system"]
    degrees = [[mf(k, p, xi) for k, p in v["mfs"]] for v, xi in zip(fis["inputs"], x, strict=True)]
    out = []
    for ante, _, weight, connective in fis["rules"]:
        values = []
        for j, index in enumerate(ante):
            k = int(abs(index))
            if k != abs(index):
                raise UnsupportedFis("hedge (fractional) rule indices")
            if k == 0:
                values.append(1.0 if connective == 1 else 0.0)
            else:
                d = degrees[j][k - 1]
                values.append(1 - d if index < 0 else d)
        if connective == 1:
            op = system.get("AndMethod", "min")
            w = min(values) if op == "min" else math.prod(values) if op == "prod" else None
        else:
            op = system.get("OrMethod", "max")
            w = max(values) if op == "max" else None
            if op == "probor":
                w = 0.0
                for v in values:
                    w = w + v - w * v
        if w is None:
            raise UnsupportedFis(f"method {op!r}")
        out.append(w * weight)
    return out


def _defuzz(kind: str, z: np.ndarray, s: np.ndarray, mid: float, departures) -> float:
    if s.sum() == 0 and "no_default" not in departures:
        return mid
    if kind == "centroid":
        if "trapz" in departures:
            area = _trapz(s, z)
            return _trapz(z * s, z) / area if area > 0 else math.nan
        return float((z * s).sum() / s.sum()) if s.sum() > 0 else math.nan
    if kind == "bisector":
        if "bisector_index" in departures:
            return _octave_bisector(z, s)
        return float(z[np.argmax(np.cumsum(s) >= s.sum() / 2)])
    top = z[s == s.max()]
    return float({"mom": top.mean, "som": top.min, "lom": top.max}[kind]())


def _trapz(y: np.ndarray, x: np.ndarray) -> float:
    """Octave's ``trapz(x, y)``."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2)


def _octave_bisector(z: np.ndarray, s: np.ndarray) -> float:
    """The toolkit's halving search for the bisector, which returns the index it stopped at."""
    half = _trapz(s, z) / 2
    lower, upper, count, midpoint = 1, len(z), 1, 1
    while lower <= upper and count < len(z):
        count += 1
        midpoint = int(np.floor((lower + upper) / 2 + 0.5))  # Octave's round: half away from 0
        left = _trapz(np.where(np.arange(1, len(z) + 1) <= midpoint, s, 0.0), z)
        if left - half > 0:
            upper = midpoint
        else:
            lower = midpoint
    return float(midpoint)


def evaluate(text: str, rows: np.ndarray, points: int = 101, departures=()) -> np.ndarray:
    """Outputs (N, outputs) of the ``.fis`` ``text`` for input ``rows`` (N, inputs), as
    MATLAB computes them (or with Octave's ``departures``)."""
    fis = parse(text)
    system = fis["system"]
    kind = system.get("Type", "mamdani").lower()
    if kind not in ("mamdani", "sugeno"):
        raise UnsupportedFis(f"Type {kind!r}")
    defuzz = system.get("DefuzzMethod", "centroid" if kind == "mamdani" else "wtaver").lower()
    out = np.empty((len(rows), len(fis["outputs"])))
    for n, x in enumerate(np.asarray(rows, dtype=float)):
        w = _strengths(fis, list(x))
        for i, var in enumerate(fis["outputs"]):
            lo, hi = var["range"]
            mid = var["default"]
            used = [(r, c[i]) for r, (_, c, _, _) in enumerate(fis["rules"]) if c[i] != 0]
            if kind == "sugeno":
                agg = system.get("AggMethod", "sum") if "merge_locations" in departures else ""
                out[n, i] = _sugeno(var, used, w, list(x), defuzz, mid, agg, departures)
                continue
            z = np.linspace(lo, hi, points)
            s = np.zeros(points)
            for r, index in used:
                k = int(abs(index))
                shape = np.array([mf(*var["mfs"][k - 1], zi) for zi in z])
                shape = 1 - shape if index < 0 else shape
                imp = system.get("ImpMethod", "min")
                implied = np.minimum(w[r], shape) if imp == "min" else w[r] * shape
                agg = system.get("AggMethod", "max")
                if agg == "max":
                    s = np.maximum(s, implied)
                elif agg == "sum":
                    s = s + implied
                elif agg == "probor":
                    s = s + implied - s * implied
                else:
                    raise UnsupportedFis(f"AggMethod {agg!r}")
            fired = any(w[r] > 0 for r, _ in used) or "no_default" in departures
            out[n, i] = _defuzz(defuzz, z, s, mid, departures) if fired else mid
    return out


def _sugeno(var, used, w, x, defuzz: str, mid: float, merge: str, departures) -> float:
    """The weighted average (sum) of the rules' values; ``merge``: Octave's merging of the
    rules with equal values by that aggregation first."""
    pairs = []
    for r, index in used:
        if index < 0:
            raise UnsupportedFis("NOT in a Sugeno consequent")
        kind, p = var["mfs"][int(index) - 1]
        z = p[0] if kind == "constant" else float(np.dot(p[:-1], x) + p[-1])
        if w[r] != 0 or not merge:
            pairs.append([z, w[r]])
    if merge:
        pairs.sort(key=lambda pair: pair[0])
        for a, b in itertools.pairwise(pairs):
            if a[0] == b[0]:
                b[1] = {"sum": a[1] + b[1], "max": max(a[1], b[1]),
                        "probor": a[1] + b[1] - a[1] * b[1]}[merge]  # fmt: skip
                a[1] = 0.0
    num = sum(z * h for z, h in pairs)
    den = sum(h for _, h in pairs)
    if den == 0:
        return math.nan if "no_default" in departures else mid
    return num if defuzz == "wtsum" else num / den
