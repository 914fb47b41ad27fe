"""Membership and surface figures are written (PNG/SVG), atomically, for 1–3 inputs."""

from __future__ import annotations

import numpy as np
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


def test_surface_draws_the_controller_output(tmp_path, monkeypatch, joint1, fikm):
    """One input: a curve through the controller's outputs; two inputs: a heat map of them."""
    import fuzzyarm.fuzzy.plot as plot

    figures = []
    real = plot.save_figure

    def capture(fig, path, **options):
        figures.append(fig)
        return real(fig, path, **options)

    monkeypatch.setattr(plot, "save_figure", capture)
    plot_surface(joint1, tmp_path / "curve.png", points=41)
    (line,) = figures[-1].axes[0].lines
    e, u = line.get_xdata(), line.get_ydata()
    assert e.min() == joint1.inputs[0].range[0] and e.max() == joint1.inputs[0].range[1]
    np.testing.assert_allclose(u, joint1.evaluate({"e": e})["u"], rtol=0, atol=1e-15)

    plot_surface(fikm, tmp_path / "surface.svg", points=21)
    mesh = next(c for c in figures[-1].axes[0].collections if hasattr(c, "get_coordinates"))
    c, dx = np.meshgrid(*(np.linspace(*v.range, 21) for v in fikm.inputs), indexing="ij")
    expected = fikm.evaluate({"c": c, "dx": dx})["dtheta"]
    np.testing.assert_allclose(
        np.asarray(mesh.get_array()).reshape(21, 21), expected, rtol=0, atol=1e-15
    )
    assert b"<svg" in (tmp_path / "surface.svg").read_bytes()[:500]
