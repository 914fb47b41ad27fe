"""The controller's definitions: terms, variables, rules and rule blocks.

Everything here is an immutable (frozen) dataclass validated at construction. A rule's
condition is built from :mod:`fuzzyarm.fuzzy.conditions`; the
:class:`~fuzzyarm.fuzzy.controller.Controller` holding it all (and checking it as a whole)
lives in :mod:`fuzzyarm.fuzzy.controller`.

Operator names (and their IEC 61131-7 FCL spelling):

==============  =====================================================================
``and_op``      ``"prod"`` (PROD), ``"min"`` (MIN), or any other t-norm
``or_op``       ``"max"`` (MAX), ``"probor"`` (ASUM: a + b − ab), ``"bsum"`` (BSUM), or any
                other s-norm
``activation``  ``"prod"`` (PROD, scale), ``"min"`` (MIN, clip), or any other t-norm (the
                implication)
``accumulation`` ``"sum"`` (plain sum, the report's Σ over rules), ``"max"`` (MAX),
                ``"bsum"`` (BSUM: min(1, sum)), ``"nsum"`` (NSUM: sum / max(1, max sum)),
                or any other s-norm
==============  =====================================================================

The t-norms and s-norms are listed in :mod:`fuzzyarm.fuzzy.norms`. Controllers using only the
first-named operators, no hedges and no chaining run on the vectorised fast path of
:mod:`fuzzyarm.fuzzy.fast`; the others on :mod:`fuzzyarm.fuzzy.general` (fuzzylite's
semantics, rule by rule).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from fuzzyarm.fuzzy.conditions import MAX_DEPTH, And, Expr, Is, Not, Or, depth
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import (
    Complement,
    Constant,
    LeftShoulder,
    Linear,
    MembershipFunction,
    Product,
    RightShoulder,
    Singleton,
    Triangle,
)
from fuzzyarm.fuzzy.norms import HEDGES, SNORMS, TNORMS
from fuzzyarm.infra.errors import DefinitionError

__all__ = [
    "ACCUMULATIONS",
    "ACTIVATIONS",
    "AND_OPS",
    "DEFUZZIFIERS",
    "OR_OPS",
    "InputVariable",
    "OutputVariable",
    "Rule",
    "RuleActivation",
    "RuleBlock",
    "Term",
    "named",
]

AND_OPS = ("prod", "min", *(n for n in TNORMS if n not in ("prod", "min")))
OR_OPS = ("max", "probor", "bsum", *(n for n in SNORMS if n not in ("max", "probor", "bsum")))
ACTIVATIONS = AND_OPS
ACCUMULATIONS = (
    "sum",
    "max",
    "bsum",
    "nsum",
    *(n for n in SNORMS if n not in ("sum", "max", "bsum")),
)
#: the operator names a rule block takes, by attribute
OPERATORS = {
    "and_op": AND_OPS,
    "or_op": OR_OPS,
    "activation": ACTIVATIONS,
    "accumulation": ACCUMULATIONS,
}
DEFUZZIFIERS = ("wa", "cog", "bisector", "mom", "som", "lom", "tsk", "tsukamoto", "ws")
WEIGHTED = ("wa", "tsk", "tsukamoto", "ws")
INTEGRATIONS = ("trapezoid", "midpoint", "points")
RULE_ACTIVATIONS = ("general", "first", "last", "highest", "lowest", "proportional", "threshold")
COMPARISONS = ("<", "<=", "==", "!=", ">=", ">")
MAX_RESOLUTION = 100_000  # points of an output's integration grid (memory: points × inputs)


@contextmanager
def named(variable: str, term: str | None = None) -> Iterator[None]:
    """Prefix any ``DefinitionError`` raised inside with ``variable 'v', term 't': ``.

    For file readers: ``with named("e", "NS"): mf = Triangle(a, b, c)``.
    """
    try:
        yield
    except DefinitionError as exc:
        where = f"variable {variable!r}" + (f", term {term!r}" if term is not None else "")
        message = str(exc)
        if message.startswith(where):
            raise
        raise DefinitionError(f"{where}: {message}") from None


def check_name(kind: str, name: Any) -> str:
    """``name`` if it is a non-empty text without white space other than inner blanks (MATLAB
    names such as ``'input 1'``); ``DefinitionError`` otherwise."""
    if (
        not isinstance(name, str)
        or not name.strip()
        or name != name.strip()
        or any(ch.isspace() and ch != " " for ch in name)
    ):
        raise DefinitionError(
            f"{kind} name must be a non-empty word (inner blanks allowed), got {name!r}"
        )
    return name


@dataclass(frozen=True)
class Term:
    """A linguistic value: ``name`` and its membership (or TSK consequent) function ``mf``."""

    name: str
    mf: MembershipFunction | Constant | Linear | Function

    def __post_init__(self):
        check_name("term", self.name)
        if not isinstance(self.mf, MembershipFunction | Constant | Linear):
            raise DefinitionError(
                f"term {self.name!r}: expected a membership function, got {self.mf!r}"
            )


def _check_variable(var, kind: str, point_ok: bool = False) -> None:
    check_name(f"{kind} variable", var.name)
    with named(var.name):
        try:
            lo, hi = (float(v) for v in var.range)
        except (TypeError, ValueError):
            raise DefinitionError(f"range must be (lo, hi), got {var.range!r}") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and (lo < hi or (point_ok and lo == hi))):
            raise DefinitionError(f"range must be finite with lo < hi, got ({lo}, {hi})")
        object.__setattr__(var, "range", (lo, hi))
        terms = tuple(var.terms)
        seen = set()
        for t in terms:
            if not isinstance(t, Term):
                raise DefinitionError(f"terms must be Term objects, got {t!r}")
            if t.name in seen:
                raise DefinitionError(f"duplicate term {t.name!r}")
            seen.add(t.name)
        object.__setattr__(var, "terms", terms)


@dataclass(frozen=True)
class InputVariable:
    """An input: ``name``, universe ``range=(lo, hi)`` (input unit) and its ``terms``."""

    name: str
    range: tuple[float, float]
    terms: tuple[Term, ...]

    def __post_init__(self):
        _check_variable(self, "input")
        for t in self.terms:
            if not isinstance(t.mf, MembershipFunction):
                raise DefinitionError(
                    f"variable {self.name!r}, term {t.name!r}: inputs need membership "
                    f"functions, got {type(t.mf).__name__}"
                )

    @classmethod
    def partition(
        cls,
        name: str,
        range: tuple[float, float],
        peaks: Sequence[float],
        labels: Sequence[str],
    ) -> InputVariable:
        """The report's standard input: a left shoulder, triangles between neighbouring
        ``peaks`` and a right shoulder (a partition of unity; peaks ascending, in the input's
        unit), term ``labels[i]`` peaking at ``peaks[i]``."""
        peaks, labels = tuple(peaks), tuple(labels)
        if len(peaks) < 2 or len(labels) != len(peaks):
            raise DefinitionError(
                f"variable {name!r}: a partition needs two or more peaks and one label per "
                f"peak, got {len(peaks)} peaks and {len(labels)} labels"
            )
        with named(name, labels[0]):
            terms = [Term(labels[0], LeftShoulder(peaks[0], peaks[1]))]
        for label, a, b, c in zip(labels[1:-1], peaks, peaks[1:], peaks[2:], strict=False):
            with named(name, label):
                terms.append(Term(label, Triangle(a, b, c)))
        with named(name, labels[-1]):
            terms.append(Term(labels[-1], RightShoulder(peaks[-2], peaks[-1])))
        return cls(name, range, tuple(terms))

    def term(self, name: str) -> Term:
        """The term called ``name`` (``DefinitionError`` listing the terms otherwise)."""
        return _term(self, name)

    @property
    def term_names(self) -> tuple[str, ...]:
        """The term names, in definition order."""
        return tuple(t.name for t in self.terms)


@dataclass(frozen=True)
class OutputVariable:
    """An output with its terms, defuzzifier and the value used when no rule fires.

    ``defuzzifier``: ``"wa"`` weighted average of singleton values / term centroids (FCL COGS),
    ``"cog"`` centroid (COG), ``"bisector"`` (COA), ``"mom"``/``"som"``/``"lom"`` mean/smallest/
    largest of maximum (MM/LM/RM), ``"tsk"`` Takagi–Sugeno (``Constant``/``Linear``/
    ``Function`` terms; the range may then be a point), ``"tsukamoto"`` weighted average of
    each monotonic term's inverse at its degree, ``"ws"`` weighted sum (TSK, no division).
    ``resolution``: number of points on ``range`` used by the integrating defuzzifiers
    (3 … ``MAX_RESOLUTION``);
    ``integration``: ``"trapezoid"`` (the trapezoidal rule on ``resolution`` points including
    the ends, the default), ``"midpoint"`` (``resolution`` cell midpoints, fuzzylite's rule) or
    ``"points"`` (Σ z μ / Σ μ over ``resolution`` points including the ends, and the maximum
    taken exactly among them: MATLAB's ``NumSamplePoints``, 101 in its ``evalfis``); under
    ``"points"`` and ``"midpoint"`` singletons may sit beside fuzzy sets (a singleton counts
    where it falls on a sample, as MATLAB's zero-width ``trimf``).
    ``lock_previous``: along an array of points, a point where no rule fires takes the
    previous point's value (fuzzylite's ``lock-previous``; before ``default`` applies). An
    infinite value (a Tsukamoto inverse at degree 0 or 1) counts as no value, like NaN.
    ``lock_range``: the crisp output is clipped to ``range``.
    """

    name: str
    range: tuple[float, float]
    terms: tuple[Term, ...]
    defuzzifier: str = "wa"
    default: float = 0.0
    resolution: int = 1001
    integration: str = "trapezoid"
    lock_previous: bool = False
    lock_range: bool = False

    def __post_init__(self):
        _check_variable(self, "output", point_ok=self.defuzzifier in ("tsk", "ws"))
        with named(self.name):
            if self.defuzzifier not in DEFUZZIFIERS:
                raise DefinitionError(
                    f"unknown defuzzifier {self.defuzzifier!r} (valid: {', '.join(DEFUZZIFIERS)})"
                )
            if self.integration not in INTEGRATIONS:
                raise DefinitionError(
                    f"unknown integration {self.integration!r} (valid: {', '.join(INTEGRATIONS)})"
                )
            for flag in ("lock_previous", "lock_range"):
                if not isinstance(getattr(self, flag), bool):
                    raise DefinitionError(f"{flag} must be True or False")
            try:
                default = float(self.default)
            except (TypeError, ValueError):
                raise DefinitionError(f"default must be a number, got {self.default!r}") from None
            if math.isinf(default):
                raise DefinitionError("default must be finite (or NaN, explicitly)")
            object.__setattr__(self, "default", default)
            res = self.resolution
            if not isinstance(res, int) or not 3 <= res <= MAX_RESOLUTION:
                shown = repr(res) if len(repr(res)) <= 20 else repr(res)[:20] + "…"
                raise DefinitionError(
                    f"resolution must be an integer in 3 … {MAX_RESOLUTION}, got {shown}"
                )
            self._check_terms()

    def _check_terms(self) -> None:
        crisp = (Singleton, Constant)
        for t in self.terms:
            if isinstance(t.mf, Linear) and self.defuzzifier not in ("wa", "tsk", "ws"):
                raise DefinitionError(
                    f"term {t.name!r}: linear consequents need defuzzifier 'tsk', 'ws' or 'wa'"
                )
            if self.defuzzifier in ("tsk", "ws") and not isinstance(
                t.mf, (*crisp, Linear, Function)
            ):
                raise DefinitionError(
                    f"term {t.name!r}: defuzzifier {self.defuzzifier!r} needs "
                    "Constant/Linear/Function/Singleton terms"
                )
            if self.defuzzifier == "tsukamoto" and not (
                isinstance(t.mf, MembershipFunction) and t.mf.monotonic
            ):
                raise DefinitionError(
                    f"term {t.name!r}: defuzzifier 'tsukamoto' needs monotonic terms (Ramp, "
                    f"Sigmoid, SShape, ZShape, Concave, Arc), got {type(t.mf).__name__}"
                )
        if self.defuzzifier in ("cog", "bisector", "mom", "som", "lom"):
            point = [isinstance(t.mf, crisp) for t in self.terms]
            if any(point) and not all(point) and self.integration == "trapezoid":
                raise DefinitionError(
                    f"defuzzifier {self.defuzzifier!r} cannot mix singletons with fuzzy sets"
                )
            if all(point) and self.defuzzifier == "bisector":
                raise DefinitionError("defuzzifier 'bisector' needs fuzzy sets, not singletons")

    def term(self, name: str) -> Term:
        """The term called ``name`` (``DefinitionError`` listing the terms otherwise)."""
        return _term(self, name)

    @property
    def term_names(self) -> tuple[str, ...]:
        """The term names, in definition order."""
        return tuple(t.name for t in self.terms)

    @property
    def mixes_points(self) -> bool:
        """True if singletons sit beside fuzzy sets (sampled integration only: what a
        ``.fis`` file's zero-width triangles read as; FCL and FLL cannot hold it)."""
        crisp = [isinstance(t.mf, Singleton | Constant) for t in self.terms]
        return any(crisp) and not all(crisp) and self.defuzzifier not in WEIGHTED


def refuse_fis_only(var, fmt: str) -> None:
    """``DefinitionError`` if variable ``var`` holds what only a ``.fis`` file holds (for
    writers of format ``fmt``): singletons beside fuzzy sets (zero-width triangles) or the
    complement of a term (a NOT consequent)."""
    for t in var.terms:
        if isinstance(t.mf, Complement | Product):
            what = (
                "complement of a term (a .fis rule's NOT consequent"
                if isinstance(t.mf, Complement)
                else "pi-shape with a step side (MATLAB's pimf [a a c d]"
            )
            raise DefinitionError(
                f"variable {var.name!r}, term {t.name!r}: {fmt} has no {what}; write it to .fis)"
            )
    if isinstance(var, OutputVariable) and var.mixes_points:
        raise DefinitionError(
            f"output {var.name!r}: {fmt} cannot hold singletons beside fuzzy sets (a .fis "
            "file's zero-width triangles, sampled as MATLAB does; write it to .fis)"
        )


def _term(var, name: str) -> Term:
    for t in var.terms:
        if t.name == name:
            return t
    raise DefinitionError(
        f"variable {var.name!r} has no term {name!r} (terms: {', '.join(var.term_names)})"
    )


@dataclass(frozen=True)
class Rule:
    """``IF antecedent THEN var IS [hedge …] term [AND …] WITH weight`` (weight in [0, 1]).

    ``conclusion_hedges``: one tuple of hedge names per consequent (empty: none; ``any`` is not
    allowed). As in fuzzylite, a conclusion's hedges modify the rule's firing strength, right
    to left, and the modified strength carries on to the conclusions after it: ``then a is very
    x and b is y`` gives both ``a`` and ``b`` the strength very(w).
    """

    antecedent: Expr
    consequents: tuple[tuple[str, str], ...]
    weight: float = 1.0
    conclusion_hedges: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self):
        if not isinstance(self.antecedent, Is | Not | And | Or):
            raise DefinitionError(f"rule antecedent must be an expression, got {self.antecedent!r}")
        if depth(self.antecedent) > MAX_DEPTH:
            raise DefinitionError(f"rule condition is nested deeper than {MAX_DEPTH} levels")
        try:
            cons = tuple((str(v), str(t)) for v, t in self.consequents)
        except (TypeError, ValueError):
            raise DefinitionError(
                f"rule consequents must be (variable, term) pairs, got {self.consequents!r}"
            ) from None
        if not cons:
            raise DefinitionError(f"rule 'IF {self.antecedent}' has no consequent")
        object.__setattr__(self, "consequents", cons)
        hedges = tuple(tuple(h) for h in self.conclusion_hedges) or ((),) * len(cons)
        if len(hedges) != len(cons):
            raise DefinitionError(
                f"rule 'IF {self.antecedent}': {len(hedges)} conclusion hedge lists for "
                f"{len(cons)} consequents"
            )
        for h in (h for group in hedges for h in group):
            if h not in HEDGES or h == "any":
                valid = ", ".join(n for n in HEDGES if n != "any")
                raise DefinitionError(f"unknown conclusion hedge {h!r} (valid: {valid})")
        object.__setattr__(self, "conclusion_hedges", hedges)
        w = float(self.weight)
        if not (0.0 <= w <= 1.0):
            raise DefinitionError(f"rule '{self}': weight must be in [0, 1], got {w}")
        object.__setattr__(self, "weight", w)

    def __str__(self) -> str:
        return self.text(str(self.antecedent), " AND ")

    def text(self, condition: str, joiner: str, lower: bool = False, number=None) -> str:
        """The rule as text: ``IF condition THEN v IS [hedge …] t`` (the conclusions joined by
        ``joiner``) ``WITH weight`` unless the weight is 1; keywords in lower case if
        ``lower``, the weight written by ``number`` (default ``:g``). For the file writers."""
        if_, then_, is_, with_ = (
            ("if", "then", "is", "with") if lower else ("IF", "THEN", "IS", "WITH")
        )
        then = joiner.join(
            f"{v} {is_} {' '.join((*h, t))}"
            for (v, t), h in zip(self.consequents, self.conclusion_hedges, strict=True)
        )
        text = f"{if_} {condition} {then_} {then}"
        if self.weight == 1.0:
            return text
        return f"{text} {with_} {number(self.weight) if number else format(self.weight, 'g')}"


@dataclass(frozen=True)
class RuleActivation:
    """Which rules of a block fire, and with what strength (fuzzylite's activation methods).

    ``method``: ``"general"`` every rule; ``"first"``/``"last"`` the first/last ``rules`` rules
    in block order whose strength w > 0 and w ≥ ``threshold``; ``"highest"``/``"lowest"`` the
    ``rules`` rules of largest/smallest w > 0 (ties: earlier rule first); ``"proportional"``
    every rule with w > 0, its strength divided by the block's Σ w; ``"threshold"`` the rules
    whose w ``comparison`` ``threshold`` holds (``comparison`` one of < <= == != >= >).
    Chosen per input point; a rule not chosen concludes nothing there.
    """

    method: str = "general"
    rules: int = 1
    threshold: float = 0.0
    comparison: str = ">"

    def __post_init__(self):
        if self.method not in RULE_ACTIVATIONS:
            raise DefinitionError(
                f"unknown rule activation {self.method!r} (valid: {', '.join(RULE_ACTIVATIONS)})"
            )
        if isinstance(self.rules, bool) or not isinstance(self.rules, int) or self.rules < 0:
            raise DefinitionError(
                f"rule activation {self.method!r}: rules must be an integer ≥ 0, got {self.rules!r}"
            )
        try:
            threshold = float(self.threshold)
        except (TypeError, ValueError):
            threshold = math.nan
        if not math.isfinite(threshold):
            raise DefinitionError(
                f"rule activation {self.method!r}: threshold must be a finite number, "
                f"got {self.threshold!r}"
            )
        object.__setattr__(self, "threshold", threshold)
        if self.comparison not in COMPARISONS:
            raise DefinitionError(
                f"rule activation {self.method!r}: unknown comparison {self.comparison!r} "
                f"(valid: {' '.join(COMPARISONS)})"
            )


@dataclass(frozen=True)
class RuleBlock:
    """A set of rules sharing their operators (see the module docstring for the names) and
    their ``rule_activation`` (:class:`RuleActivation`, default: every rule fires)."""

    name: str
    rules: tuple[Rule, ...]
    and_op: str = "prod"
    or_op: str = "max"
    activation: str = "prod"
    accumulation: str = "sum"
    rule_activation: RuleActivation = RuleActivation()

    def __post_init__(self):
        check_name("rule block", self.name)
        rules = tuple(self.rules)
        for r in rules:
            if not isinstance(r, Rule):
                raise DefinitionError(f"rule block {self.name!r}: expected Rule, got {r!r}")
        object.__setattr__(self, "rules", rules)
        if not isinstance(self.rule_activation, RuleActivation):
            raise DefinitionError(
                f"rule block {self.name!r}: rule_activation must be a RuleActivation, "
                f"got {self.rule_activation!r}"
            )
        for attr, value in self.operators.items():
            if value not in OPERATORS[attr]:
                raise DefinitionError(
                    f"rule block {self.name!r}: unknown {attr} {value!r} "
                    f"(valid: {', '.join(OPERATORS[attr])})"
                )

    @property
    def operators(self) -> dict[str, str]:
        """The block's operator names by attribute: and_op, or_op, activation, accumulation."""
        return {
            "and_op": self.and_op,
            "or_op": self.or_op,
            "activation": self.activation,
            "accumulation": self.accumulation,
        }
