"""The package namespace: every submodule's public name is importable from ``fuzzyarm.fuzzy``."""

import importlib
import subprocess
import sys

import pytest

import fuzzyarm.fuzzy as fuzzy

SUBMODULES = (
    "compile conditions controller defuzzify fcl fis fit io kernels membership model plot rules"
).split()


@pytest.mark.parametrize("name", SUBMODULES)
def test_submodule_public_names_are_re_exported(name):
    module = importlib.import_module(f"fuzzyarm.fuzzy.{name}")
    for public in module.__all__:
        assert public in fuzzy.__all__, f"{name}.{public} missing from fuzzyarm.fuzzy.__all__"
        assert getattr(fuzzy, public) is getattr(module, public)


def test_text_rules_and_tables_are_in_the_namespace():
    from fuzzyarm.fuzzy import parse_rule, rule_table

    rule = parse_rule("IF e IS NB AND (v IS PS OR NOT v IS ZE) THEN u IS NB WITH 0.5")
    assert rule.weight == 0.5
    rules = rule_table("e", "v", "u", ["N", "P"], ["N", "P"], [["A", "B"], ["B", "A"]])
    assert len(rules) == 4


def test_importing_the_package_does_not_import_numba():
    code = "import sys, fuzzyarm.fuzzy; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        fuzzy.nope  # noqa: B018
