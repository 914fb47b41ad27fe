"""Rule conditions: the atom ``variable IS [hedges] term``, ``NOT``, ``AND`` and ``OR``.

Immutable (frozen) dataclasses validated at construction, and the walks over them the
evaluators, the checks and the writers share (atoms, depth, negation, conjunctions of
literals). Rules (:mod:`fuzzyarm.fuzzy.model`) hold one condition each as their antecedent.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Union

from fuzzyarm.fuzzy.norms import HEDGES
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["And", "Is", "Not", "Or"]

MAX_DEPTH = 100  # NOT/AND/OR levels above an atom (evaluation and printing recurse)


@dataclass(frozen=True)
class Is:
    """Atom ``variable IS [hedge …] term``.

    ``hedges`` (names from :data:`fuzzyarm.fuzzy.norms.HEDGES`) apply right to left: ``very
    somewhat A`` is very(somewhat(μ_A)). ``x IS any`` (degree 1) has ``term=None`` and ``any``
    as its last hedge.
    """

    variable: str
    term: str | None
    hedges: tuple[str, ...] = ()

    def __post_init__(self):
        hedges = tuple(self.hedges)
        for h in hedges:
            if h not in HEDGES:
                raise DefinitionError(f"unknown hedge {h!r} (valid: {', '.join(HEDGES)})")
        if (self.term is None) != (bool(hedges) and hedges[-1] == "any"):
            raise DefinitionError(
                f"atom on {self.variable!r}: a term is needed unless the last hedge is 'any'"
            )
        object.__setattr__(self, "hedges", hedges)

    def __str__(self) -> str:
        words = [*self.hedges, *([self.term] if self.term is not None else [])]
        return f"{self.variable} IS {' '.join(words)}"


@dataclass(frozen=True)
class Not:
    """Complement ``NOT x`` (degree 1 − x)."""

    arg: Expr

    def __str__(self) -> str:
        if isinstance(self.arg, Is):
            return f"{self.arg.variable} IS NOT {self.arg.term}"
        return f"NOT ({self.arg})"


@dataclass(frozen=True, init=False)
class _Connective:
    """Two or more operands joined by one connective (``And``, ``Or``)."""

    args: tuple[Expr, ...]

    def __init__(self, *args: Expr):
        kind = type(self).__name__
        if len(args) < 2:
            raise DefinitionError(f"{kind} needs at least two operands, got {len(args)}")
        for a in args:
            if not isinstance(a, Is | Not | And | Or):
                raise DefinitionError(f"{kind} operands must be rule expressions, got {a!r}")
        object.__setattr__(self, "args", tuple(args))

    def __str__(self) -> str:
        other = Or if isinstance(self, And) else And  # printed in parentheses as an operand
        word = f" {type(self).__name__.upper()} "
        return word.join(f"({a})" if isinstance(a, other) else str(a) for a in self.args)


@dataclass(frozen=True, init=False)
class And(_Connective):
    """Conjunction of two or more expressions (the block's ``and_op``)."""


@dataclass(frozen=True, init=False)
class Or(_Connective):
    """Disjunction of two or more expressions (the block's ``or_op``)."""


Expr = Union[Is, Not, And, Or]  # noqa: UP007 (needed at runtime for isinstance-free typing)


def depth(expr: Expr) -> int:
    """Nesting depth of a condition (an atom is 0), without recursion."""
    deepest, stack = 0, [(expr, 0)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        if isinstance(node, Not):
            stack.append((node.arg, level + 1))
        elif isinstance(node, And | Or):
            stack.extend((a, level + 1) for a in node.args)
    return deepest


def atoms(expr: Expr) -> Iterator[Is]:
    """All ``Is`` atoms of an expression, left to right."""
    if isinstance(expr, Is):
        yield expr
    elif isinstance(expr, Not):
        yield from atoms(expr.arg)
    else:
        for a in expr.args:
            yield from atoms(a)


def has_not(expr: Expr) -> bool:
    """True if the condition negates anything (a ``Not`` outside any atom)."""
    if isinstance(expr, Not):
        return True
    return isinstance(expr, And | Or) and any(has_not(a) for a in expr.args)


def literals(expr: Expr) -> list[tuple[Is, bool]] | None:
    """A conjunction of (possibly negated) atoms as [(atom, negated)], else None."""
    parts = expr.args if isinstance(expr, And) else (expr,)
    out = []
    for p in parts:
        if isinstance(p, Is):
            out.append((p, False))
        elif isinstance(p, Not) and isinstance(p.arg, Is):
            out.append((p.arg, True))
        else:
            return None
    return out
