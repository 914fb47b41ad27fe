"""Membership and surface figures are written (PNG/SVG), atomically, for 1–3 inputs."""

from __future__ import annotations

import numpy as np
import pytest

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
from fuzzyarm.infra.errors import InputError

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


CATALOGUE = [
    "Arc 0 1", "Bell 0.5 0.2 2", "Binary 0.5 inf", "Concave 0.4 0.6", "Cosine 0.5 0.4",
    "Discrete 0 0 0.5 1 1 0", "Function max(0, 1 - abs(x - 0.5) * 2)", "Gaussian 0.5 0.2",
    "GaussianProduct 0.3 0.1 0.6 0.1", "PiShape 0 0.3 0.6 1", "Ramp 1 0", "Rectangle 0.2 0.8",
    "SemiEllipse 0 1", "Sigmoid 0.5 10", "SigmoidDifference 0.2 20 20 0.8",
    "SigmoidProduct 0.2 20 -20 0.8", "Spike 0.5 1", "SShape 0 1", "Trapezoid 0 0.2 0.8 1",
    "Triangle 0 0.5 1", "ZShape 0 1",
]  # fmt: skip


def test_every_catalogue_term_is_drawn(tmp_path, monkeypatch):
    """One input with each membership term of the catalogue, a TSK output with Constant,
    Linear and Function consequents: every membership curve is drawn with its values, the
    constant as a stem, the two functions of the inputs named; the PNG decodes."""
    import matplotlib.image

    from fuzzyarm.fuzzy import loads_fll
    from fuzzyarm.fuzzy import plot as plot_module

    body = "".join(f"  term: {t.split()[0]} {t}\n" for t in CATALOGUE)
    ctl = loads_fll(
        "Engine: catalogue\nInputVariable: x\n  range: 0 1\n" + body
        + "OutputVariable: y\n  range: 0 1\n  defuzzifier: WeightedAverage TakagiSugeno\n"
        + "  term: c Constant 0.2\n  term: l Linear 0.5 0.1\n  term: f Function 0.3 + x / 2\n"
        + "RuleBlock: r\n"
        + "".join(f"  rule: if x is {t.split()[0]} then y is {'clf'[i % 3]}\n"
                  for i, t in enumerate(CATALOGUE))
    )  # fmt: skip
    seen = {}
    save = plot_module.save_figure

    def spy(fig, path, **kw):
        seen["axes"] = fig.axes
        return save(fig, path, **kw)

    monkeypatch.setattr(plot_module, "save_figure", spy)
    path = plot_memberships(ctl, tmp_path / "catalogue.png")
    x_axis, y_axis = seen["axes"][:2]
    curves = {line.get_label(): line for line in x_axis.get_lines()}
    assert sorted(curves) == sorted(t.split()[0] for t in CATALOGUE)
    for term in ctl.inputs[0].terms:
        xs, ys = curves[term.name].get_data()
        np.testing.assert_allclose(ys, term.mf(np.asarray(xs)), err_msg=term.name)
        assert np.ptp(ys) > 0.5, term.name  # a visible shape, not a flat line
    assert [line.get_xdata()[0] for line in y_axis.get_lines()] == [0.2]  # the constant's dot
    assert any("l, f" in text.get_text() for text in y_axis.texts)
    image = matplotlib.image.imread(path)
    assert path.read_bytes().startswith(PNG) and image.shape[0] > 400
    assert image[..., :3].std() > 0.05  # not blank
    assert plot_surface(ctl, tmp_path / "surface.png", points=41).read_bytes().startswith(PNG)
