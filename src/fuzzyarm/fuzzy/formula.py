"""``Function`` terms: a membership or TSK consequent function written as a formula.

The formula language is fuzzylite's: numbers, names (``x`` for a membership function's
argument, variable names in TSK consequents, the constants ``pi`` and ``e``), ``+ - * / % ^``
(``^`` binds tightest and groups to the right), unary ``-``, ``and``/``or`` (as 1/0), and the
functions ``abs fabs sqrt exp log log10 sin cos tan asin acos atan sinh cosh tanh floor ceil
round`` of one argument and ``pow atan2 fmod min max eq neq lt le gt ge`` of two (comparisons
give 1 or 0). A formula is parsed once, at construction; errors raise ``DefinitionError``.
Parentheses, function calls, signs and powers nest at most ``MAX_NESTING`` deep (chains such as
``a + b + c …`` do not nest and may be of any length).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from fuzzyarm.fuzzy.membership import MembershipFunction
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["MAX_NESTING", "Function"]

MAX_NESTING = 50  # parentheses, calls, signs and powers inside one another (parsing recurses)

_UNARY: dict[str, Callable] = {
    "abs": np.abs, "fabs": np.abs, "sqrt": np.sqrt, "exp": np.exp, "log": np.log,
    "log10": np.log10, "sin": np.sin, "cos": np.cos, "tan": np.tan, "asin": np.arcsin,
    "acos": np.arccos, "atan": np.arctan, "sinh": np.sinh, "cosh": np.cosh, "tanh": np.tanh,
    "floor": np.floor, "ceil": np.ceil, "round": np.round,
}  # fmt: skip
_BINARY: dict[str, Callable] = {
    "pow": np.power, "atan2": np.arctan2, "fmod": np.fmod, "min": np.minimum,
    "max": np.maximum,
    "eq": lambda a, b: (a == b) * 1.0, "neq": lambda a, b: (a != b) * 1.0,
    "lt": lambda a, b: (a < b) * 1.0, "le": lambda a, b: (a <= b) * 1.0,
    "gt": lambda a, b: (a > b) * 1.0, "ge": lambda a, b: (a >= b) * 1.0,
}  # fmt: skip
_OPS: dict[str, Callable] = {
    "+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "%": np.fmod,
    "^": np.power,
    "and": lambda a, b: ((a != 0) & (b != 0)) * 1.0, "or": lambda a, b: ((a != 0) | (b != 0)) * 1.0,
}  # fmt: skip
_CONSTANTS = {"pi": math.pi, "e": math.e}
_TOKEN = re.compile(
    r"\s*(?:(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)|([A-Za-z_]\w*)|(.))"
)


def _tokens(text: str) -> list[tuple[str, str]]:
    out = []
    for m in _TOKEN.finditer(text):
        number, name, sym = m.groups()
        if number is not None:
            out.append(("num", number))
        elif name is not None:
            out.append(("op" if name in ("and", "or") else "name", name))
        elif sym is not None and not sym.isspace():
            out.append(("sym", sym))
    return out


class _Parser:
    """Recursive descent to a closure ``env -> array``."""

    def __init__(self, text: str):
        self.text = text
        self.toks = _tokens(text)
        self.i = 0
        self.names: set[str] = set()
        self.depth = 0

    def nested(self, parse, *args):
        """``parse(*args)`` one level deeper (``DefinitionError`` beyond ``MAX_NESTING``)."""
        if self.depth >= MAX_NESTING:
            raise self.fail(f"nested deeper than {MAX_NESTING} parentheses, calls, signs or powers")
        self.depth += 1
        try:
            return parse(*args)
        finally:
            self.depth -= 1

    def fail(self, message: str):
        return DefinitionError(f"function {self.text!r}: {message}")

    def peek(self) -> tuple[str, str] | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self, value: str) -> bool:
        tok = self.peek()
        if tok is not None and tok[1] == value:
            self.i += 1
            return True
        return False

    def parse(self):
        if not self.toks:
            raise self.fail("empty formula")
        node = self.binary(0)
        if self.peek() is not None:
            raise self.fail(f"unexpected {self.peek()[1]!r}")
        return node

    _LEVELS = (("or",), ("and",), ("+", "-"), ("*", "/", "%"))

    def binary(self, level: int):
        if level == len(self._LEVELS):
            return self.unary()
        first = self.binary(level + 1)
        rest = []
        while (tok := self.peek()) is not None and tok[1] in self._LEVELS[level]:
            self.i += 1
            rest.append((_OPS[tok[1]], self.binary(level + 1)))
        if not rest:
            return first

        def chain(env):  # left to right in a loop: a long chain does not nest closures
            value = first(env)
            for op, arg in rest:
                value = op(value, arg(env))
            return value

        return chain

    def unary(self):
        if self.take("-"):
            arg = self.nested(self.unary)
            return lambda env: -arg(env)
        if self.take("+"):
            return self.nested(self.unary)
        return self.power()

    def power(self):
        base = self.atom()
        if self.take("^"):
            # right-associative, binds tighter than * and unary minus
            exponent = self.nested(self.unary)
            return lambda env: np.power(base(env), exponent(env))
        return base

    def atom(self):
        tok = self.peek()
        if tok is None:
            raise self.fail("unexpected end of formula")
        self.i += 1
        kind, value = tok
        if kind == "num":
            v = float(value)
            return lambda env: v
        if kind == "sym" and value == "(":
            node = self.nested(self.binary, 0)
            if not self.take(")"):
                raise self.fail("missing ')'")
            return node
        if kind == "name":
            if self.take("("):
                return self.nested(self.call, value)
            if value in _CONSTANTS:
                c = _CONSTANTS[value]
                return lambda env: c
            self.names.add(value)
            return lambda env: env[value]
        raise self.fail(f"unexpected {value!r}")

    def call(self, name: str):
        args = [self.binary(0)]
        while self.take(","):
            args.append(self.binary(0))
        if not self.take(")"):
            raise self.fail(f"missing ')' after the arguments of {name}")
        table = _UNARY if len(args) == 1 else _BINARY if len(args) == 2 else {}
        if name not in table:
            raise self.fail(f"unknown function {name}() of {len(args)} argument(s)")
        f = table[name]
        if len(args) == 1:
            (a,) = args
            return lambda env: f(a(env))
        a, b = args
        return lambda env: f(a(env), b(env))


@dataclass(frozen=True)
class Function(MembershipFunction):
    """A term given by ``formula``: of ``x`` as a membership function (degrees clipped to
    [0, 1]), of variable names as a TSK consequent."""

    formula: str

    def __post_init__(self):
        if not isinstance(self.formula, str):
            raise DefinitionError(f"function formula must be text, got {self.formula!r}")
        parser = _Parser(self.formula)
        object.__setattr__(self, "_eval", parser.parse())
        object.__setattr__(self, "_names", frozenset(parser.names))

    @property
    def names(self) -> frozenset[str]:
        """The variable names the formula reads."""
        return self._names

    def value(self, env: Mapping[str, np.ndarray]) -> np.ndarray:
        """The formula for the variable values ``env`` {name: array} (broadcast)."""
        missing = sorted(self._names - set(env))
        if missing:
            raise DefinitionError(f"function {self.formula!r}: unknown variable {missing[0]!r}")
        with np.errstate(all="ignore"):
            return np.asarray(self._eval(env), dtype=float)

    def degrees(self, x: np.ndarray) -> np.ndarray:
        y = self.value({"x": x})
        return np.clip(np.broadcast_to(y, np.shape(x)), 0.0, 1.0)
