"""The report's friction variants: the alternative output set, the FLC added to PID, per-joint
membership functions from the command line and Figure 9's symmetric breakpoints."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.friction.controllers import (
    ControllerConfig,
    JointController,
    fuzzy_tables,
    symmetric_text,
)
from fuzzyarm.infra import shipped
from fuzzyarm.infra.errors import InputError

ALT = "joint1_error_only_alt"


def test_alternative_output_set_is_shipped_with_singletons_half_to_one():
    from fuzzyarm.fuzzy import load

    ctl = load(shipped.controller(ALT))
    assert ctl.evaluate({"e": 0.0026})["u"] == pytest.approx(0.5)
    assert ctl.evaluate({"e": 0.0175})["u"] == pytest.approx(0.75)
    assert ctl.evaluate({"e": -0.0025})["u"] == pytest.approx(-0.5)
    assert ctl.evaluate({"e": 0.2})["u"] == pytest.approx(1.0)
    assert ctl.evaluate({"e": 0.001})["u"] == pytest.approx(0.5 * 0.001 / 0.0026)
    by_name = fuzzy_tables("fuzzy-e", ALT)  # a shipped name where a file is expected
    assert np.interp(0.0026, by_name.grid0, by_name.tables[0, :, 0]) == pytest.approx(0.5)


def test_fuzzy_pid_is_error_only_plus_an_integral():
    gains = {"kp": 200.0, "kd": 30.0, "k_scale": 0.1}
    fe = JointController(ControllerConfig("fuzzy-e", gains, k_fuzzy=45.0))
    fp = JointController(ControllerConfig("fuzzy-pid", {**gains, "ki": 500.0}, k_fuzzy=45.0))
    dt, integral = 0.002, 0.0
    for e in (0.01, 0.003, -0.002):
        integral += e * dt
        assert fp.step(e, 0.01, 0.02, 0.1, dt) == pytest.approx(
            fe.step(e, 0.01, 0.02, 0.1, dt) + 500.0 * integral, rel=1e-12)
    fp.reset()
    assert fp.state[0] == 0.0


def test_fuzzy_pid_is_in_every_committed_tuning_with_k_held_in_the_report_sets():
    from fuzzyarm.friction.params import PARAM_SETS
    from fuzzyarm.plants.gains import load_tuned

    for params in PARAM_SETS.values():
        entries = load_tuned(params.tuned)["controllers"]["fuzzy-pid"]
        assert len(entries) == 3 and all(set(e["gains"]) == {"kp", "kd", "ki", "k_scale"}
                                         for e in entries)
        assert all(e["evaluations"] == 48 for e in entries)
        if params.name != "default":
            assert all(e["gains"]["k_scale"] == 1.0 for e in entries)
    with pytest.raises(Exception, match="LEGIBLE"):
        from fuzzyarm.friction.params import ParamSet

        ParamSet("x", "", shipped.TUNED).check("fuzzy-pid")


def test_fuzzy_pid_claim_compares_steady_state_with_error_only():
    from fuzzyarm.experiments.friction.verdicts import claims

    def rows(controller, ss):
        return [{"controller": controller, "duration": d, "joint": j, "direction": s,
                 "steady_state_error_deg": ss, "steady_rms_deg": ss, "dynamic_error": 1.0,
                 "max_error_deg": 0.5, "hunting": False, "torque_ripple": 0.1,
                 "hunting_amplitude_deg": 0.0, "slips": 0, "effort": 1.0, "chattering": 0.0}
                for d in (5.0, 10.0) for j in (1, 2, 3) for s in ("N1->N2", "N2->N1")]

    base = [r for c in ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee",
                        "fuzzy-tune") for r in rows(c, 0.2)]
    sweep = [{**r, "sample": 0} for r in base if r["duration"] == 5.0]
    for ss, verdict in ((0.4, True), (0.1, False)):
        (claim,) = [c for c in claims(base + rows("fuzzy-pid", ss), sweep, [])
                    if c.id == "friction.fuzzy_pid_weaker.j1.5s"]
        assert claim.reproduced is verdict and f"ss {ss:.3f}°" in claim.measured
    assert not [c for c in claims(base, sweep, []) if "fuzzy_pid" in c.id]


def test_symmetric_breakpoints_mirror_minus_0_0025_only():
    text = shipped.controller("joint1_error_only").read_text()
    out = symmetric_text(text, "j1")
    assert "-0.0025" not in out and out.count("-0.0026") == text.count("-0.0025")
    assert out.count("0.00255") == text.count("0.00255")
    with pytest.raises(InputError, match="no Figure 9 breakpoint"):
        symmetric_text("TERM S := (0.0025, 1);", "x")
    read = fuzzy_tables("fuzzy-e")
    sym = fuzzy_tables("fuzzy-e", symmetric=True)
    u = np.interp(-0.0026, sym.grid0, sym.tables[0, :, 0])
    assert u == pytest.approx(-0.333, abs=1e-3)
    assert np.interp(-0.0026, read.grid0, read.tables[0, :, 0]) < u  # beyond NS's peak


def _json_run(capsys, *extra):
    assert main(["friction", "run", "--controller", "fuzzy-e", "--json", *extra]) == 0
    return json.loads(capsys.readouterr().out)


def test_friction_run_fcl_replaces_one_joints_membership_functions(capsys):
    plain = _json_run(capsys)
    alt = _json_run(capsys, "--fcl", f"1={ALT}")
    assert alt["fcl"] == {"1": ALT}
    assert alt["joints"][0] != plain["joints"][0]
    assert alt["joints"][1:] == plain["joints"][1:]
    sym = _json_run(capsys, "--symmetric")
    assert sym["symmetric"] is True and sym["joints"][0] != plain["joints"][0]


@pytest.mark.parametrize(("args", "message"), [
    (["--fcl", "4=x.fcl"], "joint must be 1, 2 or 3"),
    (["--fcl", "one=x.fcl"], "expected JOINT=FILE"),
    (["--fcl", "1="], "expected JOINT=FILE"),
    (["--fcl", f"1={ALT}", "--fcl", f"1={ALT}"], "given twice"),
    (["--fcl", "2=missing.fcl"], "not found"),
    (["--fcl", "2=friction/error_velocity"], "needs a 1-input FLC"),
])
def test_friction_run_fcl_errors_are_one_line(capsys, args, message):
    assert main(["friction", "run", "--controller", "fuzzy-e", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_friction_run_rejects_malformed_fcl_and_non_fuzzy_controllers(tmp_path, capsys):
    bad = tmp_path / "bad.fcl"
    bad.write_text("FUNCTION_BLOCK x\nVAR_INPUT e : REAL;\n")
    assert main(["friction", "run", "--controller", "fuzzy-e", "--fcl", f"3={bad}"]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and err.count("\n") == 1
    assert main(["friction", "run", "--controller", "pd", "--fcl", f"1={ALT}"]) == 2
    assert "no fuzzy part" in capsys.readouterr().err
    assert main(["friction", "run", "--controller", "fuzzy-tune", "--symmetric"]) == 2
    assert "no Figure 9 breakpoint" in capsys.readouterr().err


def test_the_tuner_merges_one_controller_into_a_committed_file(tmp_path, monkeypatch):
    from dataclasses import replace

    from fuzzyarm.friction import params, tuning

    target = tmp_path / "tuned.json"
    target.write_bytes(shipped.TUNED.read_bytes())
    monkeypatch.setattr(tuning, "param_set", lambda name: replace(params.DEFAULT, tuned=target))
    calls = []

    def fake(names, **kwargs):
        calls.append((names, kwargs["setup"].budget))
        return {"controllers": {"fuzzy-pid": ["new"] * 3}}

    monkeypatch.setattr(tuning, "tune_all", fake)
    tuning.main(["--only", "fuzzy-pid"])
    before, after = json.loads(shipped.TUNED.read_text()), json.loads(target.read_text())
    assert calls == [(("fuzzy-pid",), 48)]
    assert after["controllers"].pop("fuzzy-pid") == ["new"] * 3
    before["controllers"].pop("fuzzy-pid")
    assert after == before
