"""Write IEC 61131-7 FCL: ``dumps_fcl(ctl)`` (see :mod:`fuzzyarm.fuzzy.fcl` for the mapping)."""

from __future__ import annotations

import math
import re

from fuzzyarm.fuzzy.catalogue import number_text as _num
from fuzzyarm.fuzzy.catalogue import parameters, spelling
from fuzzyarm.fuzzy.conditions import And, Is, Not
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fcl_syntax import ACCU, ACT, AND, METHODS, OR
from fuzzyarm.fuzzy.formula import Function
from fuzzyarm.fuzzy.membership import Binary, Constant, Singleton
from fuzzyarm.fuzzy.model import refuse_fis_only
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["dumps_fcl"]


def _mf_text(mf) -> str:
    """FCL for term ``mf``: a point list if piecewise linear, a number if a singleton, else
    its name in the term catalogue with its parameters."""
    if getattr(mf, "piecewise_linear", False):
        return " ".join(f"({_num(x)}, {_num(y)})" for x, y in mf.points())
    if isinstance(mf, Singleton):
        return _num(mf.value)
    if isinstance(mf, Binary):  # a finite direction point: FCL numbers have no infinity
        # the next float on that side: start ± 1 is start itself beyond 2**53
        side = math.inf if mf.direction > mf.start else -math.inf
        point = math.nextafter(mf.start, side)
        if math.isinf(point):
            raise DefinitionError(f"FCL cannot write a Binary step at {mf.start} (write it to FLL)")
        mf = Binary(mf.start, point)
    if isinstance(mf, Function):  # fuzzylite's dialect
        return f"Function {mf.formula}"
    shape = spelling("fcl", mf)
    if shape is None:
        raise DefinitionError(f"FCL has no term type for {type(mf).__name__} (write it to FLL)")
    return " ".join([shape.name, *map(_num, parameters(shape, mf))])


def _term_text(hedges, term: str | None) -> str:
    """``[hedge …] term`` (fuzzylite's hedges; ``any`` alone stands for the term)."""
    return " ".join([*hedges, *([term] if term is not None else [])])


def _expr_text(expr, parent: str = "") -> str:
    """Rule condition text; keywords in lower case, which fuzzylite requires and FCL allows
    (hedges and outputs read by a condition in fuzzylite's dialect)."""
    if isinstance(expr, Is):
        return f"{expr.variable} is {_term_text(expr.hedges, expr.term)}"
    if isinstance(expr, Not):
        if isinstance(expr.arg, Is):
            return f"{expr.arg.variable} is not {_term_text(expr.arg.hedges, expr.arg.term)}"
        if isinstance(expr.arg, Not):  # NOT binds tightest: no parentheses, no extra nesting
            return f"not {_expr_text(expr.arg)}"
        return f"not ({_expr_text(expr.arg)})"
    op = "and" if isinstance(expr, And) else "or"
    text = f" {op} ".join(_expr_text(a, op) for a in expr.args)
    return f"({text})" if parent else text


_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_RESERVED = set(  # FCL keywords
    "IF THEN IS NOT AND OR WITH RULE TERM RANGE METHOD DEFAULT ACCU ACT NC END_VAR END_FUZZIFY"
    " END_DEFUZZIFY END_RULEBLOCK END_FUNCTION_BLOCK VAR_INPUT VAR_OUTPUT FUZZIFY DEFUZZIFY"
    " RULEBLOCK".split()
)


def _check_identifiers(ctl: Controller) -> None:
    for kind, name in ctl.names():
        if not _IDENTIFIER.match(name) or name.upper() in _RESERVED:
            raise DefinitionError(
                f"{kind} name {name!r} cannot be written to FCL: names must be identifiers "
                "(letters, digits, '_'; not starting with a digit) and not FCL keywords"
            )


def _key(table: dict[str, str], value: str) -> str:
    return next(k for k, v in table.items() if v == value)


def _check_fcl(ctl: Controller) -> None:
    """``DefinitionError`` naming the first feature of ``ctl`` that FCL cannot hold."""
    for var in ctl.inputs + ctl.outputs:
        refuse_fis_only(var, "FCL")
    for block in ctl.blocks:
        if block.rule_activation.method != "general":
            raise DefinitionError(
                f"rule block {block.name!r}: FCL has no rule activation "
                f"{block.rule_activation.method!r} (write it to FLL)"
            )
        tables = {"and_op": AND, "or_op": OR, "activation": ACT, "accumulation": ACCU}
        for attr, value in block.operators.items():
            if value not in tables[attr].values():
                raise DefinitionError(
                    f"rule block {block.name!r}: FCL has no {attr} {value!r} "
                    f"(valid: {', '.join(tables[attr].values())}; write it to FLL)"
                )
    for var in ctl.outputs:
        if var.defuzzifier not in (*METHODS.values(), "tsk"):
            raise DefinitionError(
                f"output {var.name!r}: FCL has no defuzzifier {var.defuzzifier!r} (write it to FLL)"
            )
        if var.lock_range:
            raise DefinitionError(
                f"output {var.name!r}: FCL cannot hold lock_range (write it to FLL)"
            )


def dumps_fcl(ctl: Controller) -> str:
    """Write ``ctl`` as FCL text (one FUNCTION_BLOCK) that ``loads_fcl`` reads back equal.

    One statement per line (as line-based readers such as fuzzylite's need), ``ACCU`` in the
    rule block as the standard has it. ``DefinitionError`` if a name is not an FCL identifier.
    """
    _check_identifiers(ctl)
    _check_fcl(ctl)
    out = [f"FUNCTION_BLOCK {ctl.name}", ""]
    for section, variables in (("VAR_INPUT", ctl.inputs), ("VAR_OUTPUT", ctl.outputs)):
        out.append(section)
        out += [f"    {v.name} : REAL;" for v in variables]
        out += ["END_VAR", ""]
    for var in ctl.inputs:
        out.append(f"FUZZIFY {var.name}")
        out.append(f"    RANGE := ({_num(var.range[0])} .. {_num(var.range[1])});")
        out += [f"    TERM {t.name} := {_mf_text(t.mf)};" for t in var.terms]
        out += ["END_FUZZIFY", ""]
    for var in ctl.outputs:
        out.append(f"DEFUZZIFY {var.name}")
        out.append(f"    RANGE := ({_num(var.range[0])} .. {_num(var.range[1])});")
        for t in var.terms:  # a Constant outside TSK is FCL's singleton (a number)
            crisp = var.defuzzifier not in ("tsk", "ws") and isinstance(t.mf, Constant)
            mf = Singleton(t.mf.value) if crisp else t.mf
            out.append(f"    TERM {t.name} := {_mf_text(mf)};")
        method = "wa" if var.defuzzifier == "tsk" else var.defuzzifier
        out.append(f"    METHOD : {_key(METHODS, method)};")
        if not var.lock_previous:
            default = _num(var.default)
        else:
            default = "NC" if math.isnan(var.default) else f"{_num(var.default)} | NC"
        out.append(f"    DEFAULT := {default};")
        out += ["END_DEFUZZIFY", ""]
    for block in ctl.blocks:
        out.append(f"RULEBLOCK {block.name}")
        out.append(f"    AND : {_key(AND, block.and_op)};")
        out.append(f"    OR : {_key(OR, block.or_op)};")
        out.append(f"    ACT : {_key(ACT, block.activation)};")
        out.append(f"    ACCU : {_key(ACCU, block.accumulation)};")
        for i, rule in enumerate(block.rules, start=1):
            text = rule.text(_expr_text(rule.antecedent), ", ", lower=True, number=_num)
            out.append(f"    RULE {i} : {text};")
        out += ["END_RULEBLOCK", ""]
    out.append("END_FUNCTION_BLOCK")
    return "\n".join(out) + "\n"
