"""Rules from text (``parse_rule``) and from tables (``rule_table``).

Grammar (keywords case-insensitive; NOT binds tighter than AND, AND tighter than OR)::

    rule       := IF expr THEN consequent ((AND | ",") consequent)* [WITH number]
    expr       := conj (OR conj)*
    conj       := factor (AND factor)*
    factor     := NOT factor | "(" expr ")" | name IS [NOT] name
    consequent := name IS name

Conditions nest at most ``MAX_DEPTH`` NOTs and parentheses deep (``ParseError`` beyond).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from fuzzyarm.fuzzy.conditions import MAX_DEPTH, And, Expr, Is, Not, Or
from fuzzyarm.fuzzy.model import Rule
from fuzzyarm.infra.errors import DefinitionError, ParseError

__all__ = ["parse_rule", "rule_table"]

_TOKEN = re.compile(
    r"\s*(?:(?P<num>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][\w.]*)"
    r"|(?P<sym>[(),]))"
)
_NESTING = MAX_DEPTH  # NOTs and "(" around any part of a condition
_KEYWORDS = {"IF", "THEN", "IS", "NOT", "AND", "OR", "WITH"}


class _Parser:
    def __init__(self, text: str, file: str, line: int, column: int):
        self.text, self.file, self.line, self.column = text, file, line, column
        self.tokens: list[tuple[str, str, int]] = []  # (kind, value, offset)
        pos = 0
        while pos < len(text):
            if text[pos:].strip() == "":
                break
            m = _TOKEN.match(text, pos)
            if m is None or m.end() == pos:
                start = len(text[pos:]) - len(text[pos:].lstrip()) + pos
                self.fail(f"unexpected character {text[start]!r}", start)
            kind = m.lastgroup
            value, start = m.group(kind), m.start(kind)
            if kind == "name" and value.upper() in _KEYWORDS:
                kind, value = "kw", value.upper()
            self.tokens.append((kind, value, start))
            pos = m.end()
        self.i = 0

    def fail(self, message: str, offset: int | None = None):
        if offset is None:
            offset = self.tokens[self.i][2] if self.i < len(self.tokens) else len(self.text)
        raise ParseError(message, self.file, self.line, self.column + offset)

    def peek(self) -> tuple[str, str, int] | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def describe(self) -> str:
        tok = self.peek()
        return "end of rule" if tok is None else repr(tok[1])

    def accept(self, kind: str, value: str | None = None) -> str | None:
        tok = self.peek()
        if tok is not None and tok[0] == kind and (value is None or tok[1] == value):
            self.i += 1
            return tok[1]
        return None

    def expect(self, kind: str, value: str | None = None, what: str | None = None) -> str:
        got = self.accept(kind, value)
        if got is None:
            self.fail(f"expected {what or repr(value)}, got {self.describe()}")
        return got

    def rule(self) -> Rule:
        self.expect("kw", "IF")
        antecedent = self.expr()
        self.expect("kw", "THEN", "'THEN' (or AND/OR)")
        consequents = [self.consequent()]
        while self.accept("kw", "AND") or self.accept("sym", ","):
            consequents.append(self.consequent())
        weight = 1.0
        if self.accept("kw", "WITH"):
            tok = self.peek()
            number = self.expect("num", what="a rule weight")
            weight = float(number)
            if not 0.0 <= weight <= 1.0:
                self.fail(f"rule weight must be in [0, 1], got {number}", tok[2])
        if self.peek() is not None:
            self.fail(f"expected end of rule, got {self.describe()}")
        return Rule(antecedent, tuple(consequents), weight)

    def expr(self, depth: int = 0) -> Expr:
        args = [self.conj(depth)]
        while self.accept("kw", "OR"):
            args.append(self.conj(depth))
        return args[0] if len(args) == 1 else Or(*args)

    def conj(self, depth: int) -> Expr:
        args = [self.factor(depth)]
        while self.accept("kw", "AND"):
            args.append(self.factor(depth))
        return args[0] if len(args) == 1 else And(*args)

    def factor(self, depth: int) -> Expr:
        tok = self.peek()
        if tok is not None and tok[1] in ("NOT", "(") and depth >= _NESTING:
            self.fail(f"condition nested deeper than {_NESTING} NOTs and parentheses")
        if self.accept("kw", "NOT"):
            return Not(self.factor(depth + 1))
        if self.accept("sym", "("):
            inner = self.expr(depth + 1)
            self.expect("sym", ")", "')'")
            return inner
        variable = self.expect("name", what="a variable name, 'NOT' or '('")
        self.expect("kw", "IS", "'IS'")
        negate = self.accept("kw", "NOT") is not None
        term = self.expect("name", what="a term name")
        return Not(Is(variable, term)) if negate else Is(variable, term)

    def consequent(self) -> tuple[str, str]:
        variable = self.expect("name", what="an output variable name")
        self.expect("kw", "IS", "'IS'")
        return variable, self.expect("name", what="a term name")


def parse_rule(text: str, *, file: str = "<rule>", line: int = 1, column: int = 1) -> Rule:
    """Parse ``IF e IS NB AND (v IS PS OR NOT v IS ZE) THEN u IS NB WITH 0.5``.

    ``file``, ``line`` and ``column`` locate ``text`` for the ``ParseError`` message (a file
    reader passes where the rule starts).
    """
    return _Parser(text, file, line, column).rule()


def rule_table(
    row_var: str,
    col_var: str | None,
    out_var: str,
    rows: Sequence[str],
    cols: Sequence[str] | None,
    table: Sequence,
) -> tuple[Rule, ...]:
    """Rules ``IF row_var IS rows[i] AND col_var IS cols[j] THEN out_var IS table[i][j]``.

    With ``col_var=None`` (and ``cols=None``) the table is one-dimensional: ``table[i]`` is the
    output term for ``rows[i]``. Entries ``None`` or ``""`` mean "no rule".
    """
    rows = list(rows)
    if len(table) != len(rows):
        raise DefinitionError(f"rule table has {len(table)} rows for {len(rows)} row terms")
    rules = []
    if col_var is None:
        for r, out in zip(rows, table, strict=True):
            if out:
                rules.append(Rule(Is(row_var, r), ((out_var, str(out)),)))
        return tuple(rules)
    cols = list(cols or ())
    for i, (r, line) in enumerate(zip(rows, table, strict=True)):
        if len(line) != len(cols):
            raise DefinitionError(
                f"rule table row {i + 1} ({row_var} IS {r}) has {len(line)} entries "
                f"for {len(cols)} column terms"
            )
        for c, out in zip(cols, line, strict=True):
            if out:
                rules.append(Rule(And(Is(row_var, r), Is(col_var, c)), ((out_var, str(out)),)))
    return tuple(rules)
