"""FCL's words and tokens: the keyword tables (FCL name → engine name) and the lexer, shared
by the reader (:mod:`fuzzyarm.fuzzy.fcl`) and the writer (:mod:`fuzzyarm.fuzzy.fcl_write`)."""

from __future__ import annotations

import re
from dataclasses import dataclass

from fuzzyarm.fuzzy.conditions import MAX_DEPTH
from fuzzyarm.infra.errors import ParseError

__all__ = [
    "ACCU",
    "ACT",
    "AND",
    "DE_MORGAN",
    "HEDGE_WORDS",
    "METHODS",
    "METHOD_ALIASES",
    "NESTING",
    "OR",
    "Token",
    "tokenize",
]

# FCL keyword ↔ engine name (the standard's first, then fuzzylite's names for its norms)
METHODS = {
    "COGS": "wa",
    "COG": "cog",
    "COA": "bisector",
    "MM": "mom",
    "LM": "som",
    "RM": "lom",
    "COGSS": "ws",  # fuzzylite's weighted sum
}
METHOD_ALIASES = {"BIS": "bisector", "MOM": "mom", "SOM": "som", "LOM": "lom"}  # fuzzylite
AND = {
    "PROD": "prod",
    "MIN": "min",
    "BDIF": "bdif",
    "DPROD": "drastic_prod",
    "EPROD": "einstein_prod",
    "HPROD": "hamacher_prod",
    "NMIN": "nilpotent_min",
}
_SNORMS = {
    "MAX": "max",
    "ASUM": "probor",
    "BSUM": "bsum",
    "DSUM": "drastic_sum",
    "ESUM": "einstein_sum",
    "HSUM": "hamacher_sum",
    "NMAX": "nilpotent_max",
}
OR = {**_SNORMS, "SUM": "sum"}
ACT = AND
# NSUM is the standard's normalised sum (fuzzylite writes NSUM for its NormalizedSum, a bounded
# sum: the standard's meaning is kept)
ACCU = {"MAX": "max", "SUM": "sum", "BSUM": "bsum", "NSUM": "nsum", **_SNORMS}
NESTING = MAX_DEPTH  # NOTs and "(" around any part of a condition
#: an operator left out is the other one's De Morgan partner (AND MIN when OR is BSUM)
DE_MORGAN = {
    "min": "max",
    "prod": "probor",
    "max": "min",
    "probor": "prod",
    "bsum": "min",
    "drastic_prod": "drastic_sum",
    "drastic_sum": "drastic_prod",
    "einstein_prod": "einstein_sum",
    "einstein_sum": "einstein_prod",
    "hamacher_prod": "hamacher_sum",
    "hamacher_sum": "hamacher_prod",
    "nilpotent_min": "nilpotent_max",
    "nilpotent_max": "nilpotent_min",
    "bdif": "bsum",
    "sum": "min",
}
#: fuzzylite's hedges, as they may appear after IS in its FCL rules
HEDGE_WORDS = ("not", "very", "somewhat", "seldom", "extremely", "any")

# ----------------------------------------------------------------------------- lexer


@dataclass(frozen=True)
class Token:
    """One lexical token: ``kind`` is "name", "number", "sym" or "eof"; 1-based position."""

    kind: str
    text: str
    line: int
    column: int

    def describe(self) -> str:
        return "end of file" if self.kind == "eof" else repr(self.text)


_TOKEN = re.compile(
    r"""
    (?P<space>\s+)
  | (?P<comment>\(\*.*?\*\)|/\*.*?\*/|//[^\n]*)
  | (?P<open_comment>\(\*|/\*)
  | (?P<sym>:=|\.\.|[:;,()|])
  | (?P<number>[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<other>\S)
    """,
    re.VERBOSE | re.DOTALL,
)


def tokenize(text: str, file: str = "<string>") -> list[Token]:
    """Split FCL ``text`` into tokens (comments and white space dropped).

    Every character is white space (any Unicode space, U+2028 and U+3000 included), part of a
    token, or a one-character "sym" token the parser reports with its position. Lines are
    counted by ``\\n``.
    """
    tokens: list[Token] = []
    pos, line, line_start = 0, 1, 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        column = pos - line_start + 1
        kind = m.lastgroup
        if kind == "open_comment":
            raise ParseError("unterminated comment", file, line, column)
        if kind == "number" and text[m.end() - 1] == "." and text.startswith("..", m.end() - 1):
            m = re.compile(r"[+-]?[0-9]+").match(text, pos)  # "0..1": the dots are a range
        if kind != "space" and kind != "comment":  # "other": reported by the parser in context
            tokens.append(Token("sym" if kind == "other" else kind, m.group(), line, column))
        chunk = m.group()
        newlines = chunk.count("\n")
        if newlines:
            line += newlines
            line_start = pos + chunk.rindex("\n") + 1
        pos = m.end()
    tokens.append(Token("eof", "", line, pos - line_start + 1))
    return tokens
