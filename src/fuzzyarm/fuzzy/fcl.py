"""Read and write IEC 61131-7 Fuzzy Control Language (FCL).

``loads_fcl(text, file=...)`` parses one ``FUNCTION_BLOCK`` into a :class:`Controller`;
``dumps_fcl(ctl)`` (:mod:`fuzzyarm.fuzzy.fcl_write`) writes FCL that reads back equal.

Reading accepts the standard syntax plus the dialects written by jFuzzyLogic and fuzzylite:
keywords in any case; comments ``(* … *)``, ``/* … */`` and ``// …``; ``RANGE := (lo .. hi);``
in ``VAR_INPUT``/``VAR_OUTPUT`` (after the declaration), ``FUZZIFY`` or ``DEFUZZIFY``; terms as
point lists ``(x, y) (x, y) …`` (end values held beyond the first/last point), singletons
``TERM a := 0.5;`` and named shapes (``TRIAN``/``Triangle``, ``TRAPE``/``Trapezoid``,
``Ramp``, ``Rectangle``, ``GAUSS``/``Gaussian``, ``GBELL``/``Bell``, ``SIGM``/``Sigmoid``,
``Discrete``, ``Constant``, ``Linear``, and fuzzylite's ``SShape``, ``ZShape``, ``PiShape``,
``GaussianProduct``, ``SigmoidDifference``, ``SigmoidProduct``, ``Cosine``, ``Spike``,
``Concave``, ``Arc``, ``SemiEllipse``, ``Binary`` with fuzzylite's parameter orders, and
``Function <formula>``); ``ACCU`` in the rule block or in ``DEFUZZIFY``; ``DEFAULT := NC`` or
``DEFAULT := x | NC`` (hold the previous output: ``lock_previous``, with default NaN or x); a
variable without terms (its ``RANGE`` needed); a point ``RANGE`` (lo = hi) for a
Takagi–Sugeno output. In rule conditions ``NOT`` binds tightest, then ``AND``, then ``OR``.

fuzzylite's dialect, where it is unambiguous: its norm names (``AND``/``ACT``: ``BDIF DPROD
EPROD HPROD NMIN``; ``OR``/``ACCU``: ``DSUM ESUM HSUM NMAX``, and ``SUM``; ``NSUM`` keeps the
standard's meaning, the normalised sum), ``METHOD : COGSS`` (weighted sum), conditions that
read another rule's output (chained controllers, evaluated in dependency order), hedges after
``IS`` (``very somewhat seldom extremely not any``, in conditions and conclusions, with
fuzzylite's meaning), and a term defined twice (the last definition kept, with a
``FileWarning``). A block without ``ACCU`` sums over its rules for Takagi–Sugeno outputs
(``Constant``/``Linear``/``Function`` terms). In a file fuzzylite exported — its rules end
without ``;`` — a block without ``ACCU`` also sums for singleton outputs (fuzzylite's
aggregation "none") and ``COGS`` over monotonic terms (ramps, sigmoids, S/Z shapes, concave)
is fuzzylite's Tsukamoto; elsewhere they keep the standard's MAX and weighted average.

Writing uses the standard constructs, one statement per line: point lists for piecewise-linear
terms, numbers for singletons, ``ACCU`` in the rule block, rule keywords in lower case (FCL
keywords are case-insensitive; fuzzylite needs lower case) and parentheses around every nested
AND/OR (jFuzzyLogic gives AND and OR equal precedence). Gaussian, bell and sigmoid terms are
written as jFuzzyLogic's ``GAUSS``/``GBELL``/``SIGM``, TSK consequents as fuzzylite's
``Constant``/``Linear``/``Function``, the other smooth terms by fuzzylite's names (``Binary``
with a finite direction point); hedges, chained rules and fuzzylite's norms in its dialect.
Refused (FLL holds them): rule activation methods, the operators and defuzzifiers FCL has no
keyword for (Tsukamoto: the standard's COGS would read back as a weighted average) and
``lock_range`` outputs; ``lock_previous`` is written as ``DEFAULT := NC`` (``x | NC`` with a
default x). FCL has no place for an output's integration ``resolution`` or the controller's
``out_of_range`` policy: the reader uses the defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fuzzyarm.fuzzy.catalogue import build, mf_from_points, spellings
from fuzzyarm.fuzzy.conditions import And, Is, Not, Or
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fcl_syntax import (
    ACCU,
    ACT,
    AND,
    DE_MORGAN,
    HEDGE_WORDS,
    METHOD_ALIASES,
    METHODS,
    NESTING,
    OR,
    Token,
    tokenize,
)
from fuzzyarm.fuzzy.fcl_write import dumps_fcl
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import (
    Bell,
    Constant,
    Gaussian,
    LeftShoulder,
    Linear,
    MembershipFunction,
    Ramp,
    RightShoulder,
    Sigmoid,
    Singleton,
)
from fuzzyarm.fuzzy.model import InputVariable, OutputVariable, Rule, RuleBlock, Term, named
from fuzzyarm.infra.errors import DefinitionError, FileWarning, ParseError, warn

__all__ = ["dumps_fcl", "loads_fcl"]

# ----------------------------------------------------------------------------- shapes


def _ramp(start: float, end: float) -> MembershipFunction:
    """FCL's ``RAMP start end``: a shoulder rising (start ≤ end) or falling from start to end."""
    return RightShoulder(start, end) if start <= end else LeftShoulder(end, start)


# the names FCL reads (upper case; jFuzzyLogic's and fuzzylite's, see the term catalogue)
_SHAPES = spellings("fcl", str.upper)


# ----------------------------------------------------------------------------- parser


@dataclass
class _Var:
    name: Token
    output: bool
    range: tuple[float, float] | None = None
    terms: list | None = None  # [(Token, mf)]
    block: Token | None = None  # the FUZZIFY/DEFUZZIFY name token
    method: str | None = None
    default: float = 0.0
    lock_previous: bool = False  # DEFAULT := NC
    accumulation: str | None = None
    extent: list | None = None  # x values of point lists as written (before simplification)


class _Parser:
    def __init__(self, text: str, file: str):
        self.file, self.text = file, text
        self.tokens = tokenize(text, file)
        self.line_starts = [0] + [i + 1 for i, ch in enumerate(text) if ch == "\n"]
        #: the file is fuzzylite's export (its rules end without ';'): then an absent ACCU is
        #: fuzzylite's "none" and COGS over monotonic terms is Tsukamoto
        self.fuzzylite = False
        self.pos = 0
        self.vars: dict[str, _Var] = {}
        self.blocks: list[tuple[Token, dict[str, str], list]] = []

    # -- token helpers
    def peek(self, ahead: int = 0) -> Token:
        return self.tokens[min(self.pos + ahead, len(self.tokens) - 1)]

    def next(self) -> Token:
        tok = self.peek()
        self.pos += 1
        return tok

    def error(self, message: str, tok: Token | None = None) -> ParseError:
        tok = tok or self.peek()
        return ParseError(message, self.file, tok.line, tok.column)

    def expected(self, what: str, tok: Token | None = None) -> ParseError:
        tok = tok or self.peek()
        return self.error(f"expected {what}, got {tok.describe()}", tok)

    def at(self, *keywords: str) -> bool:
        tok = self.peek()
        return tok.kind == "name" and tok.text.upper() in keywords

    def keyword(self, keyword: str, context: str) -> Token:
        if not self.at(keyword):
            raise self.expected(f"{keyword!r} {context}")
        return self.next()

    def sym(self, symbol: str, context: str) -> Token:
        tok = self.peek()
        if tok.kind != "sym" or tok.text != symbol:
            raise self.expected(f"{symbol!r} {context}")
        return self.next()

    def name(self, what: str) -> Token:
        if self.peek().kind != "name":
            raise self.expected(what)
        return self.next()

    def at_number(self) -> bool:
        """True if the next token is a number (``nan``/``inf`` included, rejected later)."""
        tok = self.peek()
        return tok.kind == "number" or (tok.kind == "name" and tok.text.lower() in ("nan", "inf"))

    def number(self, what: str) -> float:
        if self.at_number():
            return float(self.next().text)
        raise self.expected(what)

    def choice(self, table: dict[str, str], what: str) -> str:
        tok = self.name(what)
        try:
            return table[tok.text.upper()]
        except KeyError:
            raise self.error(
                f"unsupported {what} {tok.text!r} (supported: {', '.join(table)})", tok
            ) from None

    # -- grammar
    def parse(self) -> Controller:
        self.keyword("FUNCTION_BLOCK", "at the start of an FCL file")
        name_tok = self.next() if self.peek().kind == "name" and not self._at_section() else None
        while not self.at("END_FUNCTION_BLOCK"):
            if self.at("VAR_INPUT", "VAR_OUTPUT"):
                self.var_block()
            elif self.at("FUZZIFY", "DEFUZZIFY"):
                self.term_block()
            elif self.at("RULEBLOCK"):
                self.rule_block()
            else:
                raise self.expected(
                    "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK"
                )
        self.next()
        if self.peek().kind != "eof":
            raise self.expected("end of file after END_FUNCTION_BLOCK (one block per file)")
        return self.build(name_tok.text if name_tok else "fcl")

    def _at_section(self) -> bool:
        return self.at("VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK")

    def range_spec(self) -> tuple[float, float]:
        """``RANGE := (lo .. hi)`` or ``RANGE (lo .. hi)``, the keyword already consumed."""
        if self.peek().text == ":=":
            self.next()
        self.sym("(", "to open RANGE")
        lo = self.number("the lower RANGE limit")
        self.sym("..", "between the RANGE limits")
        hi = self.number("the upper RANGE limit")
        self.sym(")", "to close RANGE")
        return lo, hi

    def var_block(self) -> None:
        output = self.next().text.upper() == "VAR_OUTPUT"
        last: _Var | None = None
        while not self.at("END_VAR"):
            if self.at("RANGE") and last is not None:  # jFuzzyLogic: after the declaration
                tok = self.next()
                last.range = self._checked_range(self.range_spec(), tok, last.output)
                self.sym(";", "after RANGE")
                continue
            tok = self.name("a variable name or END_VAR")
            if tok.text in self.vars:
                raise self.error(f"variable {tok.text!r} is declared twice", tok)
            self.sym(":", f"after variable name {tok.text!r}")
            kind = self.name("a type (REAL)")
            if kind.text.upper() != "REAL":
                raise self.error(f"unsupported type {kind.text!r} (only REAL)", kind)
            last = self.vars[tok.text] = _Var(tok, output)
            if self.at("RANGE"):
                rtok = self.next()
                last.range = self._checked_range(self.range_spec(), rtok, output)
            self.sym(";", f"after the declaration of {tok.text!r}")
        self.next()

    def _checked_range(
        self, rng: tuple[float, float], tok: Token, output: bool
    ) -> tuple[float, float]:
        """Finite limits, lo < hi (lo = hi allowed for an output: a TSK one may be a point)."""
        lo, hi = rng
        if not (math.isfinite(lo) and math.isfinite(hi) and (lo < hi or (output and lo == hi))):
            need = "lo ≤ hi" if output else "lo < hi"
            raise self.error(f"RANGE needs finite limits with {need}, got ({lo} .. {hi})", tok)
        return rng

    def term_block(self) -> None:
        head = self.next()
        output = head.text.upper() == "DEFUZZIFY"
        end = "END_DEFUZZIFY" if output else "END_FUZZIFY"
        tok = self.name(f"a variable name after {head.text.upper()}")
        var = self.vars.get(tok.text)
        if var is None or var.output != output:
            section = "VAR_OUTPUT" if output else "VAR_INPUT"
            raise self.error(f"variable {tok.text!r} is not declared in {section}", tok)
        if var.block is not None:
            raise self.error(f"variable {tok.text!r} has a second {head.text.upper()} block", tok)
        var.block, var.terms = tok, []
        while not self.at(end):
            item = self.peek()
            if self.at("TERM"):
                self.next()
                var.terms.append(self.term(var))
            elif self.at("RANGE"):
                self.next()
                var.range = self._checked_range(self.range_spec(), item, output)
                self.sym(";", "after RANGE")
            elif output and self.at("METHOD"):
                self.next()
                self.sym(":", "after METHOD")
                var.method = self.choice({**METHODS, **METHOD_ALIASES}, "defuzzification METHOD")
                self.sym(";", "after METHOD")
            elif output and self.at("DEFAULT"):
                self.next()
                self.sym(":=", "after DEFAULT")
                if self.at("NC"):  # no change: hold the previous output, NaN before any
                    self.next()
                    var.default, var.lock_previous = math.nan, True
                else:
                    var.default = self.number("a number or NC after DEFAULT :=")
                    if self.peek().text == "|":
                        self.next()
                        if not self.at("NC"):
                            raise self.error("expected NC after 'DEFAULT := x |'")
                        self.next()
                        var.lock_previous = True
                self.sym(";", "after DEFAULT")
            elif output and self.at("ACCU"):  # fuzzylite writes ACCU here
                self.next()
                self.sym(":", "after ACCU")
                var.accumulation = self.choice(ACCU, "accumulation (ACCU)")
                self.sym(";", "after ACCU")
            else:
                allowed = "TERM, RANGE, METHOD, DEFAULT, ACCU" if output else "TERM, RANGE"
                raise self.expected(f"{allowed} or {end}")
        self.next()

    def term(self, var: _Var) -> tuple[Token, MembershipFunction]:
        tok = self.name("a term name after TERM")
        if any(t.text == tok.text for t, _ in var.terms):  # fuzzylite's rules use the last one
            warn(
                f"{self.file}:{tok.line}:{tok.column}: term {tok.text!r} of {var.name.text!r} "
                "is defined again; the last definition is kept",
                FileWarning,
            )
            var.terms[:] = [(t, mf) for t, mf in var.terms if t.text != tok.text]
        self.sym(":=", "after TERM name")
        start = self.peek()
        try:
            with named(var.name.text, tok.text):
                if start.kind == "name" and start.text.upper() == "FUNCTION":
                    mf = Function(self.formula())
                elif start.text == "(":
                    points = []
                    while self.peek().text == "(":
                        self.next()
                        x = self.number("a point's x value")
                        self.sym(",", "between a point's x and y")
                        y = self.number("a point's y value (degree)")
                        self.sym(")", "to close a point")
                        points.append((x, y))
                    var.extent = (var.extent or []) + [p[0] for p in points]
                    mf = mf_from_points(points)
                elif start.kind == "number":
                    mf = Singleton(self.number("a singleton value"))
                elif start.kind == "name" and start.text.upper() in (*_SHAPES, "RAMP"):
                    self.next()
                    shape = _SHAPES.get(start.text.upper())
                    arity = 2 if shape is None else shape.arity
                    values = []
                    while self.at_number():
                        values.append(self.number("a number"))
                    if arity is not None and len(values) != arity:
                        raise self.error(
                            f"{start.text} takes {arity} numbers, got {len(values)}", start
                        )
                    mf = _ramp(*values) if shape is None else build(shape, values, mf_from_points)
                elif start.kind == "name":
                    raise self.error(
                        f"unknown membership function {start.text!r} (supported: point list, "
                        f"number, {', '.join(sorted([*_SHAPES, 'RAMP', 'FUNCTION']))})",
                        start,
                    )
                else:
                    raise self.expected("a point list, a number or a shape name after ':='")
        except DefinitionError as exc:
            raise self.error(str(exc), start) from None
        self.sym(";", f"after the definition of term {tok.text!r}")
        return tok, mf

    def formula(self) -> str:
        """fuzzylite's ``Function <formula>``: the text up to the ``;`` (keyword consumed)."""
        self.next()
        start = self.peek()
        while self.peek().kind != "eof" and self.peek().text != ";":
            self.next()
        end = self.peek()
        if end.kind == "eof" or end is start:
            raise self.expected("a formula and ';' after Function", end)
        return self.text[self._offset(start) : self._offset(end)].strip()

    def _offset(self, tok: Token) -> int:
        return self.line_starts[tok.line - 1] + tok.column - 1

    def rule_block(self) -> None:
        self.next()
        name = self.next() if self.peek().kind == "name" and not self._at_rb_item() else None
        ops: dict[str, str] = {}
        rules: list = []
        while not self.at("END_RULEBLOCK"):
            tok = self.peek()
            key = tok.text.upper() if tok.kind == "name" else ""
            if key in ("AND", "OR", "ACT", "ACCU") and self.peek(1).text == ":":
                self.next()
                self.next()
                table = {"AND": AND, "OR": OR, "ACT": ACT, "ACCU": ACCU}[key]
                label = {"ACT": "activation (ACT)", "ACCU": "accumulation (ACCU)"}.get(key, key)
                if key in ("AND", "OR") and self.at("NONE"):  # fuzzylite: operator unused
                    self.next()
                else:
                    ops[key] = self.choice(table, label)
                self.sym(";", f"after {key}")
            elif key == "RULE":
                self.next()
                rules.append(self.rule())
            else:
                raise self.expected("AND, OR, ACT, ACCU, RULE or END_RULEBLOCK")
        self.next()
        self.blocks.append((name, ops, rules))

    def _at_rb_item(self) -> bool:
        return self.at("AND", "OR", "ACT", "ACCU", "RULE", "END_RULEBLOCK")

    def rule(self):
        label = self.peek()
        if label.kind not in ("name", "number"):
            raise self.expected("a rule number after RULE")
        self.next()
        self.sym(":", f"after RULE {label.text}")
        self.keyword("IF", f"to start rule {label.text}")
        antecedent = self.condition()
        self.keyword("THEN", f"after the condition of rule {label.text}")
        consequents = [self.conclusion()]
        while self.peek().text == "," or self.at("AND"):
            self.next()
            consequents.append(self.conclusion())
        weight, wtok = 1.0, None
        if self.at("WITH"):
            wtok = self.next()
            weight = self.number("a weight after WITH")
        # fuzzylite omits the ';' after a rule
        if self.peek().text == ";" or not (self.at("RULE", "END_RULEBLOCK")):
            self.sym(";", f"at the end of rule {label.text}")
        else:
            self.fuzzylite = True
        return label, antecedent, consequents, weight, wtok

    def condition(self, depth: int = 0):
        args = [self.conjunction(depth)]
        while self.at("OR"):
            self.next()
            args.append(self.conjunction(depth))
        return args[0] if len(args) == 1 else ("or", args)

    def conjunction(self, depth: int):
        args = [self.unary(depth)]
        while self.at("AND"):
            self.next()
            args.append(self.unary(depth))
        return args[0] if len(args) == 1 else ("and", args)

    def unary(self, depth: int = 0):
        if self.at("NOT") or self.peek().text == "(":
            if depth >= NESTING:
                raise self.error(f"condition nested deeper than {NESTING} NOTs and parentheses")
            if self.next().text != "(":
                return ("not", self.unary(depth + 1))
            inner = self.condition(depth + 1)
            self.sym(")", "to close '('")
            return inner
        var = self.name("a variable name, NOT or '('")
        self.keyword("IS", f"after {var.text!r}")
        negated = self.at("NOT")
        if negated:
            self.next()
        hedges, term = self.hedged(var)
        atom = ("is", var, term, hedges)
        return ("not", atom) if negated else atom

    def hedged(self, var: Token) -> tuple[tuple[str, ...], Token | None]:
        """fuzzylite's hedges before a term (``very A``, ``any``), then the term (None after
        ``any``). A hedge word is a term name unless a name follows it."""
        hedges = []
        declared = self.vars.get(var.text)
        names = {t.text for t, _ in (declared.terms or ())} if declared else set()
        while self.peek().kind == "name" and self.peek().text.lower() in HEDGE_WORDS:
            word, after = self.peek(), self.peek(1)
            if after.kind == "name" and not self._keyword(after):
                hedges.append(self.next().text.lower())
                continue
            if word.text.lower() == "any" and word.text not in names:
                self.next()
                return (*hedges, "any"), None
            break
        return tuple(hedges), self.name(f"a term name after '{var.text} IS'")

    @staticmethod
    def _keyword(tok: Token) -> bool:
        return tok.text.upper() in ("AND", "OR", "THEN", "WITH", "RULE", "END_RULEBLOCK")

    def conclusion(self):
        var = self.name("an output variable name")
        self.keyword("IS", f"after {var.text!r}")
        hedges, term = self.hedged(var)
        if term is None:
            raise self.error(f"a rule cannot conclude '{var.text} IS any'", var)
        return var, term, hedges

    # -- semantic checks and construction
    def resolve(self, var_tok: Token, term_tok: Token | None, output: bool) -> None:
        """Check a rule's variable and term exist (``output``: a conclusion; a condition may
        read an input or, chained as fuzzylite writes it, another rule's output)."""
        var = self.vars.get(var_tok.text)
        if var is None or (output and not var.output):
            outs = ", ".join(n for n, v in self.vars.items() if v.output)
            ins = ", ".join(n for n, v in self.vars.items() if not v.output)
            names = f"outputs: {outs}" if output else f"inputs: {ins}; outputs: {outs}"
            what = "output variable" if output else "variable"
            raise self.error(f"unknown {what} {var_tok.text!r} ({names})", var_tok)
        if term_tok is None:
            return
        if not any(t.text == term_tok.text for t, _ in var.terms or ()):
            terms = ", ".join(t.text for t, _ in var.terms or ())
            raise self.error(
                f"variable {var_tok.text!r} has no term {term_tok.text!r} (terms: {terms})",
                term_tok,
            )

    def expr(self, node):
        kind = node[0]
        if kind == "is":
            _, var, term, hedges = node
            self.resolve(var, term, output=False)
            return Is(var.text, term.text if term else None, hedges)
        if kind == "not":
            return Not(self.expr(node[1]))
        args = [self.expr(a) for a in node[1]]
        return And(*args) if kind == "and" else Or(*args)

    def build(self, name: str) -> Controller:
        for var in self.vars.values():
            if var.block is None:
                section = "DEFUZZIFY" if var.output else "FUZZIFY"
                raise self.error(f"variable {var.name.text!r} has no {section} block", var.name)
            if not var.terms and var.range is None:
                raise self.error(f"variable {var.name.text!r} has no TERM and no RANGE", var.block)
        inputs = [self.variable(v) for v in self.vars.values() if not v.output]
        outputs = [self.variable(v) for v in self.vars.values() if v.output]
        blocks = []
        for number, (name_tok, ops, raw_rules) in enumerate(self.blocks, start=1):
            rules = []
            for label, antecedent, consequents, weight, wtok in raw_rules:
                for var_tok, term_tok, _ in consequents:
                    self.resolve(var_tok, term_tok, output=True)
                try:
                    rules.append(
                        Rule(
                            self.expr(antecedent),
                            tuple((v.text, t.text) for v, t, _ in consequents),
                            weight,
                            tuple(h for _, _, h in consequents),
                        )
                    )
                except DefinitionError as exc:
                    raise self.error(f"rule {label.text}: {exc}", wtok or label) from None
            accumulation = ops.get("ACCU") or self._output_accu(raw_rules, name_tok, outputs)
            blocks.append(
                self._block(
                    name_tok.text if name_tok else f"block{number}", ops, rules, accumulation
                )
            )
        try:
            ctl = Controller(name, tuple(inputs), tuple(outputs), tuple(blocks))
            ctl.plan()  # what only evaluation would find (overflowing sums, centroids) is found now
        except DefinitionError as exc:
            raise self.error(str(exc), self.tokens[0]) from None
        return ctl

    def _output_accu(self, raw_rules, name_tok, outputs) -> str:
        """The accumulation of a block without ``ACCU``: what its outputs declare; else the
        sum for Takagi–Sugeno outputs and for weighted outputs in fuzzylite's dialect (its
        "none": every rule counts), MAX otherwise."""
        concluded = {v.text for _, _, consequents, _, _ in raw_rules for v, _, _ in consequents}
        if not concluded:  # a block without rules: take what the outputs declare
            concluded = {n for n, v in self.vars.items() if v.output}
        found = {self.vars[n].accumulation for n in concluded} - {None}
        if len(found) > 1:
            raise self.error(
                f"outputs of one rule block declare different ACCU ({', '.join(sorted(found))})",
                name_tok or self.tokens[0],
            )
        if found:
            return found.pop()
        weighted = [o for o in outputs if o.name in concluded and o.defuzzifier in _WEIGHTED]
        if weighted and len(weighted) == len(concluded):
            tsk = all(o.defuzzifier != "wa" for o in weighted)
            return "sum" if tsk or self.fuzzylite else "max"
        return "max"

    def _block(self, name, ops, rules, accumulation) -> RuleBlock:
        and_op, or_op = ops.get("AND"), ops.get("OR")
        if and_op is None and or_op is not None:
            and_op = DE_MORGAN.get(or_op, "min")
        if or_op is None:
            or_op = DE_MORGAN.get(and_op or "min", "max")
        return RuleBlock(
            name,
            tuple(rules),
            and_op=and_op or "min",
            or_op=or_op,
            activation=ops.get("ACT", "min"),
            accumulation=accumulation,
        )

    def variable(self, var: _Var):
        name = var.name.text
        rng = var.range or _span([mf for _, mf in var.terms], var.extent or [])
        terms = []
        for tok, mf in var.terms:
            try:
                with named(name):
                    terms.append(Term(tok.text, mf))
            except DefinitionError as exc:
                raise self.error(str(exc), tok) from None
        try:
            if not var.output:
                return InputVariable(name, rng, tuple(terms))
            method = var.method or "wa"
            crisp = (Constant, Linear, Function) if method in ("wa", "ws") else (Constant, Linear)
            tsk = any(isinstance(mf, crisp) for _, mf in var.terms)  # else formulas of x
            if tsk and method not in ("wa", "ws"):
                raise DefinitionError("Constant/Linear/Function (TSK) terms need METHOD : COGS")
            if method == "wa" and self.fuzzylite and _monotonic(terms):  # fuzzylite's COGS
                method, terms = "tsukamoto", [Term(t.name, _as_ramp(t.mf)) for t in terms]
            return OutputVariable(
                name,
                rng,
                tuple(terms),
                defuzzifier="tsk" if tsk and method == "wa" else method,
                default=var.default,
                lock_previous=var.lock_previous,
            )
        except DefinitionError as exc:
            raise self.error(str(exc), var.block) from None


_WEIGHTED = ("wa", "tsk", "ws", "tsukamoto")


def _monotonic(terms) -> bool:
    """Every term is a monotonic fuzzy set (a shoulder counts: it is a ramp)."""
    kinds = (LeftShoulder, RightShoulder)
    return bool(terms) and all(
        isinstance(t.mf, kinds) or (isinstance(t.mf, MembershipFunction) and t.mf.monotonic)
        for t in terms
    )


def _as_ramp(mf):
    """A shoulder as the ``Ramp`` it is (Tsukamoto needs its inverse), other terms as they are."""
    if isinstance(mf, LeftShoulder):
        return Ramp(mf.b, mf.a)
    return Ramp(mf.a, mf.b) if isinstance(mf, RightShoulder) else mf


def _span(mfs, xs_written) -> tuple[float, float]:
    """A universe covering every term (and every point written) when the file gives no RANGE."""
    lo, hi = min(xs_written, default=math.inf), max(xs_written, default=-math.inf)
    for mf in mfs:
        if isinstance(mf, Singleton | Constant):
            xs = (mf.value,)
        elif isinstance(mf, Gaussian):
            xs = (mf.mean - 3 * mf.sigma, mf.mean + 3 * mf.sigma)
        elif isinstance(mf, Bell):
            xs = (mf.c - 2 * abs(mf.a), mf.c + 2 * abs(mf.a))
        elif isinstance(mf, Sigmoid):
            width = 6.0 / abs(mf.slope) if mf.slope else 1.0
            xs = (mf.center - width, mf.center + width)
        elif isinstance(mf, Linear | Function):
            continue
        else:
            xs = tuple(x for x, _ in mf.points())
        lo, hi = min(lo, *xs), max(hi, *xs)
    if not math.isfinite(lo):
        lo, hi = 0.0, 1.0
    if lo == hi:
        lo, hi = lo - 1.0, hi + 1.0
    return lo, hi


def loads_fcl(text: str, file: str = "<string>") -> Controller:
    """Parse FCL ``text`` (one FUNCTION_BLOCK) into a :class:`Controller`.

    Raises ``ParseError`` (with ``file``, line and column) for malformed text and for
    definitions the engine rejects.
    """
    return _Parser(text, file).parse()
