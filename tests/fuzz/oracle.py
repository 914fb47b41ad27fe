"""The fuzzing oracle and the mutation engine shared by the fuzz tests and the long campaigns.

``check(text, fmt)`` runs one controller text (FCL, FIS or FLL) through load → evaluate →
compile → convert to FCL, FIS and FLL → load and raises ``Crash`` for anything the project
promises never to do: an exception that is not a ``FuzzyarmError``, a non-finite result (NaN
only where an output's default is NaN), a NaN ``max_error``, or a converted file that does not
read back to the same controller (up to what the target format documents it does not store).

``mutate(text, rng)`` applies one to three random edits (numbers swapped for extreme values,
deep nesting, odd characters, deleted/duplicated lines and tokens, truncation; for FLL also
hedge chains, deep formulas and swapped term kinds, norms and activation methods).
"""

from __future__ import annotations

import math
import random
import re
import traceback
from dataclasses import replace
from pathlib import Path

import numpy as np

from fuzzyarm.fuzzy import dumps_fcl, dumps_fis, dumps_fll, loads_fcl, loads_fis, loads_fll
from fuzzyarm.infra.errors import FuzzyarmError

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
SEED_DIRS = (ROOT / "src/fuzzyarm/data/controllers", ROOT / "tests/fuzzy/data", HERE / "seeds")
CORPUS = HERE / "corpus"
READERS = {"fcl": loads_fcl, "fis": loads_fis, "fll": loads_fll}
WRITERS = {"fcl": dumps_fcl, "fis": dumps_fis, "fll": dumps_fll}


class Crash(Exception):
    """A broken promise: the message says which stage and what went wrong."""


def seeds() -> list[tuple[str, str, str]]:
    """(name, format, text) of the shipped controllers, the test data, the seeds written for
    the fuzzer (``seeds/``) and the FLL conversion of every FCL/FIS one FLL can hold."""
    out = []
    for folder in SEED_DIRS:
        for path in sorted(folder.rglob("*")):
            if path.suffix[1:] in READERS:
                out.append((path.name, path.suffix[1:], path.read_text(encoding="utf-8")))
    for name, fmt, text in list(out):
        if fmt != "fll":
            try:
                out.append((f"{name}.fll", "fll", dumps_fll(READERS[fmt](text, file=name))))
            except FuzzyarmError:  # what only .fis holds (complements, names with blanks …)
                pass
    return out


# ------------------------------------------------------------------------------- oracle


def _points(ctl, rng: np.random.Generator) -> dict[str, np.ndarray]:
    cols = {}
    for var in ctl.inputs:
        lo, hi = var.range
        width = hi - lo if math.isfinite(hi - lo) else max(abs(lo), abs(hi))
        fixed = [lo, hi, lo / 2 + hi / 2, lo - 0.1 * width, hi + 0.1 * width]
        cols[var.name] = np.concatenate([fixed, rng.uniform(lo / 2, hi / 2, 3) * 2])
    return cols


def _finite(where: str, ctl, out: dict) -> None:
    for var in ctl.outputs:
        y = np.asarray(out[var.name], dtype=float)
        bad = ~np.isfinite(y)
        if math.isnan(var.default):
            bad &= ~np.isnan(y)
        if bad.any():
            raise Crash(f"{where}: output {var.name!r} is not finite ({y[bad][0]})")


def _stage(where: str, call):
    """Run ``call()``; None for a project error, the value otherwise; Crash for anything else."""
    try:
        return call()
    except FuzzyarmError:
        return None
    except Exception as exc:
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
        raise Crash(f"{where}: {type(exc).__name__}: {exc}\n{''.join(tb[-3:])}") from None


def check(text: str, fmt: str, seed: int = 0, compile_: bool = True) -> str:
    """Run the pipeline on ``text`` (format "fcl", "fis" or "fll"); the stage reached, or
    ``Crash``."""
    rng = np.random.default_rng(seed)
    ctl = _stage("load", lambda: READERS[fmt](text, file="fuzz"))
    if ctl is None:
        return "rejected"
    points = _points(ctl, rng)
    out = _stage("evaluate", lambda: ctl.evaluate(points))
    if out is not None:
        _finite("evaluate", ctl, out)
        scalar = _stage("evaluate scalar", lambda: ctl.evaluate(_at(points, 2)))
        if scalar is not None:
            _finite("evaluate scalar", ctl, scalar)
    if compile_:
        compiled = _stage("compile", lambda: ctl.compile(resolution=11, check_points=50))
        if compiled is not None:
            if math.isnan(compiled.max_error):
                raise Crash("compile: max_error is NaN")
            got = _stage("compiled evaluate", lambda: compiled.evaluate(points))
            if got is not None:
                _finite("compiled evaluate", ctl, got)
    for target, dumps in WRITERS.items():
        written = _stage(f"write {target}", lambda dumps=dumps: dumps(ctl))
        if written is None:
            continue
        back = _stage(f"read back {target}", lambda t=target, w=written: READERS[t](w, "back"))
        if back is None:
            raise Crash(f"convert to {target}: the written file is rejected by its reader")
        _same(target, ctl, _restore(target, back, ctl), points)
    return "passed"


def _restore(target: str, back, ctl):
    """``back`` with what ``target`` does not store taken from ``ctl``: the integration rule
    (FLL's centroids always integrate by midpoints), and for FCL/FIS also each output's
    resolution and the out-of-range policy."""
    original = {v.name: v for v in ctl.outputs}
    keep = ("integration",) if target == "fll" else ("integration", "resolution")
    outputs = tuple(
        replace(v, **{k: getattr(original[v.name], k) for k in keep}) for v in back.outputs
    )
    policy = back.out_of_range if target == "fll" else ctl.out_of_range
    return replace(back, outputs=outputs, out_of_range=policy)


def _at(points: dict[str, np.ndarray], i: int) -> dict[str, float]:
    return {k: float(v[i]) for k, v in points.items()}


def _same(target: str, ctl, back, points) -> None:
    if back.input_names != ctl.input_names or back.output_names != ctl.output_names:
        raise Crash(f"convert to {target}: variables differ after the round trip")
    a = _stage("evaluate original", lambda: ctl.evaluate(points))
    b = _stage(f"evaluate {target} copy", lambda: back.evaluate(points))
    if (a is None) != (b is None):
        raise Crash(f"convert to {target}: one copy evaluates, the other raises")
    if a is None:
        return
    for name in ctl.output_names:
        x, y = np.asarray(a[name], float), np.asarray(b[name], float)
        scale = max(1.0, float(np.nanmax(np.abs(x), initial=0.0)))
        same = np.isclose(x, y, rtol=1e-9, atol=1e-9 * scale, equal_nan=True)
        if not same.all():
            i = int(np.argmin(same))
            raise Crash(f"convert to {target}: output {name!r} {x[i]!r} became {y[i]!r}")


# ------------------------------------------------------------------------------- mutations

NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
EXTREMES = (
    "0", "-0", "1", "-1", "1e308", "-1e308", "1e-300", "-1e-300", "1e-320", "nan", "inf",
    "-inf", "NaN", "1e400", "9" * 400, "1" + "0" * 5000, "0.5", "2", "-2", "1e15", "3.5",
)
ODD_CHARS = (
    "\u00a0", "\u2028", "\u2029", "\u3000", "\u0085", "\u001c", "\u001d", "\u001e", "\u001f",
    "\u200b", "\ufeff", "\x00", "\x07", "\t", "\r", "\n", "é", "λ", "😀", "\ud800",
    "(", ")", ";", ":", ":=", ",", "..", "'", "[", "]", "=", "%", "#", "(*", "*)", "/*", "//",
    " NOT ", " AND ", " OR ", " IS ", " WITH ", " 0 ", "-", ".", "e", "RULE ", "TERM ",
)
KEYWORDS = (
    "TERM", "RANGE", "METHOD", "DEFAULT", "ACCU", "AND", "OR", "ACT", "NOT", "IS", "IF", "THEN",
    "WITH", "END_VAR", "END_FUZZIFY", "END_DEFUZZIFY", "RULE", "COG", "COGS", "COA", "MM",
    "LM", "RM", "MAX", "MIN", "PROD", "ASUM", "BSUM", "NSUM", "TRIAN", "TRAPE", "GAUSS",
    "GBELL", "SIGM", "Linear", "Constant", "Discrete", "Rectangle", "NC", "REAL",
    "trimf", "trapmf", "gaussmf", "gbellmf", "sigmf", "constant", "linear", "sugeno",
    "mamdani", "centroid", "wtaver", "NumMFs", "Range", "MF1", "NumInputs", "NumRules",
)
FLL_WORDS = (  # term kinds, norms, defuzzifiers, activation methods, hedges, properties
    "Triangle", "Trapezoid", "Rectangle", "Gaussian", "GaussianProduct", "Bell", "Sigmoid",
    "SigmoidDifference", "SigmoidProduct", "Ramp", "SShape", "ZShape", "PiShape", "Cosine",
    "Spike", "Concave", "Arc", "SemiEllipse", "Binary", "Constant", "Linear", "Discrete",
    "Function", "Minimum", "AlgebraicProduct", "BoundedDifference", "DrasticProduct",
    "EinsteinProduct", "HamacherProduct", "NilpotentMinimum", "Maximum", "AlgebraicSum",
    "BoundedSum", "DrasticSum", "EinsteinSum", "HamacherSum", "NilpotentMaximum",
    "NormalizedSum", "UnboundedSum", "none", "Centroid", "Bisector", "MeanOfMaximum",
    "SmallestOfMaximum", "LargestOfMaximum", "WeightedAverage", "WeightedSum", "TakagiSugeno",
    "Tsukamoto", "Automatic", "General", "First", "Last", "Highest", "Lowest", "Proportional",
    "Threshold", "not", "very", "somewhat", "seldom", "extremely", "any", "if", "then", "and",
    "or", "with", "is", "true", "false", "nan", "inf", "range", "term", "rule", "default",
    "lock-range", "lock-previous", "enabled", "aggregation", "defuzzifier", "activation",
    "conjunction", "disjunction", "implication", "InputVariable", "OutputVariable", "RuleBlock",
)
FLL_SNIPPETS = (  # whole property lines
    "  lock-previous: true", "  lock-range: true", "  default: nan", "  activation: Highest 0",
    "  activation: First 3 0.5", "  activation: Last 1 1", "  activation: Lowest 5",
    "  activation: Proportional", "  activation: Threshold != 0", "  activation: Threshold < 1",
    "  term: f Function x ^ 2", "  term: f Function 1 / (x - x)", "  term: l Linear 1 2 3",
    "  term: c Constant nan", "  term: d Discrete 0 0 0 1 1 1", "  term: b Binary 0 -inf",
    "  defuzzifier: WeightedAverage Tsukamoto", "  defuzzifier: WeightedSum", "  range: 0 0",
    "  defuzzifier: Centroid 3", "  aggregation: NormalizedSum", "  enabled: false",
)


def _number(text: str, rng: random.Random) -> str:
    found = list(NUMBER.finditer(text))
    if not found:
        return _insert(text, rng)
    m = rng.choice(found)
    choice = rng.random()
    if choice < 0.5:
        new = rng.choice(EXTREMES)
    elif choice < 0.75:  # a neighbour of another number in the file: near-coincident points
        other = float(rng.choice(found).group())
        new = repr(other + rng.choice((1e-300, -1e-300, 1e-15, 5e-324)) * max(1.0, abs(other)))
    else:
        new = rng.choice(found).group()
    return text[: m.start()] + new + text[m.end() :]


def _insert(text: str, rng: random.Random) -> str:
    i = rng.randrange(len(text) + 1)
    return text[:i] + rng.choice(ODD_CHARS) + text[i:]


def _replace_space(text: str, rng: random.Random) -> str:
    spaces = [m.start() for m in re.finditer(r" ", text)]
    if not spaces:
        return _insert(text, rng)
    i = rng.choice(spaces)
    return text[:i] + rng.choice(ODD_CHARS[:12]) + text[i + 1 :]


def _delete(text: str, rng: random.Random) -> str:
    if not text:
        return text
    i = rng.randrange(len(text))
    return text[:i] + text[i + rng.randint(1, 12) :]


def _lines(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    op = rng.randrange(3)
    if op == 0:
        del lines[i]
    elif op == 1:
        lines.insert(j, lines[i])
    else:
        lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


def _keyword(text: str, rng: random.Random) -> str:
    words = list(re.finditer(r"[A-Za-z_][A-Za-z0-9_]*", text))
    if not words:
        return _insert(text, rng)
    m = rng.choice(words)
    return text[: m.start()] + rng.choice(KEYWORDS) + text[m.end() :]


def _nest(text: str, rng: random.Random) -> str:
    m = re.search(r"(?i)\bIF\b", text[rng.randrange(len(text) + 1) :]) or re.search(
        r"(?i)\bIF\b", text
    )
    depth = rng.choice((3, 50, 120, 400, 1200, 5000))
    if m is None:  # a .fis file: a long rule line instead
        return text + "\n" + "1 " * depth + ", 1 (1) : 1\n"
    start = text.find(m.group(), m.start() if m.start() else 0)
    cond_start = start + 2
    end = text.upper().find("THEN", cond_start)
    if end < 0:
        return text
    cond = text[cond_start:end]
    if rng.random() < 0.5:
        new = " (" * depth + cond + ") " * depth
    else:
        new = " NOT" * depth + cond
    return text[:cond_start] + new + text[end:]


def _fll(text: str, rng: random.Random) -> str:
    """FLL edits: a hedge chain, a deep or long formula, a swapped word or a property line."""
    if "Engine:" not in text:
        return _keyword(text, rng)
    op = rng.randrange(4)
    if op == 0:  # hedges after an "is"
        spots = [m.end() for m in re.finditer(r" is ", text)]
        if spots:
            i = rng.choice(spots)
            depth = rng.choice((2, 30, 400, 3000))
            chain = " ".join(rng.choice(("not", "very", "somewhat", "seldom", "extremely"))
                             for _ in range(depth))
            return text[:i] + chain + " " + text[i:]
    if op == 1:  # a formula: deep parentheses, long sums, power towers, unary minus chains
        depth = rng.choice((3, 60, 200, 1200, 5000))
        body = rng.choice((
            "(" * depth + "x" + ")" * depth,
            " + ".join(["x"] * depth),
            " ^ ".join(["1.0001"] * depth) + " * x",
            "-" * depth + "x",
            "max(" * depth + "x" + ", 1)" * depth,
            "exp(exp(x * 1000))",
            "log(x - x)",
        ))
        lines = text.split("\n")
        i = rng.randrange(len(lines) + 1)
        return "\n".join([*lines[:i], f"  term: f{depth} Function {body}", *lines[i:]])
    if op == 2:
        words = list(re.finditer(r"[A-Za-z_][A-Za-z0-9_-]*", text))
        if words:
            m = rng.choice(words)
            return text[: m.start()] + rng.choice(FLL_WORDS) + text[m.end() :]
    lines = text.split("\n")
    i = rng.randrange(len(lines) + 1)
    return "\n".join([*lines[:i], rng.choice(FLL_SNIPPETS), *lines[i:]])


def _truncate(text: str, rng: random.Random) -> str:
    return text[: rng.randrange(len(text) + 1)]


MUTATORS = (
    (_number, 5),
    (_insert, 2),
    (_replace_space, 1),
    (_delete, 2),
    (_lines, 2),
    (_keyword, 2),
    (_nest, 1),
    (_fll, 2),
    (_truncate, 0.3),
)


def mutate(text: str, rng: random.Random) -> str:
    """``text`` with one to three random edits."""
    ops = [m for m, _ in MUTATORS]
    weights = [w for _, w in MUTATORS]
    for _ in range(rng.randint(1, 3)):
        text = rng.choices(ops, weights)[0](text, rng)
    return text
