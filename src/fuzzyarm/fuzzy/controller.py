"""The ``Controller``: a whole fuzzy logic controller, checked as a whole, and its facade.

A :class:`Controller` holds inputs, outputs and rule blocks (the definitions of
:mod:`fuzzyarm.fuzzy.model`), checks that the rules name existing variables and terms, and is
what callers evaluate and compile: ``evaluate`` goes through its :class:`~fuzzyarm.fuzzy.plan.Plan`
(built once, on first use), ``compile`` through :mod:`fuzzyarm.fuzzy.compile`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from fuzzyarm.fuzzy.compile import CompiledController, compile_controller
from fuzzyarm.fuzzy.conditions import atoms
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Linear
from fuzzyarm.fuzzy.model import (
    WEIGHTED,
    InputVariable,
    OutputVariable,
    Rule,
    RuleBlock,
    check_name,
)
from fuzzyarm.fuzzy.plan import Plan
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["Controller"]

OUT_OF_RANGE = ("clamp", "raise", "extend")
DIAGNOSTICS = ("none", "warning")


@dataclass(frozen=True)
class Controller:
    """A fuzzy logic controller: inputs, outputs and rule blocks.

    ``out_of_range``: ``"clamp"`` (inputs are clamped to their range), ``"raise"``
    (``InputError``) or ``"extend"`` (evaluated as they are). NaN/inf inputs always raise
    ``InputError``. ``diagnostics``: ``"warning"`` issues an ``EvaluationWarning`` when an input
    leaves its range or no rule fires for an output (its default is used), as MATLAB's
    ``evalfis`` does; ``"none"`` (the default) is silent.
    """

    name: str
    inputs: tuple[InputVariable, ...]
    outputs: tuple[OutputVariable, ...]
    blocks: tuple[RuleBlock, ...]
    out_of_range: str = "clamp"
    diagnostics: str = "none"
    _plan: Any = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        check_name("controller", self.name)
        for attr, cls in (
            ("inputs", InputVariable),
            ("outputs", OutputVariable),
            ("blocks", RuleBlock),
        ):
            items = tuple(getattr(self, attr))
            for it in items:
                if not isinstance(it, cls):
                    raise DefinitionError(f"{attr} must be {cls.__name__} objects, got {it!r}")
            object.__setattr__(self, attr, items)
        if not self.inputs or not self.outputs:
            raise DefinitionError(f"controller {self.name!r} needs at least one input and output")
        names = [v.name for v in self.inputs + self.outputs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise DefinitionError(f"controller {self.name!r}: duplicate variable {dup[0]!r}")
        for attr, valid in (("out_of_range", OUT_OF_RANGE), ("diagnostics", DIAGNOSTICS)):
            if getattr(self, attr) not in valid:
                raise DefinitionError(
                    f"{attr} must be one of {', '.join(valid)}, got {getattr(self, attr)!r}"
                )
        self._check_rules()

    def _check_rules(self) -> None:
        ins = {v.name: v for v in self.inputs}
        outs = {v.name: v for v in self.outputs}
        accumulation: dict[str, str] = {}
        activation: dict[str, str] = {}
        for block in self.blocks:
            for i, rule in enumerate(block.rules, start=1):
                where = f"rule {i} of block {block.name!r} ({rule})"
                for atom in atoms(rule.antecedent):
                    var = ins.get(atom.variable) or outs.get(atom.variable)
                    if var is None:
                        raise DefinitionError(
                            f"{where}: unknown input variable {atom.variable!r} "
                            f"(inputs: {', '.join(ins)}; outputs: {', '.join(outs)})"
                        )
                    if atom.term is not None and atom.term not in var.term_names:
                        raise DefinitionError(f"{where}: {_unknown_term(var, atom.term)}")
                for vname, tname in rule.consequents:
                    var = outs.get(vname)
                    if var is None:
                        raise DefinitionError(
                            f"{where}: unknown output variable {vname!r} "
                            f"(outputs: {', '.join(outs)})"
                        )
                    if tname not in var.term_names:
                        raise DefinitionError(f"{where}: {_unknown_term(var, tname)}")
                    for kind, seen, value in (
                        ("accumulated", accumulation, block.accumulation),
                        ("activated", activation, block.activation),
                    ):
                        previous = seen.setdefault(vname, value)
                        if previous != value:
                            raise DefinitionError(
                                f"output {vname!r} is {kind} with both {previous!r} and "
                                f"{value!r} (block {block.name!r})"
                            )
        names = set(ins) | set(outs)
        for var in self.outputs:
            for t in var.terms:
                if isinstance(t.mf, Linear) and len(t.mf.coefficients) != len(self.inputs):
                    raise DefinitionError(
                        f"variable {var.name!r}, term {t.name!r}: linear consequent has "
                        f"{len(t.mf.coefficients)} coefficients for {len(self.inputs)} inputs"
                    )
                weighted = var.defuzzifier in WEIGHTED
                if isinstance(t.mf, Function) and weighted and not t.mf.names <= names:
                    raise DefinitionError(
                        f"variable {var.name!r}, term {t.name!r}: function reads unknown "
                        f"variable {sorted(t.mf.names - names)[0]!r}"
                    )

    @property
    def input_names(self) -> tuple[str, ...]:
        """Input names in controller order (the order of grids, kernels and positional calls)."""
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        """Output names in controller order."""
        return tuple(v.name for v in self.outputs)

    @property
    def rules(self) -> tuple[Rule, ...]:
        """All rules of all blocks, in order."""
        return tuple(r for b in self.blocks for r in b.rules)

    def names(self) -> list[tuple[str, str]]:
        """Every name the controller defines, with what it names: ``("controller", n)``,
        ``("rule block", n)`` …, ``("variable", n)``, ``("term of 'v'", n)``."""
        names = [("controller", self.name)] + [("rule block", b.name) for b in self.blocks]
        for var in self.inputs + self.outputs:
            names.append(("variable", var.name))
            names += [(f"term of {var.name!r}", t.name) for t in var.terms]
        return names

    def variable(self, name: str) -> InputVariable | OutputVariable:
        """The input or output variable called ``name``."""
        for v in self.inputs + self.outputs:
            if v.name == name:
                return v
        raise DefinitionError(
            f"controller {self.name!r} has no variable {name!r} "
            f"(variables: {', '.join(self.input_names + self.output_names)})"
        )

    def plan(self) -> Plan:
        """The precomputed evaluation plan (built once, on first use)."""
        if self._plan is None:
            object.__setattr__(self, "_plan", Plan(self))
        return self._plan

    def evaluate(self, inputs: Mapping[str, Any]) -> dict[str, Any]:
        """Crisp outputs for ``inputs`` {name: value or array} (units of each variable).

        Scalars give floats, arrays give ndarrays of the broadcast shape.
        """
        return self.plan().evaluate(inputs)

    def compile(self, resolution: int = 201, check_points: int = 20000) -> CompiledController:
        """A fast ``CompiledController`` (exact multilinear, or a lookup table).

        See :func:`fuzzyarm.fuzzy.compile.compile_controller`.
        """
        return compile_controller(self, resolution=resolution, check_points=check_points)


def _unknown_term(var, term: str) -> str:
    return f"variable {var.name!r} has no term {term!r} (terms: {', '.join(var.term_names)})"
