"""Read MATLAB Fuzzy Logic Toolbox ``.fis`` files (and fuzzylite's dialect of them).

``loads_fis(text, file=..., semantics="matlab")`` parses the classic text format
(``[System]``, ``[Input1]`` …, ``[Output1]`` …, ``[Rules]``) into a :class:`Controller`;
``dumps_fis(ctl)`` (:mod:`fuzzyarm.fuzzy.fis_write`) writes it back.

Mapping (``.fis`` → engine):

* ``Type``: ``mamdani`` (fuzzy-set outputs; ``AndMethod`` ``OrMethod`` ``ImpMethod``
  ``AggMethod`` min/prod, max/probor, min/prod, max/sum/probor, ``DefuzzMethod``
  centroid/bisector/mom/som/lom), ``sugeno`` (``constant``/``linear`` outputs, ``wtaver``: the
  weighted average over rules, or ``wtsum``: the weighted sum), and fuzzylite's ``hybrid``
  (each output by its terms: Sugeno ones weighted, the others by ``DefuzzMethod``) and
  ``tsukamoto`` (monotonic output terms, each rule's value the term's inverse at its strength).
  fuzzylite's norm names (``einstein_product``, ``bounded_sum`` …) are read too; an empty
  method (``''``) takes MATLAB's default.
* Membership functions by MATLAB's names and parameter orders, as MATLAB evaluates them, and
  fuzzylite's extensions (:mod:`fuzzyarm.fuzzy.fis_terms`).
* Rules ``1 -2 0, 3 (0.5) : 1``: one term index per input (negative = NOT, 0 = not used),
  then one per output, the weight, and the connective (1 = AND, 2 = OR). A negative output
  index is MATLAB's NOT in a consequent: the complement of that term's set (a
  :class:`~fuzzyarm.fuzzy.membership.Complement` term named ``not <term>``; under
  ``semantics="fuzzylite"`` fuzzylite's hedge ``not`` on the conclusion instead). A fraction
  of an index is fuzzylite's hedge (.01 seldom, .05 somewhat, .2 very, .3 extremely, .4 very
  very, .99 any). ``# RuleBlock name`` comments (fuzzylite's) start rule blocks. A rule whose
  input indices are all 0 fires always (AND) or never (OR), as in MATLAB (with a
  ``FileWarning``); under ``semantics="fuzzylite"`` it is refused (fuzzylite's export of a
  chained rule, which has lost the output it reads).
* fuzzylite's ``LockPrevious=1`` and ``LockRange=1`` of an output (its FIS importer reads
  them; ``Enabled`` and other keys are ignored).
* Names are kept as written (blanks and non-ASCII letters included). As MATLAB rules refer to
  terms and variables by index, a repeated membership-function name, or an output named like
  an input, is made unique by a suffix (``_2``, ``_3`` …) with a ``FileWarning``.

``semantics`` — how the controller evaluates:

* ``"matlab"`` (the default), MATLAB's ``evalfis``: Mamdani outputs sampled at 101 points
  (``NumSamplePoints``) and defuzzified on the samples, inputs out of their range evaluated as
  given, and an ``EvaluationWarning`` when an input is out of range or no rule fires (then the
  output is the middle of its range, or the file's ``Default=``);
* ``"fuzzylite"``, as fuzzylite's own FIS importer reads the file: centroids over 1000 cell
  midpoints, inputs as given, no warnings, NaN when no rule fires (unless ``Default=``), and
  NOT in a consequent as fuzzylite's hedge.

The format has no place for the integration resolution or the out-of-range policy.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from fuzzyarm.fuzzy.conditions import And, Is, Not, Or
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fis_terms import (
    AGG,
    AND,
    CRISP,
    IMP,
    MAMDANI_DEFUZZ,
    OR,
    SUGENO_DEFUZZ,
    read_term,
)
from fuzzyarm.fuzzy.fis_write import dumps_fis
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Complement, Constant, Linear, MembershipFunction, Singleton
from fuzzyarm.fuzzy.model import InputVariable, OutputVariable, Rule, RuleBlock, Term
from fuzzyarm.infra.errors import DefinitionError, FileWarning, ParseError, warn

__all__ = ["dumps_fis", "loads_fis"]

SEMANTICS = ("matlab", "fuzzylite")
MATLAB_SAMPLES = 101  # evalfis's default NumSamplePoints
FUZZYLITE_RESOLUTION = 1000  # fuzzylite's integral defuzzifiers
_TYPES = ("mamdani", "sugeno", "hybrid", "tsukamoto")
_HEDGES = {
    1: ("seldom",),
    5: ("somewhat",),
    20: ("very",),
    30: ("extremely",),
    40: ("very", "very"),
    99: ("any",),
}  # fmt: skip  (hundredths of an index)


@dataclass(frozen=True)
class _Item:
    key: str
    value: str
    line: int
    column: int  # of the value


_SECTION = re.compile(r"\[\s*([A-Za-z]+)(\d*)\s*\]\s*$")
_MF = re.compile(
    r"\s*'(?P<name>[^']*)'\s*:\s*'(?P<type>[^',]*)'?\s*,\s*\[(?P<params>.*)\]\s*$"
)  # fuzzylite writes 'binarymf,[…] without the closing quote
_RULE = re.compile(r"^(?P<body>[^(:]*)\((?P<weight>[^)]*)\)\s*:\s*(?P<conn>\S+)\s*$")
_BLOCK = re.compile(r"#\s*RuleBlock\s*(?P<name>.*?)\s*$")


@dataclass
class _Output:
    """What a rule needs of an output: its name, terms, Sugeno or not, complements made."""

    name: str
    terms: list
    sugeno: bool
    complements: dict  # term index -> name of its complement term


class _Reader:
    def __init__(self, text: str, file: str, semantics: str):
        if semantics not in SEMANTICS:
            raise DefinitionError(
                f"`semantics` must be one of {', '.join(SEMANTICS)}, got {semantics!r}"
            )
        self.file, self.semantics = file, semantics
        self.sections: list[tuple[str, int, int, dict[str, _Item]]] = []  # kind, index, line
        self.rules: list[tuple[str, int, str]] = []  # text, line, block name
        self.names: set[str] = set()  # variable names so far
        self._split(text)

    def error(self, message: str, line: int, column: int = 1) -> ParseError:
        return ParseError(message, self.file, line, column)

    def warn(self, message: str, line: int, column: int = 1) -> None:
        warn(f"{self.file}:{line}:{column}: {message}", FileWarning)

    def _split(self, text: str) -> None:
        current: dict[str, _Item] | None = None
        in_rules, block = False, "rules"
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            indent = len(raw) - len(raw.lstrip()) + 1
            if in_rules and _BLOCK.match(line):
                block = _BLOCK.match(line).group("name") or f"block{number}"
                continue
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
                self.rules.append((raw, number, block))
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
        if len(v) >= 2 and v[0] == v[-1] and v[0] in "'\"":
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
        if key not in items or not self.string(items[key]).strip():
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
        name = self.string(self.get(system, "Name", "[System]", sline)).strip() or "fis"
        kind_item = self.get(system, "Type", "[System]", sline)
        kind = self.string(kind_item).lower()
        if kind not in _TYPES:
            raise self.error(
                f"unsupported Type {kind!r} (supported: {', '.join(_TYPES)})",
                kind_item.line,
                kind_item.column,
            )
        ops = {
            "and_op": self.choice(system, "AndMethod", AND, "min"),
            "or_op": self.choice(system, "OrMethod", OR, "max"),
            "activation": self.choice(system, "ImpMethod", IMP, "min"),
        }
        aggregation = self.choice(system, "AggMethod", AGG, "max")
        table = {**MAMDANI_DEFUZZ, **SUGENO_DEFUZZ} if kind == "hybrid" else (
            MAMDANI_DEFUZZ if kind == "mamdani" else SUGENO_DEFUZZ
        )  # fmt: skip
        defuzz = self.choice(system, "DefuzzMethod", table, "cog" if kind == "mamdani" else "wa")
        inputs = [self.variable(s, kind, None) for s in self._numbered("Input")]
        outputs = [self.variable(s, kind, defuzz) for s in self._numbered("Output")]
        for key, found in (("NumInputs", inputs), ("NumOutputs", outputs)):
            if key in system and self.integer(system[key]) != len(found):
                item = system[key]
                raise self.error(
                    f"{key}={item.value} but the file has {len(found)} such sections",
                    item.line,
                    item.column,
                )
        if "NumRules" in system and self.integer(system["NumRules"]) != len(self.rules):
            item = system["NumRules"]
            message = f"NumRules={item.value} but [Rules] has {len(self.rules)} rules"
            if self.integer(item) > len(self.rules):  # a file cut short
                raise self.error(message, item.line, item.column)
            self.warn(f"{message}; all {len(self.rules)} are read", item.line, item.column)
        outs = [_Output(v.name, list(v.terms), v.defuzzifier in _WEIGHTED, {}) for v in outputs]
        rules = [(self.rule(text, line, inputs, outs), block) for text, line, block in self.rules]
        outputs = [
            _with_terms(var, out.terms) for var, out in zip(outputs, outs, strict=True)
        ]  # the complements made for NOT consequents
        blocks = _blocks(rules, ops, {o.name: "sum" if o.sugeno else aggregation for o in outs})
        matlab = self.semantics == "matlab"
        try:
            ctl = Controller(
                name,
                tuple(inputs),
                tuple(outputs),
                blocks,
                out_of_range="extend",
                diagnostics="warning" if matlab else "none",
            )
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

    def _unique(self, name: str, taken: set[str], what: str, line: int, column: int) -> str:
        """``name``, or with the first free suffix ``_2``, ``_3`` … (and a warning)."""
        if name not in taken:
            return name
        k = 2
        while f"{name}_{k}" in taken:
            k += 1
        self.warn(f"{what} {name!r} is used twice; this one is read as '{name}_{k}'", line, column)
        return f"{name}_{k}"

    def variable(self, section, kind: str, defuzz: str | None):
        skind, index, sline, items = section
        where = f"[{skind}{index}]"
        name_item = self.get(items, "Name", where, sline)
        name = self.string(name_item).strip()
        name = self._unique(name, self.names, "variable name", name_item.line, name_item.column)
        self.names.add(name)
        rng_item = self.get(items, "Range", where, sline)
        text = rng_item.value
        if not (text.startswith("[") and text.endswith("]")):
            raise self.error(
                f"{where} Range: expected [lo hi], got {text}", rng_item.line, rng_item.column
            )
        rng = self.vector(text[1:-1], f"{where} Range", rng_item.line, rng_item.column)
        point_ok = skind == "Output" and kind in ("sugeno", "hybrid")  # fuzzylite's TSK outputs
        if len(rng) != 2 or not (rng[0] < rng[1] or (point_ok and rng[0] == rng[1])):
            raise self.error(
                f"{where} Range: expected [lo hi] with lo < hi, got {text}",
                rng_item.line,
                rng_item.column,
            )
        terms = self.terms(items, where, sline, name, skind == "Output", kind)
        try:
            if skind == "Input":
                return InputVariable(name, tuple(rng), tuple(terms))
            return self.output(items, where, name, tuple(rng), terms, kind, defuzz)
        except DefinitionError as exc:
            raise self.error(str(exc), sline) from None

    def terms(self, items, where, sline, var: str, output: bool, kind: str) -> list[Term]:
        count = self.integer(self.get(items, "NumMFs", where, sline))
        terms: list[Term] = []
        for i in range(1, count + 1):
            item = self.get(items, f"MF{i}", where, sline)
            m = _MF.match(item.value)
            if m is None:
                raise self.error(
                    f"{where} MF{i}: expected 'name':'type',[params], got {item.value}",
                    item.line,
                    item.column,
                )
            mf_type, tname = m.group("type").strip().lower(), m.group("name").strip()
            if mf_type == "function":
                params = m.group("params")
            else:
                params = self.vector(m.group("params"), f"{where} MF{i}", item.line, item.column)
            try:
                if output and kind == "sugeno" and mf_type not in CRISP:
                    raise DefinitionError("Sugeno outputs need constant or linear terms")
                if mf_type in CRISP[:2] and not (output and kind != "mamdani"):
                    raise DefinitionError(f"{mf_type} terms are only valid for Sugeno outputs")
                mf = read_term(mf_type, params)
                taken = {t.name for t in terms}
                unique = self._unique(tname, taken, f"{var!r}: term", item.line, item.column)
                terms.append(Term(unique, mf))
            except DefinitionError as exc:
                raise self.error(
                    f"variable {var!r}, term {tname!r} ({mf_type}): {exc}", item.line, item.column
                ) from None
        extra = sorted(
            k for k in items if k.startswith("MF") and k[2:].isdigit() and int(k[2:]) > count
        )
        if extra:
            item = items[extra[0]]
            raise self.error(f"{where}: {extra[0]} is beyond NumMFs={count}", item.line)
        return terms

    def output(self, items, where, name, rng, terms, kind, defuzz) -> OutputVariable:
        crisp = bool(terms) and all(isinstance(t.mf, Singleton | Linear | Function) for t in terms)
        if kind == "tsukamoto":
            method = "tsukamoto"
        elif kind == "sugeno" or (kind == "hybrid" and crisp):
            method = defuzz if defuzz in SUGENO_DEFUZZ.values() else "wa"
            if method == "wa" and any(isinstance(t.mf, Linear | Function) for t in terms):
                method = "tsk"
            if method in ("tsk", "ws"):  # TSK constants
                terms = [
                    Term(t.name, Constant(t.mf.value)) if isinstance(t.mf, Singleton) else t
                    for t in terms
                ]
        else:
            method = defuzz if defuzz in MAMDANI_DEFUZZ.values() else "cog"
        default = (rng[0] + rng[1]) / 2.0 if self.semantics == "matlab" else math.nan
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
        sampled = method in MAMDANI_DEFUZZ.values()
        matlab = self.semantics == "matlab"
        return OutputVariable(
            name,
            rng,
            tuple(terms),
            method,
            default,
            resolution=(MATLAB_SAMPLES if matlab else FUZZYLITE_RESOLUTION) if sampled else 1001,
            integration=("points" if matlab else "midpoint") if sampled else "trapezoid",
            lock_previous=self.flag(items, "LockPrevious"),
            lock_range=self.flag(items, "LockRange"),
        )

    def flag(self, items, key: str) -> bool:
        """fuzzylite's ``LockPrevious=1`` / ``LockRange=1`` (0 or absent: False)."""
        if key not in items:
            return False
        item = items[key]
        if item.value not in ("0", "1"):
            raise self.error(f"{key}: expected 0 or 1, got {item.value!r}", item.line, item.column)
        return item.value == "1"

    def rule(self, raw: str, line: int, inputs, outputs: list[_Output]) -> Rule:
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
                term, hedges = self._term(var.name, var.terms, index, line, column)
                atom = Is(var.name, term, hedges)
                literals.append(Not(atom) if index < 0 else atom)
        if not literals:
            literals = [self._no_input(inputs[0].name, m.group("conn"), line, column)]
        consequents, conclusion_hedges = [], []
        for out, index in zip(outputs, cons, strict=True):
            if index != 0:
                term, hedges = self._term(out.name, out.terms, index, line, column)
                if term is None:
                    raise self.error(f"a rule cannot conclude {out.name!r} IS any", line, column)
                if index < 0:
                    term, hedges = self._negated(out, term, hedges, line, column)
                consequents.append((out.name, term))
                conclusion_hedges.append(hedges)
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
            return Rule(antecedent, tuple(consequents), weight[0], tuple(conclusion_hedges))
        except DefinitionError as exc:
            raise self.error(str(exc), line, column) from None

    def _no_input(self, first: str, connective: str, line: int, column: int):
        """A rule whose antecedent indices are all 0: in MATLAB every input is "don't care",
        1 under AND and 0 under OR, so the rule always (AND) or never (OR) fires. fuzzylite
        writes a chained rule (one reading an output) so, losing what it reads: refused."""
        if self.semantics == "fuzzylite":
            raise self.error(
                "rule uses no input (all antecedent indices are 0): fuzzylite writes a chained "
                "rule so, without the output it reads; read its .fll or .fcl export instead",
                line,
                column,
            )
        always = connective != "2"
        self.warn(
            "rule uses no input (all antecedent indices are 0): as in MATLAB it "
            + ("always fires (AND of don't-cares is 1)" if always else "never fires (OR of 0s)"),
            line,
            column,
        )
        anything = Is(first, None, ("any",))
        return anything if always else Not(anything)

    def _term(self, var: str, terms, index: float, line: int, column: int):
        """(term name or None, hedges) of index ``index`` of a variable with ``terms``."""
        k = int(abs(index))
        hundredths = round((abs(index) - k) * 100)
        if hundredths not in (0, *_HEDGES) or abs(abs(index) - k - hundredths / 100) > 1e-9:
            raise self.error(
                f"term index {index:g} of {var!r} is not a whole number (nor a fuzzylite "
                f"hedge: .01 .05 .2 .3 .4 .99)",
                line,
                column,
            )
        hedges = _HEDGES.get(hundredths, ())
        if k == 0 and hedges == ("any",):
            return None, hedges
        if not 1 <= k <= len(terms):
            raise self.error(
                f"term index {index:g} of {var!r} is not in 1..{len(terms)}", line, column
            )
        return terms[k - 1].name, hedges

    def _negated(self, out: _Output, term: str, hedges, line: int, column: int):
        """A NOT consequent: fuzzylite's hedge, or MATLAB's complement of the term's set."""
        if self.semantics == "fuzzylite":
            return term, ("not", *hedges)
        k = next(i for i, t in enumerate(out.terms) if t.name == term)
        mf = out.terms[k].mf
        if out.sugeno or not isinstance(mf, MembershipFunction) or isinstance(mf, Singleton):
            raise self.error(
                f"NOT of {out.name!r} term {term!r} needs a fuzzy set (a Mamdani output)",
                line,
                column,
            )
        if k not in out.complements:
            taken = {t.name for t in out.terms}
            name = self._unique(f"not {term}", taken, f"{out.name!r}: term", line, column)
            out.complements[k] = name
            out.terms.append(Term(name, Complement(mf)))
        return out.complements[k], hedges


_WEIGHTED = ("wa", "tsk", "ws", "tsukamoto")


def _with_terms(var: OutputVariable, terms: list[Term]) -> OutputVariable:
    if len(terms) == len(var.terms):
        return var
    return OutputVariable(
        var.name, var.range, tuple(terms), var.defuzzifier, var.default, var.resolution,
        var.integration,
    )  # fmt: skip


def _blocks(rules, ops: dict[str, str], accumulation: dict[str, str]) -> tuple[RuleBlock, ...]:
    """Rule blocks in file order, one per ``# RuleBlock`` name and accumulation (a rule
    concluding outputs that accumulate differently is split, one part per block)."""
    groups: dict[tuple[str, str], list[Rule]] = {}
    for rule, block in rules:
        parts: dict[str, list[int]] = {}
        for i, (var, _) in enumerate(rule.consequents):
            parts.setdefault(accumulation[var], []).append(i)
        for acc, idx in parts.items():
            part = rule
            if len(idx) < len(rule.consequents):
                part = Rule(
                    rule.antecedent,
                    tuple(rule.consequents[i] for i in idx),
                    rule.weight,
                    tuple(rule.conclusion_hedges[i] for i in idx),
                )
            groups.setdefault((block, acc), []).append(part)
    if not groups:
        return (RuleBlock("rules", (), accumulation=next(iter(accumulation.values()), "max"),
                          **ops),)  # fmt: skip
    names: set[str] = set()
    out = []
    for (block, acc), block_rules in groups.items():
        name = block if block not in names else f"{block}_{acc}"
        names.add(name)
        out.append(RuleBlock(name, tuple(block_rules), accumulation=acc, **ops))
    return tuple(out)


def loads_fis(text: str, file: str = "<string>", semantics: str = "matlab") -> Controller:
    """Parse ``.fis`` text into a :class:`Controller` evaluating with ``semantics``
    (``"matlab"`` or ``"fuzzylite"``, see the module); ``ParseError`` with line and column."""
    return _Reader(text, file, semantics).read()
