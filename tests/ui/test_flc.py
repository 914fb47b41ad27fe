"""The workbench's FLC logic without a browser: the values are `flc eval`'s and the engine's."""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.fuzzy import load
from fuzzyarm.infra.errors import DefinitionError, FuzzyarmError, InputError, ParseError
from fuzzyarm.infra.shipped import controller
from fuzzyarm.ui import flc


def cli_json(argv: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return json.loads(out.getvalue())


@pytest.mark.parametrize("name", flc.SHIPPED)
def test_outputs_are_those_of_flc_eval(name):
    ctl = flc.load_shipped(name)
    rng = np.random.default_rng(3)
    for _ in range(3):
        point = {v.name: float(rng.uniform(*v.range)) for v in ctl.inputs}
        ev = flc.evaluate(ctl, point)
        argv = ["flc", "eval", name, "--json"]
        argv += [f"--input={n}={v!r}" for n, v in point.items()]
        assert ev.outputs == cli_json(argv)
        assert ev.degrees is not None and len(ev.degrees) == len(flc.rule_lines(ctl))
        assert all(0 < d <= 1 for _, d in ev.fired())


def test_fired_rules_and_degrees():
    ctl = flc.load_shipped("joint1_error_only")
    ev = flc.evaluate(ctl, {"e": 0.0})
    (k, degree), = ev.fired()
    assert degree == 1.0 and "ZE" in flc.rule_lines(ctl)[k]
    peaks = [float(flc.term_text(t.mf).split()[1]) for t in ctl.inputs[0].terms[3:5]]
    pair = flc.evaluate(ctl, {"e": 0.3 * peaks[0] + 0.7 * peaks[1]})
    assert len(pair.fired()) == 2
    assert sum(d for _, d in pair.fired()) == pytest.approx(1.0)


def test_term_curves_include_singletons_and_corners():
    ctl = flc.load_shipped("fikm_element")
    x, curves = flc.term_curves(ctl.outputs[0])
    for term in ctl.outputs[0].terms:
        assert curves[term.name].max() == 1.0  # every spike is drawn
    x, curves = flc.term_curves(ctl.inputs[0])
    assert set(curves) == set(ctl.inputs[0].term_names)
    assert x[0] == ctl.inputs[0].range[0] and x[-1] == ctl.inputs[0].range[1]


def test_editing_a_term_changes_the_surface_and_keeps_the_old_controller():
    ctl = flc.load_shipped("fikm_element")
    var, term = ctl.inputs[0], ctl.inputs[0].terms[1]
    assert flc.term_kind(term.mf).startswith("Triangle")
    before = flc.surface(ctl, "c", "dx", "dtheta", {}, 21)[2]
    edited = flc.with_term(ctl, var.name, term.name, "-0.9 -0.6 -0.2")
    after = flc.surface(edited, "c", "dx", "dtheta", {}, 21)[2]
    assert after.shape == (21, 21) and not np.allclose(before, after)
    assert ctl.inputs[0].terms[1] == term  # the original is untouched
    for bad in ("1 2", "3 2 1", "a b c", "nan 0 1"):
        with pytest.raises((InputError, DefinitionError)):
            flc.with_term(ctl, var.name, term.name, bad)
    with pytest.raises(DefinitionError):
        flc.with_term(ctl, var.name, "nosuch", "1 2 3")


def test_editing_rules():
    ctl = flc.load_shipped("amplification")
    count = len(ctl.rules)
    text = flc.rule_lines(ctl)[0]
    weighted = flc.with_rule(ctl, 0, text + " WITH 0.5")
    assert weighted.rules[0].weight == 0.5 and len(weighted.rules) == count
    assert len(flc.with_rule(ctl, 0, "").rules) == count - 1
    appended = flc.with_rule(ctl, count, text)
    assert len(appended.rules) == count + 1 and str(appended.rules[-1]) == text
    with pytest.raises(ParseError):
        flc.with_rule(ctl, 0, "IF nonsense")
    with pytest.raises(DefinitionError):
        flc.with_rule(ctl, 0, "IF error IS NOSUCH THEN rho IS S")
    with pytest.raises(InputError):
        flc.with_rule(ctl, count + 1, text)


@pytest.mark.parametrize("suffix", list(flc.FORMATS))
def test_saved_text_reads_back_as_the_same_controller(tmp_path, suffix):
    ctl = flc.load_shipped("fikm_element")
    edited = flc.with_term(ctl, "c", ctl.inputs[0].terms[1].name, "-0.9 -0.6 -0.2")
    text = flc.dumps(edited, suffix)
    (tmp_path / f"c{suffix}").write_text(text)
    back = load(tmp_path / f"c{suffix}")
    upload = flc.load_upload(f"c{suffix}", text.encode())
    grid = {"c": np.linspace(-1, 1, 17), "dx": np.linspace(-0.08, 0.08, 17)}
    for other in (back, upload):
        np.testing.assert_allclose(other.evaluate(grid)["dtheta"],
                                   edited.evaluate(grid)["dtheta"], atol=1e-12)


def test_malformed_uploads_are_refused():
    good = controller("speed").read_bytes()
    cases = [("c.fcl", good[: len(good) // 2]), ("c.fis", b"[System]\nName='x"),
             ("c.fll", b"Engine: x\nInputVariable"), ("c.fcl", b"\xff\xfe\x00\x01"),
             ("c.txt", good), ("c.fcl", b""), ("c.fcl", b" " * (flc.MAX_TEXT_UPLOAD + 1))]
    for name, content in cases:
        with pytest.raises(FuzzyarmError):
            flc.load_upload(name, content)
    with pytest.raises(InputError):
        flc.dumps(flc.load_shipped("speed"), ".txt")


def test_compile_summary_is_flc_compile_json():
    ctl = flc.load_shipped("friction/error_velocity")
    info = flc.compile_summary(ctl, 51)
    assert info == cli_json(["flc", "compile", "friction/error_velocity", "--resolution", "51",
                             "--json"])
    with pytest.raises(InputError):
        flc.compile_summary(ctl, 1)


def test_surfaces_and_their_picture():
    ctl = flc.load_shipped("friction/pd_tuning")
    xs, ys, values = flc.surface(ctl, "ae", "vn", "kp", {}, 11)
    assert values.shape == (11, 11) and np.isfinite(values).all()
    picture = flc.surface_image(xs, ys, values, "ae", "vn", "kp")
    assert picture.ndim == 3 and picture.shape[2] == 3 and picture.std() > 10
    xs, ys, curve = flc.surface(ctl, "ae", None, "r", {"vn": 1.0})
    assert ys is None and curve.shape == xs.shape
    with pytest.raises(InputError):
        flc.surface(ctl, "ae", "ae", "kp", {})
    with pytest.raises(InputError):
        flc.surface(ctl, "ae", "vn", "nosuch", {})
