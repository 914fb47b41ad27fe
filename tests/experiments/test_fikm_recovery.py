"""Recovering the lost FIKM parameters: the space, the objective, the search, the preset."""

import json
from dataclasses import replace

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments.fikm import recovery as rec
from fuzzyarm.experiments.fikm import study as fikm_study
from fuzzyarm.experiments.fikm.data import CLAIMS
from fuzzyarm.ik.fikm import FIKM, make_config
from fuzzyarm.ik.params import LEGIBLE, available, check, load_params, save_params
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.executor import executor_of
from fuzzyarm.kinematics import preset


def test_the_spec_point_is_exactly_todays_study(tmp_path):
    assert rec.params_of(rec.spec_values()) == {}
    claims, _ = rec.claims_at({}, quick=True)
    study = fikm_study.run("all", tmp_path, quick=True).claims
    # the study judges the recovery's claims first, then its own (STUDY_CLAIMS)
    assert claims == list(study)[:len(CLAIMS)]
    # the recovery table's claim01… columns are the study's claims in this order
    assert [c.id for c in claims] == list(CLAIMS)
    # every margin has the verdict's sign, and every claim belongs to exactly one half
    assert all((c.margin > 0) == c.reproduced for c in claims)
    halves = [rec.half(c.id) for c in claims]
    assert halves.count("fit") == len(rec.FIT) and halves.count("check") == len(rec.CHECK)


def test_legible_values_cannot_move():
    names = {d.name for d in rec.SPACE}
    assert not names & set(LEGIBLE)
    rng = np.random.default_rng(3)
    for u in rng.random((20, len(rec.SPACE))):
        params = rec.params_of(rec.values_at(u))
        assert not set(params) & set(LEGIBLE)
        make_config(3, **params)  # every point of the space is a valid FIKM
    for name, value in (("c_small", 0.35), ("c_dx", 0.5), ("osc_threshold", 5)):
        with pytest.raises(InputError, match="legible"):
            check({name: value})
    assert check({"c_small": 0.3}) == {"c_small": 0.3}  # the legible value itself is fine


def test_space_maps_the_unit_cube_onto_its_bounds():
    for d in rec.SPACE:
        if d.kind == "choice":
            assert {d.value(u) for u in np.linspace(0, 1, 9)} == set(d.choices)
            assert d.value(d.unit(d.spec)) == d.spec
        else:
            assert d.value(0.0) == d.low and d.value(1.0) == d.high
            assert d.value(d.unit(d.spec)) == pytest.approx(d.spec)
            assert d.low <= d.spec <= d.high


@pytest.mark.slow
def test_search_is_deterministic_and_executor_independent(tmp_path):
    spec = rec.RecoverySpec(budget=5, sobol=4, quick=True, sensitivity=False)
    serial = rec.search(spec, executor_of(1), tmp_path / "serial", progress=False)
    local = rec.search(spec, executor_of(2), tmp_path / "local", progress=False)
    assert serial == local
    assert [r["phase"] for r in serial] == ["a-spec"] + ["b-sobol"] * 4
    again = rec.search(spec, executor_of(1), tmp_path / "serial", resume=True, progress=False)
    assert again == serial  # resumed: nothing recomputed, the same table


def test_objective_counts_lost_fitting_claims_first():
    claims, table11 = rec.claims_at({}, quick=True)
    base = rec.objective(claims, table11)
    flipped = list(claims)
    k = next(i for i, c in enumerate(flipped) if c.reproduced and rec.half(c.id) == "fit")
    flipped[k] = replace(flipped[k], reproduced=False, margin=-0.01)
    assert rec.objective(flipped, table11) >= base + 1.0
    checked = list(claims)
    k = next(i for i, c in enumerate(checked) if c.reproduced and rec.half(c.id) == "check")
    checked[k] = replace(checked[k], reproduced=False, margin=-0.5)
    assert rec.objective(checked, table11) == base  # the checking half is never fitted


def test_the_shipped_preset_loads_round_trips_and_runs(tmp_path):
    assert available()[:1] == ["spec"] and "report-fit" in available()
    assert load_params("spec") == {}
    fitted = load_params("report-fit")
    assert fitted and not set(fitted) & set(LEGIBLE)
    path = save_params(fitted, tmp_path / "mine.json", "mine")
    assert load_params(path) == fitted
    assert json.loads(path.read_text())["name"] == "mine"
    robot = preset("planar2")
    assert np.all(np.isfinite(FIKM(robot, **fitted).step(np.array([-2.0, 2.2]),
                                                          np.array([0.3, 0.2]))))


def test_params_work_wherever_fikm_parameters_are_accepted(tmp_path, capsys):
    assert main(["ik", "simulate", "--method", "fikm", "--params", "report-fit", "--json"]) == 0
    fitted = json.loads(capsys.readouterr().out)
    assert main(["ik", "simulate", "--method", "fikm", "--json"]) == 0
    spec = json.loads(capsys.readouterr().out)
    assert fitted["status"] == spec["status"] == "ok"
    assert fitted["integral_error"] != spec["integral_error"]
    assert main(["teleop", "--headless", "--no-realtime", "--duration", "1", "--json",
                 "--params", "report-fit"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] in ("ok", "watchdog")
    assert main(["ik", "simulate", "--method", "dls", "--params", "report-fit"]) == 2
    assert "fikm only" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text('{"params": {"c_medium": 0.9}}')
    assert main(["ik", "simulate", "--method", "fikm", "--params", str(bad)]) == 2
    assert "legible" in capsys.readouterr().err
    assert main(["ik", "simulate", "--method", "fikm", "--params", "nothing"]) == 2
    assert "shipped set" in capsys.readouterr().err


def test_committed_search_reports_without_recomputing(tmp_path, capsys):
    assert main(["ik", "study", "recovery", "--cached", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "SPEC reconstruction: fitting half" in out and "fitted set" in out
    for name in ("recovery.md", "recovery.json", "report-fit.json", "fikm_recovery.png"):
        assert (tmp_path / name).stat().st_size > 0
    # the committed preset is the committed search's best set
    assert load_params(tmp_path / "report-fit.json") == load_params("report-fit")
