"""Read and write fuzzylite's FuzzyLite Language (FLL).

``loads_fll(text, file=...)`` parses one ``Engine:`` into a :class:`Controller`; ``dumps_fll``
writes FLL that reads back into an equal controller. An FLL file is a list of ``key: value``
lines; ``Engine:``, ``InputVariable:``, ``OutputVariable:`` and ``RuleBlock:`` start sections,
indented lines set their properties, ``#`` starts a comment.

Mapping (FLL → fuzzyarm):

* terms: ``Triangle Trapezoid Rectangle Gaussian Bell Sigmoid Ramp Discrete Constant Linear``
  and the rest of fuzzylite's catalogue by the same names (``Bell center width slope`` is
  ``Bell(a=width, b=slope, c=center)``, ``Sigmoid inflection slope`` is ``Sigmoid(slope,
  center)``, ``Discrete x y …`` a ``PiecewiseLinear``, ``Linear c… k`` one coefficient per input
  then the constant); a trailing term height must be 1;
* ``conjunction``/``disjunction``/``implication``/``aggregation``: fuzzylite's norm names
  (``Minimum``, ``AlgebraicProduct``, ``Maximum``, ``AlgebraicSum``, ``EinsteinSum`` …, see
  :mod:`fuzzyarm.fuzzy.norms`); ``none`` gives min / max / min / sum (unused where fuzzylite
  would use none); an output's ``aggregation`` becomes the accumulation of the blocks concluding
  it, so one block cannot conclude outputs with different aggregations;
* ``defuzzifier``: ``Centroid [resolution]`` (``cog``, midpoint integration, fuzzylite's
  default resolution 1000), ``Bisector``, ``MeanOfMaximum``, ``SmallestOfMaximum``,
  ``LargestOfMaximum``, ``WeightedAverage [TakagiSugeno|Tsukamoto|Automatic]`` (``tsk`` or
  ``tsukamoto``, inferred from the terms when automatic), ``WeightedSum`` (``ws``);
* ``lock-range`` of the inputs: all true = ``out_of_range="clamp"``, all false = ``"extend"``;
  of an output: ``lock_range``; ``lock-previous``, ``default`` (``nan`` allowed);
* rules: ``if … then … [with w]``, ``and``/``or`` (``and`` binds tighter), parentheses,
  hedges ``not very somewhat seldom extremely any`` (in conclusions too, except ``any``);
  ``activation``: ``General``, ``First``/``Last`` [rules threshold], ``Highest``/``Lowest``
  [rules], ``Proportional``, ``Threshold`` [comparison threshold] (a
  :class:`~fuzzyarm.fuzzy.model.RuleActivation`).

A repeated term name keeps its last definition (the one fuzzylite's rules use; a
``FileWarning`` says so).
``enabled: false``, ``description`` text and rule-block names are not kept (descriptions are
dropped, disabled parts refused). Writing a ``wa`` output with fuzzy terms is refused (FLL's
weighted average uses no centroids); singleton outputs are written as ``Constant`` terms, and
trapezoid-integrated centroids as ``Centroid`` (which fuzzylite integrates by midpoints).
"""

from __future__ import annotations

import math
import re

from fuzzyarm.fuzzy.catalogue import build, parameters, spelling, spellings
from fuzzyarm.fuzzy.catalogue import number_text as _num
from fuzzyarm.fuzzy.conditions import MAX_DEPTH, And, Is, Not, Or
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import (
    Constant,
    LeftShoulder,
    Linear,
    RightShoulder,
    Singleton,
)
from fuzzyarm.fuzzy.model import (
    InputVariable,
    OutputVariable,
    Rule,
    RuleActivation,
    RuleBlock,
    Term,
    named,
    refuse_fis_only,
)
from fuzzyarm.fuzzy.norms import HEDGES
from fuzzyarm.infra.errors import DefinitionError, FileWarning, ParseError, warn

__all__ = ["dumps_fll", "loads_fll"]

TNORM_NAMES = {
    "Minimum": "min",
    "AlgebraicProduct": "prod",
    "BoundedDifference": "bdif",
    "DrasticProduct": "drastic_prod",
    "EinsteinProduct": "einstein_prod",
    "HamacherProduct": "hamacher_prod",
    "NilpotentMinimum": "nilpotent_min",
}
SNORM_NAMES = {
    "Maximum": "max",
    "AlgebraicSum": "probor",
    "BoundedSum": "bsum",
    "DrasticSum": "drastic_sum",
    "EinsteinSum": "einstein_sum",
    "HamacherSum": "hamacher_sum",
    "NilpotentMaximum": "nilpotent_max",
    "NormalizedSum": "normalized_sum",
    "UnboundedSum": "sum",
}
_INTEGRAL = {
    "Centroid": "cog",
    "Bisector": "bisector",
    "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som",
    "LargestOfMaximum": "lom",
}
DEFAULT_RESOLUTION = 1000  # fuzzylite's integral defuzzifiers

_TERMS = spellings("fll")  # FLL term names (see the term catalogue)
_WORD = re.compile(r"\S+")


class _Line:
    """One non-empty line: 1-based number, indentation, key, value and the value's column."""

    def __init__(self, number: int, key: str, value: str, key_col: int, value_col: int):
        self.number, self.key, self.value = number, key, value
        self.key_col, self.value_col = key_col, value_col


class _Reader:
    def __init__(self, text: str, file: str):
        self.file = file
        self.lines: list[_Line] = []
        for number, raw in enumerate(text.splitlines(), start=1):
            body = raw.split("#", 1)[0].rstrip()
            if not body.strip():
                continue
            key_col = len(body) - len(body.lstrip()) + 1
            key, sep, value = body.strip().partition(":")
            if not sep:
                raise self.error(f"expected 'key: value', got {body.strip()!r}", number, key_col)
            value_col = key_col + len(key) + 1 + (len(value) - len(value.lstrip()))
            self.lines.append(_Line(number, key.strip(), value.strip(), key_col, value_col))

    def error(self, message: str, line: int, column: int = 1) -> ParseError:
        return ParseError(message, self.file, line, column)

    def at(self, line: _Line, message: str, column: int | None = None) -> ParseError:
        return self.error(message, line.number, line.value_col if column is None else column)

    def numbers(self, line: _Line, text: str, offset: int, what: str) -> list[float]:
        out = []
        for m in _WORD.finditer(text):
            try:
                out.append(float(m.group()))
            except ValueError:
                raise self.at(
                    line, f"{what}: expected a number, got {m.group()!r}", offset + m.start()
                ) from None
        return out

    # -- sections -------------------------------------------------------------------------
    def read(self) -> Controller:
        if not self.lines or self.lines[0].key != "Engine":
            where = self.lines[0] if self.lines else None
            raise self.error("expected 'Engine: name' first", where.number if where else 1, 1)
        name = self.lines[0].value or "fll"
        if re.search(r"\s", name):
            raise self.at(self.lines[0], f"engine name must be one word, got {name!r}")
        sections: list[tuple[_Line, list[_Line]]] = []
        for line in self.lines[1:]:
            if line.key in ("InputVariable", "OutputVariable", "RuleBlock"):
                sections.append((line, []))
            elif line.key == "description" and not sections:
                continue
            elif not sections:
                raise self.error(f"unexpected {line.key!r} in the engine", line.number, 1)
            else:
                sections[-1][1].append(line)
        self.vars: dict[str, dict] = {}
        inputs, outputs, blocks = [], [], []
        for head, body in sections:
            if head.key == "RuleBlock":
                blocks.append((head, body))
            else:
                (inputs if head.key == "InputVariable" else outputs).append(
                    self.variable(head, body)
                )
        lock = {v["lock_range"] for v in inputs}
        if len(lock) > 1:
            head = inputs[[v["lock_range"] for v in inputs].index(True)]["head"]
            raise self.at(head, "inputs must all lock their range or none (fuzzyarm clamps all)")
        out_of_range = "clamp" if lock == {True} else "extend"
        rule_blocks = [self.block(i, head, body) for i, (head, body) in enumerate(blocks, 1)]
        built_outputs = [self.output(v, rule_blocks) for v in outputs]
        built_inputs = [self.input(v) for v in inputs]
        blocks_final = []
        for spec in rule_blocks:
            accumulation = self.block_accumulation(spec)
            try:
                blocks_final.append(
                    RuleBlock(
                        spec["name"],
                        tuple(r for r, _ in spec["rules"]),
                        and_op=spec["and_op"],
                        or_op=spec["or_op"],
                        activation=spec["activation"],
                        accumulation=accumulation,
                        rule_activation=spec["rule_activation"],
                    )
                )
            except DefinitionError as exc:
                raise self.at(spec["head"], str(exc), 1) from None
        try:
            ctl = Controller(
                name, tuple(built_inputs), tuple(built_outputs), tuple(blocks_final), out_of_range
            )
            ctl.plan()  # what only evaluation would find (overflowing sums, cycles) is found now
            return ctl
        except DefinitionError as exc:
            raise self.error(str(exc), self.lines[0].number, 1) from None

    def variable(self, head: _Line, body: list[_Line]) -> dict:
        name = head.value
        if not name or re.search(r"\s", name):
            raise self.at(head, f"variable name must be one word, got {name!r}")
        if name in self.vars:
            raise self.at(head, f"duplicate variable {name!r}")
        spec = {
            "head": head,
            "name": name,
            "output": head.key == "OutputVariable",
            "range": None,
            "terms": [],
            "lock_range": False,
            "lock_previous": False,
            "default": math.nan,
            "aggregation": None,
            "defuzzifier": None,
        }
        self.vars[name] = spec
        for line in body:
            key = line.key
            if self.common(line, "variables"):
                continue
            if key == "range":
                v = self.numbers(line, line.value, line.value_col, "range")
                if len(v) != 2:
                    raise self.at(line, f"range needs two numbers, got {len(v)}")
                spec["range"] = (line, tuple(v))
            elif key == "lock-range":
                spec["lock_range"] = self.boolean(line)
            elif key == "term":
                spec["terms"].append(line)
            elif spec["output"] and key == "lock-previous":
                spec["lock_previous"] = self.boolean(line)
            elif spec["output"] and key == "default":
                try:
                    spec["default"] = float(line.value)
                except ValueError:
                    raise self.at(line, f"default must be a number, got {line.value!r}") from None
            elif spec["output"] and key == "aggregation":
                spec["aggregation"] = (line, self.norm(line, SNORM_NAMES, "aggregation"))
            elif spec["output"] and key == "defuzzifier":
                spec["defuzzifier"] = line
            else:
                raise self.error(f"unknown variable property {key!r}", line.number, line.key_col)
        if spec["range"] is None:
            raise self.at(head, f"variable {name!r} has no range")
        return spec

    def common(self, line: _Line, what: str) -> bool:
        """True if ``line`` sets a property every section has: ``description`` (dropped) or
        ``enabled`` (``ParseError`` unless true: disabled ``what`` are not supported)."""
        if line.key == "enabled" and self.boolean(line) is not True:
            raise self.at(line, f"disabled {what} are not supported")
        return line.key in ("description", "enabled")

    def boolean(self, line: _Line) -> bool:
        if line.value not in ("true", "false"):
            raise self.at(line, f"expected true or false, got {line.value!r}")
        return line.value == "true"

    def norm(self, line: _Line, table: dict[str, str], what: str) -> str | None:
        if line.value in ("none", ""):
            return None
        if line.value not in table:
            raise self.at(line, f"unknown {what} {line.value!r} (valid: {', '.join(table)})")
        return table[line.value]

    def terms(self, spec: dict, n_inputs: int) -> list[Term]:
        terms = []
        for line in spec["terms"]:
            words = list(_WORD.finditer(line.value))
            if len(words) < 2:
                raise self.at(line, "a term needs a name and a type")
            tname, kind = words[0].group(), words[1].group()
            rest = line.value[words[1].end() :]
            offset = line.value_col + words[1].end()
            # fuzzylite resolves a repeated name to its last term: earlier ones are unused
            if any(t.name == tname for t in terms):
                warn(
                    f"{self.file}:{line.number}:{line.value_col}: term {tname!r} of "
                    f"{spec['name']!r} is defined again; the last definition is kept",
                    FileWarning,
                )
                terms = [t for t in terms if t.name != tname]
            with named(spec["name"], tname):
                try:
                    mf = self.term(line, kind, rest, offset, n_inputs)
                    terms.append(Term(tname, mf))
                except DefinitionError as exc:
                    raise self.at(line, str(exc), line.value_col + words[1].start()) from None
        return terms

    def term(self, line: _Line, kind: str, rest: str, offset: int, n_inputs: int):
        if kind == "Function":
            return Function(rest.strip())
        values = self.numbers(line, rest, offset, f"term type {kind}")
        shape = _TERMS.get(kind)
        if shape is None:
            raise DefinitionError(
                f"unknown term type {kind!r} (valid: Function, {', '.join(_TERMS)})"
            )
        count = shape.arity
        if count is None:  # Discrete x y … [height], Linear c… k
            if kind == "Discrete" and len(values) % 2:
                self.height(line, values.pop())
            if kind == "Linear" and len(values) != n_inputs + 1:
                raise DefinitionError(
                    f"Linear needs {n_inputs + 1} numbers (one per input and a constant), "
                    f"got {len(values)}"
                )
            return build(shape, values)
        if len(values) == count + 1 and kind != "Constant":
            self.height(line, values.pop())
        if len(values) != count:
            raise DefinitionError(f"{kind} needs {count} numbers, got {len(values)}")
        if kind == "Rectangle":  # fuzzylite takes the two ends in either order
            values = [min(values), max(values)]
        return build(shape, values)

    def height(self, line: _Line, height: float) -> None:
        if height != 1.0:
            raise self.at(line, f"term heights other than 1 are not supported, got {height:g}")

    def input(self, spec: dict) -> InputVariable:
        line, rng = spec["range"]
        terms = self.terms(spec, 0)
        try:
            return InputVariable(spec["name"], rng, tuple(terms))
        except DefinitionError as exc:
            raise self.at(line if "range" in str(exc) else spec["head"], str(exc)) from None

    def output(self, spec: dict, blocks: list[dict]) -> OutputVariable:
        n_inputs = sum(1 for v in self.vars.values() if not v["output"])
        terms = self.terms(spec, n_inputs)
        line = spec["defuzzifier"]
        if line is None:
            raise self.at(spec["head"], f"output {spec['name']!r} has no defuzzifier")
        words = line.value.split()
        kind, params = (words[0], words[1:]) if words else ("", [])
        extra = {}
        if kind in _INTEGRAL:
            defuzzifier = _INTEGRAL[kind]
            extra["integration"] = "midpoint"
            extra["resolution"] = DEFAULT_RESOLUTION
            if params:
                try:
                    extra["resolution"] = int(params[0])
                except ValueError:
                    raise self.at(
                        line, f"resolution must be an integer, got {params[0]!r}"
                    ) from None
        elif kind in ("WeightedAverage", "WeightedSum"):
            mode = params[0] if params else "Automatic"
            if mode not in ("Automatic", "TakagiSugeno", "Tsukamoto"):
                raise self.at(line, f"unknown weighted defuzzifier type {mode!r}")
            tsk = all(isinstance(t.mf, Constant | Linear | Function) for t in terms)
            if mode == "Automatic":
                mode = "TakagiSugeno" if tsk else "Tsukamoto"
            if kind == "WeightedSum":
                if mode != "TakagiSugeno":
                    raise self.at(line, "WeightedSum is supported for Takagi-Sugeno terms only")
                defuzzifier = "ws"
            else:
                defuzzifier = "tsk" if mode == "TakagiSugeno" else "tsukamoto"
        else:
            valid = ", ".join([*_INTEGRAL, "WeightedAverage", "WeightedSum"])
            raise self.at(line, f"unknown defuzzifier {kind!r} (valid: {valid})")
        rline, rng = spec["range"]
        try:
            return OutputVariable(
                spec["name"],
                rng,
                tuple(terms),
                defuzzifier=defuzzifier,
                default=spec["default"],
                lock_previous=spec["lock_previous"],
                lock_range=spec["lock_range"],
                **extra,
            )
        except DefinitionError as exc:
            raise self.at(rline if "range" in str(exc) else spec["head"], str(exc)) from None

    def block(self, index: int, head: _Line, body: list[_Line]) -> dict:
        spec = {
            "head": head,
            "name": head.value if head.value and not re.search(r"\s", head.value) else f"rb{index}",
            "and_op": "min",
            "or_op": "max",
            "activation": "min",
            "rule_activation": RuleActivation(),
            "rules": [],
        }
        for line in body:
            key = line.key
            if self.common(line, "rule blocks"):
                continue
            if key == "conjunction":
                spec["and_op"] = self.norm(line, TNORM_NAMES, "conjunction") or "min"
            elif key == "disjunction":
                spec["or_op"] = self.norm(line, SNORM_NAMES, "disjunction") or "max"
            elif key == "implication":
                spec["activation"] = self.norm(line, TNORM_NAMES, "implication") or "min"
            elif key == "activation":
                spec["rule_activation"] = self.rule_activation(line)
            elif key == "rule":
                spec["rules"].append((self.rule(line), line))
            else:
                raise self.error(f"unknown rule block property {key!r}", line.number, line.key_col)
        return spec

    def rule_activation(self, line: _Line) -> RuleActivation:
        """``General``, ``First|Last [rules threshold]``, ``Highest|Lowest [rules]``,
        ``Proportional`` or ``Threshold [comparison threshold]`` (fuzzylite's defaults when
        the parameters are left out)."""
        words = line.value.split()
        if not words or words == ["none"]:
            return RuleActivation()
        kind, params = words[0], words[1:]
        arity = {"General": 0, "Proportional": 0, "First": 2, "Last": 2, "Highest": 1}
        arity |= {"Lowest": 1, "Threshold": 2}
        if kind not in arity:
            raise self.at(line, f"unknown rule activation {kind!r} (valid: {', '.join(arity)})")
        if params and len(params) != arity[kind]:
            raise self.at(
                line,
                f"activation {kind} takes {arity[kind] or 'no'} parameters, got {len(params)}",
            )
        fields: dict = {}
        try:
            if kind in ("First", "Last", "Highest", "Lowest") and params:
                fields["rules"] = int(params[0])
            if kind in ("First", "Last") and params:
                fields["threshold"] = float(params[1])
            if kind == "Threshold" and params:
                fields["comparison"], fields["threshold"] = params[0], float(params[1])
        except ValueError:
            raise self.at(line, f"activation {kind}: bad parameters {' '.join(params)!r}") from None
        try:
            return RuleActivation(kind.lower(), **fields)
        except DefinitionError as exc:
            raise self.at(line, str(exc)) from None

    def block_accumulation(self, spec: dict) -> str:
        found: dict[str, str] = {}
        for rule, line in spec["rules"]:
            for vname, _ in rule.consequents:
                var = self.vars.get(vname)
                if var is None or not var["output"]:
                    raise self.at(line, f"unknown output variable {vname!r}")
                agg = var["aggregation"][1] if var["aggregation"] else None
                found.setdefault(agg or "sum", vname)
        if len(found) > 1:
            names = ", ".join(found.values())
            raise self.at(
                spec["head"],
                f"outputs {names} aggregate differently but share this rule block "
                "(fuzzyarm keeps one accumulation per block)",
                1,
            )
        return next(iter(found), "max")

    # -- rules ----------------------------------------------------------------------------
    def rule(self, line: _Line) -> Rule:
        return _RuleParser(self, line).rule()


def _term_names(spec: dict) -> list[str]:
    """The term names of a variable as written (a ``term:`` line without one is reported when
    the terms are built)."""
    return [words[0] for ln in spec["terms"] if (words := ln.value.split())]


class _RuleParser:
    """``if A is [hedge…] t (and|or …) then B is t [and …] [with w]``."""

    def __init__(self, reader: _Reader, line: _Line):
        self.reader, self.line = reader, line
        self.toks = [
            (m.group(), line.value_col + m.start())
            for m in re.finditer(r"\(|\)|[^\s()]+", line.value)
        ]
        self.i = 0
        self.depth = 0  # open parentheses (parsing recurses: at most MAX_DEPTH)

    def fail(self, message: str) -> ParseError:
        col = (
            self.toks[self.i][1]
            if self.i < len(self.toks)
            else self.line.value_col + len(self.line.value)
        )
        return self.reader.at(self.line, message, col)

    def peek(self) -> str | None:
        return self.toks[self.i][0] if self.i < len(self.toks) else None

    def take(self, word: str) -> bool:
        if self.peek() == word:
            self.i += 1
            return True
        return False

    def expect(self, word: str) -> None:
        if not self.take(word):
            got = self.peek()
            raise self.fail(f"expected {word!r}, got {got!r}" if got else f"expected {word!r}")

    def word(self, what: str) -> str:
        w = self.peek()
        if w is None or w in ("(", ")", "and", "or", "then", "with", "is", "if"):
            raise self.fail(f"expected {what}, got {w!r}" if w else f"expected {what}")
        self.i += 1
        return w

    def rule(self) -> Rule:
        self.expect("if")
        antecedent = self.disjunction()
        self.expect("then")
        consequents = [self.consequent()]
        while self.take("and"):
            consequents.append(self.consequent())
        hedges = tuple(h for _, _, h in consequents)
        consequents = [(v, t) for v, t, _ in consequents]
        weight = 1.0
        if self.take("with"):
            text = self.word("a weight")
            try:
                weight = float(text)
            except ValueError:
                self.i -= 1
                raise self.fail(f"weight must be a number, got {text!r}") from None
        if self.peek() is not None:
            raise self.fail(f"unexpected {self.peek()!r}")
        try:
            return Rule(antecedent, tuple(consequents), weight, conclusion_hedges=hedges)
        except DefinitionError as exc:
            raise self.reader.at(self.line, str(exc)) from None

    def disjunction(self):
        args = [self.conjunction()]
        while self.take("or"):
            args.append(self.conjunction())
        return args[0] if len(args) == 1 else Or(*args)

    def conjunction(self):
        args = [self.primary()]
        while self.take("and"):
            args.append(self.primary())
        return args[0] if len(args) == 1 else And(*args)

    def primary(self):
        if self.peek() == "(":
            if self.depth >= MAX_DEPTH:
                raise self.fail(f"condition nested deeper than {MAX_DEPTH} parentheses")
            self.i += 1
            self.depth += 1
            node = self.disjunction()
            self.expect(")")
            self.depth -= 1
            return node
        start = self.i
        variable = self.word("a variable")
        spec = self.reader.vars.get(variable)
        if spec is None:
            self.i = start
            raise self.fail(f"unknown variable {variable!r}")
        self.expect("is")
        hedges = []
        while self.peek() in HEDGES:
            hedges.append(self.toks[self.i][0])
            self.i += 1
            if hedges[-1] == "any":
                break
        negated = 0
        while hedges[:1] == ["not"]:
            hedges.pop(0)
            negated += 1
        if hedges and hedges[-1] == "any":
            node = Is(variable, None, tuple(hedges))
        else:
            term = self.word("a term")
            if term not in _term_names(spec):
                self.i -= 1
                raise self.fail(f"variable {variable!r} has no term {term!r}")
            node = Is(variable, term, tuple(hedges))
        for _ in range(negated):
            node = Not(node)
        return node

    def consequent(self) -> tuple[str, str, tuple[str, ...]]:
        variable = self.word("an output variable")
        spec = self.reader.vars.get(variable)
        if spec is None or not spec["output"]:
            self.i -= 1
            raise self.fail(f"unknown output variable {variable!r}")
        self.expect("is")
        hedges = []
        while self.peek() in HEDGES:
            if self.peek() == "any":
                raise self.fail("a conclusion needs a term ('any' is for conditions)")
            hedges.append(self.toks[self.i][0])
            self.i += 1
        term = self.word("a term")
        if term not in _term_names(spec):
            self.i -= 1
            raise self.fail(f"variable {variable!r} has no term {term!r}")
        return variable, term, tuple(hedges)


def loads_fll(text: str, file: str = "<string>") -> Controller:
    """Parse FLL ``text`` (one engine) into a :class:`Controller`.

    Raises ``ParseError`` (with ``file``, line and column) for malformed text and for
    definitions the engine rejects.
    """
    return _Reader(text, file).read()


# ----------------------------------------------------------------------------- writer


def _nums(*values: float) -> str:
    return " ".join(_num(v) for v in values)


def _term_text(mf, where: str, on_input: bool = False) -> str:
    """FLL for term ``mf`` (a singleton on an input is fuzzylite's zero-width Rectangle: its
    ``Constant`` is a degree there, not a point)."""
    if isinstance(mf, Singleton):
        if on_input:
            return f"Rectangle {_nums(mf.value, mf.value)}"
        mf = Constant(mf.value)
    if isinstance(mf, LeftShoulder):  # a step: fuzzylite's Binary towards -inf
        return f"Ramp {_nums(mf.b, mf.a)}" if mf.a < mf.b else f"Binary {_nums(mf.a, -math.inf)}"
    if isinstance(mf, RightShoulder):
        return f"Ramp {_nums(mf.a, mf.b)}" if mf.a < mf.b else f"Binary {_nums(mf.a, math.inf)}"
    if isinstance(mf, Function):
        return f"Function {mf.formula}"
    shape = spelling("fll", mf)
    if shape is None:
        raise DefinitionError(f"{where}: FLL has no term type for {type(mf).__name__}")
    return f"{shape.name} {_nums(*parameters(shape, mf))}"


def _atom_text(atom: Is) -> str:
    words = [*atom.hedges, *([atom.term] if atom.term is not None else [])]
    return f"{atom.variable} is {' '.join(words)}"


def _expr_text(expr, top: bool = True) -> str:
    if isinstance(expr, Is):
        return _atom_text(expr)
    if isinstance(expr, Not):
        inner = expr
        nots = 0
        while isinstance(inner, Not):
            inner, nots = inner.arg, nots + 1
        if isinstance(inner, Is):
            return _atom_text(Is(inner.variable, inner.term, ("not",) * nots + inner.hedges))
        raise DefinitionError(f"FLL cannot negate a compound condition: '{expr}'")
    word = " and " if isinstance(expr, And) else " or "
    text = word.join(_expr_text(a, top=False) for a in expr.args)
    return text if top else f"({text})"


def _defuzzifier_text(var: OutputVariable) -> str:
    kind = var.defuzzifier
    names = {v: k for k, v in _INTEGRAL.items()}
    crisp = all(isinstance(t.mf, Singleton | Constant) for t in var.terms)
    if kind in names and not crisp:
        return f"{names[kind]} {var.resolution}"
    if kind == "tsukamoto":
        return "WeightedAverage Tsukamoto"
    if kind == "ws":
        return "WeightedSum TakagiSugeno"
    if kind == "tsk" or crisp:
        if kind in ("som", "lom", "mom"):
            raise DefinitionError(
                f"output {var.name!r}: FLL has no maximum-based defuzzifier over singletons"
            )
        return "WeightedAverage TakagiSugeno"
    raise DefinitionError(
        f"output {var.name!r}: FLL's weighted average cannot use term centroids "
        "(use 'tsk' with Constant terms or a Centroid)"
    )


def _activation_text(act: RuleActivation) -> str:
    name = act.method.capitalize()
    if act.method in ("first", "last"):
        return f"{name} {act.rules} {_num(act.threshold)}"
    if act.method in ("highest", "lowest"):
        return f"{name} {act.rules}"
    if act.method == "threshold":
        return f"{name} {act.comparison} {_num(act.threshold)}"
    return name


_FLL_NAME = re.compile(r"[^\s()#:]+\Z")  # one word a rule line splits as one token
_FLL_RESERVED = {"if", "then", "is", "and", "or", "with", "any", *HEDGES}


def _check_names(ctl: Controller) -> None:
    for kind, name in ctl.names():
        if not _FLL_NAME.match(name) or name in _FLL_RESERVED:
            raise DefinitionError(
                f"{kind} name {name!r} cannot be written to FLL: names must be one word without "
                "'(', ')', '#' or ':', and not a rule keyword or hedge"
            )


def dumps_fll(ctl: Controller) -> str:
    """FLL text for ``ctl`` (``DefinitionError`` if FLL cannot express it; see the module)."""
    _check_names(ctl)
    for var in ctl.inputs + ctl.outputs:
        refuse_fis_only(var, "FLL")
    snorm = {v: k for k, v in SNORM_NAMES.items()}
    tnorm = {v: k for k, v in TNORM_NAMES.items()}
    aggregation: dict[str, str] = {}
    implication: dict[str, str] = {}
    for block in ctl.blocks:
        for rule in block.rules:
            for vname, _ in rule.consequents:
                aggregation[vname] = block.accumulation
                implication[vname] = block.activation
    if ctl.out_of_range == "raise":
        raise DefinitionError(
            f"controller {ctl.name!r}: FLL cannot refuse out-of-range inputs (out_of_range "
            "'raise'); use 'clamp' or 'extend'"
        )
    lines = [f"Engine: {ctl.name}"]
    for var in ctl.inputs:
        lines += [
            f"InputVariable: {var.name}",
            "  enabled: true",
            f"  range: {_nums(*var.range)}",
            f"  lock-range: {'true' if ctl.out_of_range == 'clamp' else 'false'}",
        ]
        lines += [
            f"  term: {t.name} {_term_text(t.mf, f'{var.name}.{t.name}', on_input=True)}"
            for t in var.terms
        ]
    for var in ctl.outputs:
        acc = aggregation.get(var.name)
        if acc == "nsum":
            raise DefinitionError(
                f"output {var.name!r}: FLL has no FCL NSUM accumulation (use normalized_sum)"
            )
        weighted = var.defuzzifier in ("tsk", "ws", "tsukamoto", "wa")
        agg_text = snorm[acc] if acc else ("none" if weighted else "Maximum")
        if weighted and acc == "sum":
            agg_text = "none"
        lines += [
            f"OutputVariable: {var.name}",
            "  enabled: true",
            f"  range: {_nums(*var.range)}",
            f"  lock-range: {'true' if var.lock_range else 'false'}",
            f"  aggregation: {agg_text}",
            f"  defuzzifier: {_defuzzifier_text(var)}",
            f"  default: {_num(var.default)}",
            f"  lock-previous: {'true' if var.lock_previous else 'false'}",
        ]
        lines += [f"  term: {t.name} {_term_text(t.mf, f'{var.name}.{t.name}')}" for t in var.terms]
    for block in ctl.blocks:
        lines += [
            f"RuleBlock: {block.name}",
            "  enabled: true",
            f"  conjunction: {tnorm[block.and_op]}",
            f"  disjunction: {snorm[block.or_op]}",
            f"  implication: {tnorm[block.activation]}",
            f"  activation: {_activation_text(block.rule_activation)}",
        ]
        for rule in block.rules:
            text = rule.text(_expr_text(rule.antecedent), " and ", lower=True, number=_num)
            lines.append(f"  rule: {text}")
    return "\n".join(lines) + "\n"
