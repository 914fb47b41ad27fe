"""Named parameter sets: the report set holds the legible values, the tuner never moves a
LEGIBLE value a set does not list, and the default set tunes as before."""

import json
import math

import pytest

from fuzzyarm.friction.controllers import FCL_FILES
from fuzzyarm.friction.models import COMMAND_UNIT
from fuzzyarm.friction.params import (
    DEFAULT,
    PARAM_SETS,
    REPORT,
    REPORT_K_UNITS,
    ParamSet,
    param_set,
)
from fuzzyarm.friction.tuning import TuningSetup, tune_all, tune_joint
from fuzzyarm.infra.errors import DefinitionError, InputError
from fuzzyarm.plants.gains import load_tuned, tuned_configs
from fuzzyarm.plants.joint import JointPlant

TINY = TuningSetup(budget=3, sobol=2)
#: Figure 9's breakpoints as read (SPEC §3.3.1) [rad]
FIGURE_9 = (-0.0873, -0.0175, -0.0025, 0.0, 0.0026, 0.0175, 0.0873)


def output_scales(configs) -> list[float]:
    """K_j·k_scale of each joint, in SM² command units."""
    return [c.k_fuzzy * c.gains["k_scale"] / COMMAND_UNIT for c in configs]


def test_tuning_under_report_holds_k_and_the_figure_9_breakpoints():
    from fuzzyarm.fuzzy import load

    tuned = tune_all(("fuzzy-e", "fuzzy-evd"), setup=TINY, params="report")
    assert tuned["params"] == "report"
    for name in ("fuzzy-e", "fuzzy-evd"):
        configs = tuned_configs(name, tuned=tuned)
        assert output_scales(configs) == pytest.approx(REPORT_K_UNITS)  # 4500/2800/2800
        assert all(c.fcl is None for c in configs)  # the shipped FCL, not a tuned one
    from dataclasses import astuple

    fis = load(FCL_FILES["fuzzy-e"])
    points = sorted({p for term in fis.inputs[0].terms for p in astuple(term.mf)})
    assert tuple(points) == pytest.approx(FIGURE_9)


def test_the_committed_report_tuning_holds_k_and_copies_what_it_tunes_alike():
    report, default = load_tuned(REPORT.tuned), load_tuned(DEFAULT.tuned)
    assert report["params"] == "report" and "params" not in default
    for name in ("fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee"):
        assert output_scales(tuned_configs(name, tuned=report)) == pytest.approx(REPORT_K_UNITS)
    for name in ("pd", "pid", "fuzzy-tune", "pd-vref", "pid-vref"):  # nothing legible held
        assert report["controllers"][name] == default["controllers"][name]
    assert report["setup"] == default["setup"]


def test_a_set_that_would_move_a_legible_value_is_refused():
    sneaky = ParamSet("sneaky", "tunes K without saying so", REPORT.tuned)
    with pytest.raises(DefinitionError, match="LEGIBLE value 'k_scale' of fuzzy-e"):
        tune_joint("fuzzy-e", 0, JointPlant(), TINY, sneaky)
    with pytest.raises(DefinitionError, match="LEGIBLE"):
        tune_all(("pd", "fuzzy-evd"), setup=TINY, params=sneaky)
    sneaky.check("pd")  # PD has nothing legible to move
    with pytest.raises(InputError, match="valid: default, report"):
        param_set("nonsense")


def test_the_default_set_searches_what_it_always_did():
    assert DEFAULT.searched("fuzzy-e") == ("kp", "kd", "k_scale")
    assert REPORT.searched("fuzzy-e") == ("kp", "kd")
    assert REPORT.limits_of("fuzzy-e") == ("hunting", "ripple")
    assert REPORT.limits_of("pd") == DEFAULT.limits_of("pd") == ("hunting", "ripple", "stiffness")
    plant = JointPlant()
    assert tune_joint("pd", 0, plant, TINY) == tune_joint("pd", 0, plant, TINY, REPORT)
    stored = load_tuned()["controllers"]["fuzzy-e"][0]
    assert list(stored["gains"]) == ["kp", "kd", "k_scale"]


def test_reuse_copies_only_what_the_set_tunes_like_the_default(monkeypatch):
    import fuzzyarm.friction.tuning as tuning

    base = tune_all(("pd",), setup=TINY)
    calls = []
    real = tuning._tune_entry
    monkeypatch.setattr(tuning, "_tune_entry", lambda *a: calls.append(a[0]) or real(*a))
    out = tune_all(("pd", "fuzzy-e"), setup=TINY, params="report", reuse=base)
    assert out["controllers"]["pd"] == base["controllers"]["pd"]
    assert set(calls) == {"fuzzy-e"}
    with pytest.raises(InputError, match="another setup"):
        tune_all(("pd",), setup=TuningSetup(budget=4, sobol=2), params="report", reuse=base)


def test_every_shipped_set_is_consistent():
    for name, params in PARAM_SETS.items():
        assert params.name == name and params.tuned.is_file()
        data = json.loads(params.tuned.read_text())
        assert data.get("params", "default") == name
        for controller in ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee",
                           "fuzzy-tune"):
            params.check(controller)
    assert math.isclose(REPORT.held_gains("fuzzy-ee")["k_scale"], 1.0)
