"""Read and write MATLAB Fuzzy Logic Toolbox ``.fis`` files.

``loads_fis(text, file=...)`` parses the classic text format (``[System]``, ``[Input1]`` …,
``[Output1]`` …, ``[Rules]``) into a :class:`Controller`; ``dumps_fis(ctl)`` writes it back.

Mapping (MATLAB → engine):

* Mamdani systems: ``AndMethod`` min/prod, ``OrMethod`` max/probor, ``ImpMethod`` min/prod,
  ``AggMethod`` max/sum, ``DefuzzMethod`` centroid/bisector/mom/som/lom.
* Sugeno systems (``DefuzzMethod='wtaver'``): outputs with only ``constant`` terms become
  singleton outputs with the weighted average (``"wa"``, FCL COGS, summed over rules — exactly
  MATLAB's per-rule weighted average); outputs with ``linear`` terms become ``"tsk"``.
* Membership functions, with MATLAB's parameter orders: ``trimf [a b c]``, ``trapmf [a b c
  d]``, ``gaussmf [sigma c]``, ``gauss2mf [sigma1 c1 sigma2 c2]`` (``GaussianProduct``),
  ``gbellmf [a b c]``, ``sigmf [a c]``, ``dsigmf``/``psigmf [a1 c1 a2 c2]``
  (``SigmoidDifference``/``SigmoidProduct``), ``pimf [a b c d]``, ``smf``/``zmf [a b]``
  (``SShape``/``ZShape``), ``linsmf [a b]`` (``Ramp(a, b)``), ``linzmf [a b]`` (``Ramp(b,
  a)``), and ``constant``/``linear`` for Sugeno outputs; fuzzylite terms MATLAB has no name for
  (Cosine, Spike, Concave, Arc, SemiEllipse, Binary, formulas) are refused. A ``trapmf``
  whose flat top starts at (or before) the range's lower end is read as a left shoulder (and
  symmetrically a right shoulder): identical on the range, which is all the controller ever
  sees (inputs are clamped to, or rejected outside, their range).
* Rules ``1 -2 0, 3 (0.5) : 1``: one term index per input (negative = NOT, 0 = not used),
  then one per output, the weight, and the connective (1 = AND, 2 = OR).

What happens when no rule fires: MATLAB returns the middle of the output range; that is the
default unless the output section has a ``Default=`` line (as fuzzylite writes, and as
``dumps_fis`` writes when the default is not the middle of the range). The format has no place
for rule-block names, the integration resolution or the out-of-range policy (defaults used).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from fuzzyarm.fuzzy.catalogue import build, mf_from_points, parameters, spelling, spellings
from fuzzyarm.fuzzy.catalogue import number_text as _num
from fuzzyarm.fuzzy.conditions import And, Is, Not, Or
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.membership import (
    Constant,
    LeftShoulder,
    Linear,
    MembershipFunction,
    PiecewiseLinear,
    Ramp,
    Rectangle,
    RightShoulder,
    Singleton,
)
from fuzzyarm.fuzzy.model import InputVariable, OutputVariable, Rule, RuleBlock, Term
from fuzzyarm.infra.errors import DefinitionError, ParseError

__all__ = ["dumps_fis", "loads_fis"]

_AND = {"min": "min", "prod": "prod"}
_OR = {"max": "max", "probor": "probor"}
_IMP = {"min": "min", "prod": "prod"}
_AGG = {"max": "max", "sum": "sum"}
_MAMDANI_DEFUZZ = {
    "centroid": "cog",
    "bisector": "bisector",
    "mom": "mom",
    "som": "som",
    "lom": "lom",
}


@dataclass(frozen=True)
class _Item:
    key: str
    value: str
    line: int
    column: int  # of the value


_SECTION = re.compile(r"\[\s*([A-Za-z]+)(\d*)\s*\]\s*$")
_MF = re.compile(r"\s*'(?P<name>[^']*)'\s*:\s*'(?P<type>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]\s*$")
_RULE = re.compile(r"^(?P<body>[^(:]*)\((?P<weight>[^)]*)\)\s*:\s*(?P<conn>\S+)\s*$")


class _Reader:
    def __init__(self, text: str, file: str):
        self.file = file
        self.sections: list[tuple[str, int, int, dict[str, _Item]]] = []  # kind, index, line
        self.rules: list[tuple[str, int]] = []
        self._split(text)

    def error(self, message: str, line: int, column: int = 1) -> ParseError:
        return ParseError(message, self.file, line, column)

    def _split(self, text: str) -> None:
        current: dict[str, _Item] | None = None
        in_rules = False
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            indent = len(raw) - len(raw.lstrip()) + 1
            if not line or line.startswith(("%", "#")):
                continue
            m = _SECTION.match(line)
            if m:
                kind = m.group(1).capitalize()
                if kind not in ("System", "Input", "Output", "Rules"):
                    raise self.error(
                        f"unknown section [{m.group(1)}{m.group(2)}] "
                        "(expected [System], [InputN], [OutputN] or [Rules])",
                        number,
                        indent,
                    )
                in_rules = kind == "Rules"
                current = {}
                self.sections.append((kind, int(m.group(2) or 0), number, current))
                continue
            if current is None:
                raise self.error(f"expected a section header like [System], got {line!r}", number)
            if in_rules:
                self.rules.append((raw, number))
                continue
            if "=" not in line:
                raise self.error(f"expected 'Key=value', got {line!r}", number, indent)
            key, value = raw.split("=", 1)
            key = key.strip()
            if key in current:
                raise self.error(f"duplicate key {key!r} in this section", number, indent)
            current[key] = _Item(key, value.strip(), number, raw.index("=") + 2)

    # -- value helpers
    def get(self, items: dict[str, _Item], key: str, where: str, line: int) -> _Item:
        if key not in items:
            raise self.error(f"{where}: missing {key}=", line)
        return items[key]

    def string(self, item: _Item) -> str:
        v = item.value
        if len(v) >= 2 and v[0] == v[-1] == "'":
            return v[1:-1]
        raise self.error(
            f"{item.key}: expected a quoted string like 'text', got {v}", item.line, item.column
        )

    def integer(self, item: _Item) -> int:
        try:
            return int(item.value)
        except ValueError:
            raise self.error(
                f"{item.key}: expected an integer, got {item.value!r}", item.line, item.column
            ) from None

    def vector(self, text: str, what: str, line: int, column: int) -> list[float]:
        try:
            values = [float(v) for v in text.replace(",", " ").split()]
        except ValueError:
            raise self.error(f"{what}: expected numbers, got [{text}]", line, column) from None
        if not all(math.isfinite(v) for v in values):
            raise self.error(f"{what}: numbers must be finite, got [{text}]", line, column)
        return values

    def choice(self, items, key: str, table: dict[str, str], default: str) -> str:
        if key not in items:
            return default
        value = self.string(items[key])
        if value.lower() not in table:
            raise self.error(
                f"unsupported {key} {value!r} (supported: {', '.join(table)})",
                items[key].line,
                items[key].column,
            )
        return table[value.lower()]

    # -- structure
    def read(self) -> Controller:
        systems = [s for s in self.sections if s[0] == "System"]
        if not systems:
            raise self.error("missing [System] section", 1)
        _, _, sline, system = systems[0]
        name = self.string(self.get(system, "Name", "[System]", sline))
        kind_item = self.get(system, "Type", "[System]", sline)
        kind = self.string(kind_item).lower()
        if kind not in ("mamdani", "sugeno"):
            raise self.error(
                f"unsupported Type {kind!r} (supported: mamdani, sugeno)",
                kind_item.line,
                kind_item.column,
            )
        and_op = self.choice(system, "AndMethod", _AND, "min")
        or_op = self.choice(system, "OrMethod", _OR, "max")
        activation = self.choice(system, "ImpMethod", _IMP, "min")
        if kind == "mamdani":
            accumulation = self.choice(system, "AggMethod", _AGG, "max")
            defuzz = self.choice(system, "DefuzzMethod", _MAMDANI_DEFUZZ, "cog")
        else:  # Sugeno output = Σ w z / Σ w over rules, whatever AggMethod says
            accumulation = "sum"
            self.choice(system, "DefuzzMethod", {"wtaver": "wa"}, "wa")
        inputs = [self.variable(s, kind, None) for s in self._numbered("Input")]
        outputs = [
            self.variable(s, kind, defuzz if kind == "mamdani" else None)
            for s in self._numbered("Output")
        ]
        for key, found in (("NumInputs", inputs), ("NumOutputs", outputs)):
            if key in system and self.integer(system[key]) != len(found):
                item = system[key]
                raise self.error(
                    f"{key}={item.value} but the file has {len(found)} such sections",
                    item.line,
                    item.column,
                )
        rules = [self.rule(text, line, inputs, outputs) for text, line in self.rules]
        if "NumRules" in system and self.integer(system["NumRules"]) != len(rules):
            item = system["NumRules"]
            raise self.error(
                f"NumRules={item.value} but [Rules] has {len(rules)} rules", item.line, item.column
            )
        block = RuleBlock("rules", tuple(rules), and_op, or_op, activation, accumulation)
        try:
            ctl = Controller(name, tuple(inputs), tuple(outputs), (block,))
            ctl.plan()  # what only evaluation would find (overflowing sums, centroids) is found now
        except DefinitionError as exc:
            raise self.error(str(exc), sline) from None
        return ctl

    def _numbered(self, kind: str):
        found = sorted((s for s in self.sections if s[0] == kind), key=lambda s: s[1])
        for expected, section in enumerate(found, start=1):
            if section[1] != expected:
                raise self.error(
                    f"expected section [{kind}{expected}], got [{kind}{section[1]}]", section[2]
                )
        return found

    def variable(self, section, kind: str, defuzz: str | None):
        skind, index, sline, items = section
        where = f"[{skind}{index}]"
        name = self.string(self.get(items, "Name", where, sline))
        rng_item = self.get(items, "Range", where, sline)
        text = rng_item.value
        if not (text.startswith("[") and text.endswith("]")):
            raise self.error(
                f"{where} Range: expected [lo hi], got {text}", rng_item.line, rng_item.column
            )
        rng = self.vector(text[1:-1], f"{where} Range", rng_item.line, rng_item.column)
        if len(rng) != 2 or not rng[0] < rng[1]:
            raise self.error(
                f"{where} Range: expected [lo hi] with lo < hi, got {text}",
                rng_item.line,
                rng_item.column,
            )
        count = self.integer(self.get(items, "NumMFs", where, sline))
        terms, types = [], set()
        for i in range(1, count + 1):
            item = self.get(items, f"MF{i}", where, sline)
            m = _MF.match(item.value)
            if m is None:
                raise self.error(
                    f"{where} MF{i}: expected 'name':'type',[params], got {item.value}",
                    item.line,
                    item.column,
                )
            mf_type = m.group("type").lower()
            params = self.vector(m.group("params"), f"{where} MF{i}", item.line, item.column)
            try:
                mf = _mf(mf_type, params, tuple(rng), output=skind == "Output", kind=kind)
                terms.append(Term(m.group("name"), mf))
            except DefinitionError as exc:
                raise self.error(
                    f"variable {name!r}, term {m.group('name')!r} ({mf_type}): {exc}",
                    item.line,
                    item.column,
                ) from None
            types.add(mf_type)
        extra = sorted(
            k for k in items if k.startswith("MF") and k[2:].isdigit() and int(k[2:]) > count
        )
        if extra:
            item = items[extra[0]]
            raise self.error(f"{where}: {extra[0]} is beyond NumMFs={count}", item.line)
        try:
            if skind == "Input":
                return InputVariable(name, tuple(rng), tuple(terms))
            default = (rng[0] + rng[1]) / 2.0
            if "Default" in items:
                item = items["Default"]
                try:
                    default = float(item.value)
                except ValueError:
                    raise self.error(
                        f"{where} Default: expected a number, got {item.value!r}",
                        item.line,
                        item.column,
                    ) from None
            if defuzz is None and "linear" in types:  # first-order TSK: constants stay TSK
                defuzz = "tsk"
                terms = [
                    Term(t.name, Constant(t.mf.value)) if isinstance(t.mf, Singleton) else t
                    for t in terms
                ]
            return OutputVariable(name, tuple(rng), tuple(terms), defuzz or "wa", default)
        except DefinitionError as exc:
            raise self.error(str(exc), sline) from None

    def rule(self, raw: str, line: int, inputs, outputs) -> Rule:
        column = len(raw) - len(raw.lstrip()) + 1
        m = _RULE.match(raw.strip())
        if m is None:
            raise self.error(
                f"expected a rule like '1 2, 3 (1) : 1', got {raw.strip()!r}", line, column
            )
        body = m.group("body")
        if "," in body:
            left, right = body.split(",", 1)
        else:
            numbers = body.split()
            left, right = " ".join(numbers[: len(inputs)]), " ".join(numbers[len(inputs) :])
        ante = self.vector(left, "rule antecedent", line, column)
        cons = self.vector(right, "rule consequent", line, column)
        if len(ante) != len(inputs) or len(cons) != len(outputs):
            raise self.error(
                f"expected {len(inputs)} input and {len(outputs)} output indices, "
                f"got {len(ante)} and {len(cons)}",
                line,
                column,
            )
        literals = []
        for var, index in zip(inputs, ante, strict=True):
            if index != 0:
                atom = Is(var.name, self._term(var, index, line, column))
                literals.append(Not(atom) if index < 0 else atom)
        if not literals:
            raise self.error("rule uses no input (all antecedent indices are 0)", line, column)
        consequents = []
        for var, index in zip(outputs, cons, strict=True):
            if index < 0:
                raise self.error("negated consequents are not supported", line, column)
            if index > 0:
                consequents.append((var.name, self._term(var, index, line, column)))
        if not consequents:
            raise self.error("rule concludes no output (all output indices are 0)", line, column)
        connective = m.group("conn")
        if connective not in ("1", "2"):
            raise self.error(
                f"expected connective 1 (AND) or 2 (OR) after ':', got {connective!r}",
                line,
                column + m.start("conn"),
            )
        weight = self.vector(m.group("weight"), "rule weight", line, column)
        if len(weight) != 1:
            raise self.error("expected one rule weight in parentheses", line, column)
        if len(literals) == 1:
            antecedent = literals[0]
        else:
            antecedent = And(*literals) if connective == "1" else Or(*literals)
        try:
            return Rule(antecedent, tuple(consequents), weight[0])
        except DefinitionError as exc:
            raise self.error(str(exc), line, column) from None

    def _term(self, var, index: float, line: int, column: int) -> str:
        k = int(abs(index))
        if k != abs(index) or not 1 <= k <= len(var.terms):
            raise self.error(
                f"term index {index:g} of {var.name!r} is not in 1..{len(var.terms)}",
                line,
                column,
            )
        return var.terms[k - 1].name


_MATLAB = spellings("fis")  # MATLAB's names (see the term catalogue)


def _mf(mf_type: str, p: list[float], rng: tuple[float, float], output: bool, kind: str):
    lo, hi = rng
    shape = _MATLAB.get(mf_type)
    if shape is not None and shape.arity is not None and len(p) != shape.arity:
        raise DefinitionError(f"{mf_type} takes {shape.arity} parameters, got {len(p)}")
    if mf_type in ("constant", "linear"):
        if not output or kind != "sugeno":
            raise DefinitionError(f"{mf_type} terms are only valid for Sugeno outputs")
        if not p:
            raise DefinitionError("linear takes the input coefficients and a constant")
    elif output and kind == "sugeno":
        raise DefinitionError("Sugeno outputs need constant or linear terms")
    if shape is None:
        raise DefinitionError(
            f"unsupported membership function type (supported: {', '.join(_MATLAB)})"
        )
    if mf_type == "trapmf":
        a, b, c, d = p
        if a == b and c == d and b < c:
            return Rectangle(b, c)
        if a == b <= lo and c < d:
            return LeftShoulder(c, d)
        if c == d >= hi and a < b:
            return RightShoulder(a, b)
    return build(shape, p)


def loads_fis(text: str, file: str = "<string>") -> Controller:
    """Parse MATLAB ``.fis`` text into a :class:`Controller` (``ParseError`` with line/column)."""
    return _Reader(text, file).read()


# ----------------------------------------------------------------------------- writer


def _vec(values) -> str:
    return "[" + " ".join(_num(v) for v in values) + "]"


def _mf_fis(var, term, kind: str) -> tuple[str, list[float]]:
    """The .fis type and parameters of ``term``, checked to read back to the same degrees on
    the variable's range (``DefinitionError`` if the format cannot hold the term)."""
    output = isinstance(var, OutputVariable)
    if not output and isinstance(term.mf, Singleton):
        raise DefinitionError(
            f"variable {var.name!r}, term {term.name!r}: a singleton input term has no .fis "
            "equivalent"
        )
    mf_type, params = _mf_params(var, term)
    where = f"variable {var.name!r}, term {term.name!r}"
    try:
        back = _mf(mf_type, params, var.range, output, kind)
    except DefinitionError as exc:
        raise DefinitionError(
            f"{where}: {type(term.mf).__name__} becomes {mf_type} {_vec(params)} in .fis, which "
            f"is not valid there ({exc})"
        ) from None
    if isinstance(term.mf, MembershipFunction) and isinstance(back, MembershipFunction):
        lo, hi = var.range
        xs = np.linspace(lo, hi, 257)
        if term.mf.piecewise_linear:
            xs = np.concatenate([xs, [x for x, _ in term.mf.points() if lo <= x <= hi]])
        if not np.allclose(term.mf.degrees(xs), back.degrees(xs), rtol=0.0, atol=1e-12):
            raise DefinitionError(
                f"{where}: {type(term.mf).__name__} has no .fis equivalent on the range "
                f"[{_num(lo)}, {_num(hi)}] ({mf_type} {_vec(params)} differs)"
            )
    return mf_type, params


def _mf_params(var, term) -> tuple[str, list[float]]:
    mf, (lo, hi) = term.mf, var.range
    if isinstance(mf, PiecewiseLinear):
        mf = mf_from_points(mf.points())
    if isinstance(mf, Constant):
        mf = Singleton(mf.value)
    if isinstance(mf, Rectangle):
        return "trapmf", [mf.a, mf.a, mf.b, mf.b]
    if isinstance(mf, LeftShoulder):
        x0 = min(lo, mf.a)
        return "trapmf", [x0, x0, mf.a, mf.b]
    if isinstance(mf, RightShoulder):
        x1 = max(hi, mf.b)
        return "trapmf", [mf.a, mf.b, x1, x1]
    shape = _MATLAB["linzmf"] if isinstance(mf, Ramp) and mf.start > mf.end else spelling("fis", mf)
    if shape is None:
        raise DefinitionError(
            f"variable {var.name!r}, term {term.name!r}: {type(mf).__name__} has no .fis "
            f"equivalent (MATLAB has {', '.join(_MATLAB)}; write it to FLL)"
        )
    return shape.name, parameters(shape, mf)


def _system_kind(ctl: Controller) -> str:
    methods = {v.defuzzifier for v in ctl.outputs}
    if methods <= {"wa", "tsk"}:
        for var in ctl.outputs:
            for t in var.terms:
                if not isinstance(t.mf, Singleton | Constant | Linear):
                    raise DefinitionError(
                        f"output {var.name!r}, term {t.name!r}: a weighted average of fuzzy "
                        "sets has no .fis equivalent (Sugeno outputs need constants)"
                    )
        return "sugeno"
    for var in ctl.outputs:
        for t in var.terms:
            if isinstance(t.mf, Singleton | Constant | Linear):
                raise DefinitionError(
                    f"output {var.name!r}, term {t.name!r}: Mamdani .fis outputs need fuzzy "
                    f"sets, not singletons (defuzzifier {var.defuzzifier!r})"
                )
    if len(methods) > 1:
        raise DefinitionError(
            f"outputs use different defuzzifiers ({', '.join(sorted(methods))}); "
            "a .fis file has one DefuzzMethod"
        )
    return "mamdani"


def _check_sugeno_accumulation(block: RuleBlock) -> None:
    """MATLAB Sugeno systems sum over rules; other accumulations agree only if no output term
    is concluded by two rules (then each term's degree is that one rule's degree)."""
    if block.accumulation == "sum":
        return
    seen = set()
    for rule in block.rules:
        for pair in rule.consequents:
            if pair in seen:
                raise DefinitionError(
                    f"rule block {block.name!r}: accumulation {block.accumulation!r} with "
                    f"term {pair[1]!r} of {pair[0]!r} concluded by several rules has no .fis "
                    "equivalent (MATLAB Sugeno systems sum over rules; use accumulation 'sum')"
                )
            seen.add(pair)


def _literal(expr, index: dict) -> tuple[str, int]:
    negated = isinstance(expr, Not)
    atom = expr.arg if negated else expr
    if not isinstance(atom, Is) or atom.hedges:
        raise DefinitionError("only 'v IS t' and 'v IS NOT t' conditions fit a .fis rule")
    if atom.variable not in index:
        raise DefinitionError(f"a .fis rule cannot read output {atom.variable!r} (chained)")
    terms = index[atom.variable]
    k = terms.index(atom.term) + 1
    return atom.variable, -k if negated else k


def _rule_line(rule: Rule, ctl: Controller) -> str:
    index = {v.name: v.term_names for v in ctl.inputs + ctl.outputs}
    expr = rule.antecedent
    connective = 2 if isinstance(expr, Or) else 1
    try:
        parts = expr.args if isinstance(expr, And | Or) else (expr,)
        literals = [_literal(p, index) for p in parts]
    except DefinitionError as exc:
        raise DefinitionError(f"rule '{rule}': {exc} (one AND or OR list of them)") from None
    ante = dict.fromkeys(ctl.input_names, 0)
    for var, k in literals:
        if ante[var]:
            raise DefinitionError(f"rule '{rule}': {var!r} appears twice; a .fis rule allows once")
        ante[var] = k
    cons = dict.fromkeys(ctl.output_names, 0)
    for var, term in rule.consequents:
        if cons[var]:
            raise DefinitionError(f"rule '{rule}': {var!r} is concluded twice")
        cons[var] = index[var].index(term) + 1
    left = " ".join(str(k) for k in ante.values())
    right = " ".join(str(k) for k in cons.values())
    return f"{left}, {right} ({_num(rule.weight)}) : {connective}"


def _check_fis(ctl: Controller) -> None:
    """``DefinitionError`` naming the first feature of ``ctl`` that a .fis file cannot hold
    (besides those the writer checks as it goes)."""
    for block in ctl.blocks:
        if block.rule_activation.method != "general":
            raise DefinitionError(
                f"rule block {block.name!r}: a .fis file has no rule activation "
                f"{block.rule_activation.method!r} (write it to FLL)"
            )
        if block.and_op not in _AND.values():
            raise DefinitionError(f"AND operator {block.and_op!r} has no .fis equivalent")
        if block.activation not in _IMP.values():
            raise DefinitionError(
                f"implication {block.activation!r} has no .fis equivalent (write it to FLL)"
            )
        for rule in block.rules:
            if any(rule.conclusion_hedges):
                raise DefinitionError(f"rule '{rule}': a .fis rule has no hedges in conclusions")
    for var in ctl.outputs:
        if var.defuzzifier not in (*_MAMDANI_DEFUZZ.values(), "wa", "tsk"):
            raise DefinitionError(
                f"output {var.name!r}: defuzzifier {var.defuzzifier!r} has no .fis equivalent"
            )
        if var.lock_previous or var.lock_range:
            what = "lock_previous" if var.lock_previous else "lock_range"
            raise DefinitionError(f"output {var.name!r}: a .fis file cannot hold {what}")
        if var.range[0] == var.range[1]:
            raise DefinitionError(
                f"output {var.name!r}: a .fis Range needs lo < hi, got a point "
                f"({var.range[0]}); write it to FCL or FLL"
            )


def dumps_fis(ctl: Controller) -> str:
    """Write ``ctl`` as MATLAB ``.fis`` text; ``DefinitionError`` if the format cannot hold it."""
    _check_fis(ctl)
    variables = ctl.inputs + ctl.outputs
    for item in (ctl, *variables, *(t for v in variables for t in v.terms)):
        if "'" in item.name:
            raise DefinitionError(f"name {item.name!r} cannot be written to .fis (quote in it)")
    kind = _system_kind(ctl)
    if len({(b.and_op, b.or_op, b.activation, b.accumulation) for b in ctl.blocks}) > 1:
        raise DefinitionError("rule blocks with different operators do not fit one .fis file")
    block = ctl.blocks[0] if ctl.blocks else RuleBlock("rules", ())
    rules = ctl.rules
    if block.or_op not in _OR.values():
        raise DefinitionError(f"OR operator {block.or_op!r} has no .fis equivalent")
    if kind == "sugeno":
        _check_sugeno_accumulation(RuleBlock(block.name, rules, accumulation=block.accumulation))
        agg, defuzz = "sum", "wtaver"
    else:
        if block.accumulation not in _AGG.values():
            raise DefinitionError(f"accumulation {block.accumulation!r} has no .fis equivalent")
        agg = block.accumulation
        defuzz = next(k for k, v in _MAMDANI_DEFUZZ.items() if v == ctl.outputs[0].defuzzifier)
    out = [
        "[System]",
        f"Name='{ctl.name}'",
        f"Type='{kind}'",
        "Version=2.0",
        f"NumInputs={len(ctl.inputs)}",
        f"NumOutputs={len(ctl.outputs)}",
        f"NumRules={len(rules)}",
        f"AndMethod='{block.and_op}'",
        f"OrMethod='{block.or_op}'",
        f"ImpMethod='{block.activation}'",
        f"AggMethod='{agg}'",
        f"DefuzzMethod='{defuzz}'",
    ]
    for label, variables in (("Input", ctl.inputs), ("Output", ctl.outputs)):
        for i, var in enumerate(variables, start=1):
            out += ["", f"[{label}{i}]", f"Name='{var.name}'", f"Range={_vec(var.range)}"]
            out.append(f"NumMFs={len(var.terms)}")
            for k, term in enumerate(var.terms, start=1):
                mf_type, params = _mf_fis(var, term, kind)
                out.append(f"MF{k}='{term.name}':'{mf_type}',{_vec(params)}")
            if label == "Output" and var.default != (var.range[0] + var.range[1]) / 2.0:
                out.append(f"Default={_num(var.default)}")
    out += ["", "[Rules]"]
    out += [_rule_line(rule, ctl) for rule in rules]
    return "\n".join(out) + "\n"
