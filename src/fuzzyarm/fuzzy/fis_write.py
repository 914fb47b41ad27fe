"""Write MATLAB ``.fis`` files: ``dumps_fis(ctl)`` (see :mod:`fuzzyarm.fuzzy.fis` for the
mapping).

The writer keeps to what MATLAB reads: MATLAB's membership-function and method names (no
fuzzylite extension), Mamdani or Sugeno systems, one AND/OR list per rule. A singleton input
(or Mamdani output) term is a zero-width ``trimf [a a a]``, a ``Complement`` of another term of
the same output a negative index in the rules, a weighted-sum output ``wtsum``. What a ``.fis``
file cannot hold is refused with the reason (``DefinitionError``), and nothing is written.
"""

from __future__ import annotations

import numpy as np

from fuzzyarm.fuzzy.catalogue import number_text as _num
from fuzzyarm.fuzzy.conditions import And, Is, Not, Or
from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fis_terms import MAMDANI_DEFUZZ, MATLAB_METHODS, fis_spec, read_term
from fuzzyarm.fuzzy.membership import (
    Complement,
    Constant,
    Linear,
    MembershipFunction,
    Singleton,
)
from fuzzyarm.fuzzy.model import OutputVariable, Rule, RuleBlock
from fuzzyarm.infra.errors import DefinitionError

__all__ = ["dumps_fis"]


def _vec(values) -> str:
    return "[" + " ".join(_num(v) for v in values) + "]"


def _negated(var, term) -> bool:
    """``term`` is the complement of another term of output ``var``: a negative rule index."""
    return (
        isinstance(var, OutputVariable)
        and isinstance(term.mf, Complement)
        and any(t.mf == term.mf.base for t in var.terms)
    )


def _listed(var) -> list:
    """The terms of ``var`` a .fis file lists (a complement of another term of an output is a
    negative rule index instead)."""
    return [t for t in var.terms if not _negated(var, t)]


def _indices(var) -> dict[str, int]:
    """Rule index of every term of ``var`` (negative: the complement of that term)."""
    listed = _listed(var)
    out = {t.name: k for k, t in enumerate(listed, start=1)}
    for t in var.terms:
        if _negated(var, t):
            out[t.name] = -next(k for k, b in enumerate(listed, 1) if b.mf == t.mf.base)
    return out


def _mf_fis(var, term, sugeno: bool) -> tuple[str, list[float]]:
    """The .fis type and parameters of ``term``, checked to read back to the same degrees on
    the variable's range (``DefinitionError`` if the format cannot hold the term)."""
    output = isinstance(var, OutputVariable)
    mf_type, params = fis_spec(var, term, point_set=not (output and sugeno))
    where = f"variable {var.name!r}, term {term.name!r}"
    try:
        back = read_term(mf_type, params)
    except DefinitionError as exc:
        raise DefinitionError(
            f"{where}: {type(term.mf).__name__} becomes {mf_type} {_vec(params)} in .fis, which "
            f"is not valid there ({exc})"
        ) from None
    if isinstance(term.mf, MembershipFunction) and isinstance(back, MembershipFunction):
        lo, hi = var.range
        xs = np.linspace(lo, hi, 257)
        if term.mf.piecewise_linear:
            xs = np.concatenate([xs, [x for x, _ in term.mf.points() if lo <= x <= hi]])
        if not np.allclose(term.mf.degrees(xs), back.degrees(xs), rtol=0.0, atol=1e-12):
            raise DefinitionError(
                f"{where}: {type(term.mf).__name__} has no .fis equivalent on the range "
                f"[{_num(lo)}, {_num(hi)}] ({mf_type} {_vec(params)} differs)"
            )
    return mf_type, params


def _system_kind(ctl: Controller) -> str:
    methods = {v.defuzzifier for v in ctl.outputs}
    if methods <= {"wa", "tsk", "ws"}:
        for var in ctl.outputs:
            for t in var.terms:
                if not isinstance(t.mf, Singleton | Constant | Linear):
                    raise DefinitionError(
                        f"output {var.name!r}, term {t.name!r}: a weighted average of fuzzy "
                        "sets has no .fis equivalent (Sugeno outputs need constants)"
                    )
        if "ws" in methods and methods != {"ws"}:
            raise DefinitionError(
                "outputs use both the weighted sum and the weighted average; a .fis file has one "
                "DefuzzMethod (wtsum or wtaver)"
            )
        return "sugeno"
    for var in ctl.outputs:
        for t in var.terms:
            if isinstance(t.mf, Constant | Linear) or (
                isinstance(t.mf, Singleton) and all(isinstance(u.mf, Singleton) for u in var.terms)
            ):
                raise DefinitionError(
                    f"output {var.name!r}, term {t.name!r}: Mamdani .fis outputs need fuzzy "
                    f"sets, not singletons (defuzzifier {var.defuzzifier!r})"
                )
    if len(methods) > 1:
        raise DefinitionError(
            f"outputs use different defuzzifiers ({', '.join(sorted(methods))}); "
            "a .fis file has one DefuzzMethod"
        )
    return "mamdani"


def _check_sugeno_accumulation(block: RuleBlock) -> None:
    """MATLAB Sugeno systems sum over rules; other accumulations agree only if no output term
    is concluded by two rules (then each term's degree is that one rule's degree)."""
    if block.accumulation == "sum":
        return
    seen = set()
    for rule in block.rules:
        for pair in rule.consequents:
            if pair in seen:
                raise DefinitionError(
                    f"rule block {block.name!r}: accumulation {block.accumulation!r} with "
                    f"term {pair[1]!r} of {pair[0]!r} concluded by several rules has no .fis "
                    "equivalent (MATLAB Sugeno systems sum over rules; use accumulation 'sum')"
                )
            seen.add(pair)


def _literal(expr, index: dict) -> tuple[str, int]:
    negated = isinstance(expr, Not)
    atom = expr.arg if negated else expr
    if not isinstance(atom, Is) or atom.hedges:
        raise DefinitionError("only 'v IS t' and 'v IS NOT t' conditions fit a .fis rule")
    if atom.variable not in index:
        raise DefinitionError(f"a .fis rule cannot read output {atom.variable!r} (chained)")
    k = index[atom.variable][atom.term]
    return atom.variable, -k if negated else k


def _rule_line(rule: Rule, ctl: Controller) -> str:
    inputs = {v.name: {t: k for k, t in enumerate(v.term_names, 1)} for v in ctl.inputs}
    outputs = {v.name: _indices(v) for v in ctl.outputs}
    expr = rule.antecedent
    connective = 2 if isinstance(expr, Or) else 1
    try:
        parts = expr.args if isinstance(expr, And | Or) else (expr,)
        literals = [_literal(p, inputs) for p in parts]
    except DefinitionError as exc:
        raise DefinitionError(f"rule '{rule}': {exc} (one AND or OR list of them)") from None
    ante = dict.fromkeys(ctl.input_names, 0)
    for var, k in literals:
        if ante[var]:
            raise DefinitionError(f"rule '{rule}': {var!r} appears twice; a .fis rule allows once")
        ante[var] = k
    cons = dict.fromkeys(ctl.output_names, 0)
    for var, term in rule.consequents:
        if cons[var]:
            raise DefinitionError(f"rule '{rule}': {var!r} is concluded twice")
        cons[var] = outputs[var][term]
    left = " ".join(str(k) for k in ante.values())
    right = " ".join(str(k) for k in cons.values())
    return f"{left}, {right} ({_num(rule.weight)}) : {connective}"


def _check_fis(ctl: Controller) -> None:
    """``DefinitionError`` naming the first feature of ``ctl`` that a .fis file cannot hold
    (besides those the writer checks as it goes)."""
    for block in ctl.blocks:
        if block.rule_activation.method != "general":
            raise DefinitionError(
                f"rule block {block.name!r}: a .fis file has no rule activation "
                f"{block.rule_activation.method!r} (write it to FLL)"
            )
        for attr, what in (("and_op", "AND operator"), ("or_op", "OR operator"),
                           ("activation", "implication")):  # fmt: skip
            if block.operators[attr] not in MATLAB_METHODS:
                raise DefinitionError(
                    f"{what} {block.operators[attr]!r} has no .fis equivalent (write it to FLL)"
                )
        for rule in block.rules:
            if any(rule.conclusion_hedges):
                raise DefinitionError(f"rule '{rule}': a .fis rule has no hedges in conclusions")
    for var in ctl.outputs:
        if var.defuzzifier not in (*MAMDANI_DEFUZZ.values(), "wa", "tsk", "ws"):
            raise DefinitionError(
                f"output {var.name!r}: defuzzifier {var.defuzzifier!r} has no .fis equivalent"
            )
        if var.lock_previous or var.lock_range:
            what = "lock_previous" if var.lock_previous else "lock_range"
            raise DefinitionError(f"output {var.name!r}: a .fis file cannot hold {what}")
        if var.range[0] == var.range[1]:
            raise DefinitionError(
                f"output {var.name!r}: a .fis Range needs lo < hi, got a point "
                f"({var.range[0]}); write it to FCL or FLL"
            )


def dumps_fis(ctl: Controller) -> str:
    """Write ``ctl`` as MATLAB ``.fis`` text; ``DefinitionError`` if the format cannot hold it."""
    _check_fis(ctl)
    variables = ctl.inputs + ctl.outputs
    for item in (ctl, *variables, *(t for v in variables for t in v.terms)):
        if "'" in item.name:
            raise DefinitionError(f"name {item.name!r} cannot be written to .fis (quote in it)")
    kind = _system_kind(ctl)
    if len({(b.and_op, b.or_op, b.activation, b.accumulation) for b in ctl.blocks}) > 1:
        raise DefinitionError("rule blocks with different operators do not fit one .fis file")
    block = ctl.blocks[0] if ctl.blocks else RuleBlock("rules", ())
    rules = ctl.rules
    if kind == "sugeno":
        _check_sugeno_accumulation(RuleBlock(block.name, rules, accumulation=block.accumulation))
        agg = "sum"
        defuzz = "wtsum" if ctl.outputs[0].defuzzifier == "ws" else "wtaver"
    else:
        if block.accumulation not in MATLAB_METHODS[2:]:
            raise DefinitionError(f"accumulation {block.accumulation!r} has no .fis equivalent")
        agg = block.accumulation
        defuzz = next(k for k, v in MAMDANI_DEFUZZ.items() if v == ctl.outputs[0].defuzzifier)
    out = [
        "[System]",
        f"Name='{ctl.name}'",
        f"Type='{kind}'",
        "Version=2.0",
        f"NumInputs={len(ctl.inputs)}",
        f"NumOutputs={len(ctl.outputs)}",
        f"NumRules={len(rules)}",
        f"AndMethod='{block.and_op}'",
        f"OrMethod='{block.or_op}'",
        f"ImpMethod='{block.activation}'",
        f"AggMethod='{agg}'",
        f"DefuzzMethod='{defuzz}'",
    ]
    for label, group in (("Input", ctl.inputs), ("Output", ctl.outputs)):
        for i, var in enumerate(group, start=1):
            listed = _listed(var)
            out += ["", f"[{label}{i}]", f"Name='{var.name}'", f"Range={_vec(var.range)}"]
            out.append(f"NumMFs={len(listed)}")
            for k, term in enumerate(listed, start=1):
                mf_type, params = _mf_fis(var, term, kind == "sugeno")
                out.append(f"MF{k}='{term.name}':'{mf_type}',{_vec(params)}")
            if label == "Output" and var.default != (var.range[0] + var.range[1]) / 2.0:
                out.append(f"Default={_num(var.default)}")
    out += ["", "[Rules]"]
    out += [_rule_line(rule, ctl) for rule in rules]
    return "\n".join(out) + "\n"
