"""Membership and surface figures are written (PNG/SVG), atomically, for 1–3 inputs."""

from __future__ import annotations

import pytest

from fuzzyarm.errors import InputError
from fuzzyarm.fuzzy import (
    Controller,
    InputVariable,
    LeftShoulder,
    RightShoulder,
    RuleBlock,
    Term,
    parse_rule,
    plot_memberships,
    plot_surface,
)

PNG = b"\x89PNG\r\n\x1a\n"


def test_membership_and_surface_png(tmp_path, fikm, joint1):
    for ctl in (fikm, joint1):
        m = plot_memberships(ctl, tmp_path / f"{ctl.name}_mf.png")
        s = plot_surface(ctl, tmp_path / "sub" / f"{ctl.name}_surface.png", points=41)
        for path in (m, s):
            assert path.read_bytes().startswith(PNG)
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted(
        [
            "sub",
            "fikm_element_mf.png",
            "joint1_error_only_mf.png",
            "fikm_element_surface.png",
            "joint1_error_only_surface.png",
        ]
    )  # no temporary files left behind


def test_svg_and_three_inputs(tmp_path, fikm):
    ramp = [Term("LO", LeftShoulder(0, 1)), Term("HI", RightShoulder(0, 1))]
    z = InputVariable("z", (0, 1), ramp)
    rules = [*fikm.blocks[0].rules, parse_rule("IF z IS HI THEN dtheta IS ZE WITH 0.1")]
    ctl = Controller("three", [*fikm.inputs, z], fikm.outputs, [RuleBlock("r", rules)])
    path = plot_surface(ctl, tmp_path / "three.svg", points=21)
    assert b"<svg" in path.read_bytes()[:500]


def test_plot_errors(tmp_path, joint1):
    with pytest.raises(InputError, match="unknown output 'v'"):
        plot_surface(joint1, tmp_path / "x.png", output="v")
    with pytest.raises(InputError, match=r"\.png, \.svg or \.pdf"):
        plot_memberships(joint1, tmp_path / "x.gif")
