"""The study's stored report data, its comparison tables and claim verdicts."""

import copy
import json

import pytest

from fuzzyarm.experiments.friction import data, document, runs, study, verdicts
from fuzzyarm.friction.experiment import DIRECTIONS


def test_report_tables_are_consistent():
    assert data.integrity_check() == []


def test_a_corrupted_cell_is_detected(monkeypatch):
    tables = copy.deepcopy(data.REPORT_TABLES)
    tables[5.0]["pid"][2] = (0.056, 0.539, 0.293)  # the uncertain 0.046 misread as 0.056
    monkeypatch.setattr(data, "REPORT_TABLES", tables)
    problems = data.integrity_check()
    assert any("5-s pid J2" in p for p in problems)


def test_stored_ratios_match_the_text():
    assert data.REPORT_RATIOS[5.0][("fuzzy-e", "pd")][0] == 0.57  # "about 0.6 %"
    assert data.REPORT_TABLES[5.0]["fuzzy-e"][1][2] * (1 + 7.35) == pytest.approx(0.285, abs=2e-3)
    assert data.REPORT_TABLES[5.0]["fuzzy-e"][1][2] * (1 + 4.10) == pytest.approx(0.17, abs=5e-3)


def synthetic_rows(ss: dict[str, float]) -> list[dict]:
    """Rows with the given joint-1 steady-state error per controller (both ways, all joints)."""
    rows = []
    for c, value in ss.items():
        for duration in (5.0, 10.0):
            for joint in (1, 2, 3):
                for k, d in enumerate(DIRECTIONS):
                    rows.append({"controller": c, "duration": duration, "joint": joint,
                                 "direction": d,
                                 "steady_state_error_deg": value * (1 + 0.5 * k) * joint,
                                 "dynamic_error": 1.0, "max_error_deg": 0.1, "effort": 1.0,
                                 "chattering": 0.0, "hunting_amplitude_deg": 0.0,
                                 "torque_ripple": 0.5, "hunting": False})
    return rows


def test_verdicts_follow_the_simulated_numbers():
    names = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-tune")
    good = synthetic_rows(dict(zip(names, (6.0, 0.7, 0.03, 0.2, 0.3, 0.4, 0.1), strict=True)))
    sweep = [{**r, "sample": 0} for r in good if r["duration"] == 5.0]
    verdict = {c.id: c.reproduced for c in verdicts.claims(good, sweep, [])}
    assert verdict["friction.ordering.j1.5s"]
    bad = synthetic_rows(dict(zip(names, (0.01, 0.7, 0.03, 0.2, 0.3, 0.4, 0.1), strict=True)))
    verdict = {c.id: c.reproduced for c in verdicts.claims(bad, sweep, ["x"])}
    assert not verdict["friction.ordering.j1.5s"]
    assert not verdict["friction.integrity"]


def test_table_layout_shows_report_values_beside_simulated():
    rows = synthetic_rows({"pd": 1.0, "pid": 0.5, "fuzzy-e": 0.1})
    text = document.format_table(rows, 5.0)
    assert "(7.283)" in text and "(0.034)" in text
    assert text.splitlines()[0].startswith("Controller | J1 N1->N2")
    ratios = document.format_ratios(rows, 5.0)
    assert "10.00 % (0.57 %)" in ratios


def test_tunability_summarises_the_random_settings():
    tuned = {"controllers": {"pd": [{"cost": 0.1, "sobol_costs": [0.1, 0.15, 0.5, 2.0]}]}}
    (row,) = runs.tunability(tuned, names=("pd",))
    assert row["median_random_cost"] == pytest.approx(0.325)
    assert row["good_share"] == pytest.approx(0.5)


def test_stick_band_is_breakaway_over_the_static_stiffness():
    from fuzzyarm.plants.gains import servo_config
    from fuzzyarm.plants.joint import JointPlant

    plant = JointPlant()
    breakaway = plant.friction.params.fs[0] * (1 + 0.04 * plant.payload)
    band = runs.stick_band(servo_config("pd", 0, plant, {"kp": 500.0}), plant)
    assert band == pytest.approx(breakaway / 500.0, rel=0.03)  # 400-point log grid
    # a constant compensation above breakaway leaves only its band's share
    relay = servo_config("pd", 0, plant, {"kp": 500.0, "tau0": 20.0, "eps": 1e-3})
    assert runs.stick_band(relay, plant) == pytest.approx(breakaway / (500 + 20 / 1e-3),
                                                         rel=0.03)


def test_discussion_quotes_the_tuned_numbers_not_fixed_text():
    from fuzzyarm.plants.gains import load_tuned

    tuned = copy.deepcopy(load_tuned())
    names = ("pd", "pid", "fuzzy-e", "fuzzy-evd", "fuzzy-ev", "fuzzy-ee", "fuzzy-tune")
    rows = synthetic_rows(dict(zip(names, (6.0, 0.7, 0.03, 0.2, 0.3, 0.4, 0.1), strict=True)))
    tuned["controllers"]["pd"][0]["gains"]["tau0"] = 9.0
    text = " ".join(document.discussion(rows, tuned))
    assert "τ0 = 9.0 N·m (20 % of peak" in text
    assert "PD 7.500°" in text and "quantisation-level" not in text  # (6 + 9) / 2


def test_sensitivity_reports_the_worst_small_change():
    from fuzzyarm.plants.gains import load_tuned

    (row,) = runs.sensitivity(load_tuned(), names=("fuzzy-e",))
    assert row["worst_ratio"] >= 1.0
    assert 0 <= row["infeasible_changes"] <= row["changes"] == 6
    assert row["worst_change"].split(" ")[0] in ("kp", "kd", "k_scale", "")


@pytest.mark.slow
def test_quick_study_end_to_end(tmp_path):
    result = study.run_all(tmp_path, quick=True, progress=False, consistent=True)
    for name in ("friction_study.md", "runs.csv", "tuned.json", "summary.json",
                 "friction_steady_state.png", "friction_errors.png", "tunability.json"):
        assert (tmp_path / name).stat().st_size > 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["claims"] == {c.id: c.to_json() for c in result.claims}  # keyed by id
    assert all({"claim", "reproduced", "detail", "reason"} <= set(c)
               for c in summary["claims"].values())
    sets = len(study.SETS)
    for name, slug in study.SETS.items():  # every claim judged at every set, and says which
        claim = result.claim(f"friction.integrity@{slug}")
        assert claim.reproduced and claim.text.endswith(f"[{name} set]")
        assert len(result.judged_at(f"{name} set")) == len(result.claims) // sets
        assert len(summary["by_set"][name]["claims"]) == len(result.claims) // sets
    report = result.claim("friction.ordering.j1.5s@report")
    assert "limits broken at 5 s" in report.depends_on and "fuzzy-e stiffness" in report.depends_on
    assert "What each limit costs" in summary["limit_costs"]
    assert "ripple / limit" in summary["by_set"]["report"]["tables"]["limits"]
    assert "(5.929)" in summary["tables"]["table3"]
    best = summary["sets"]["most consistent"]
    consistent = json.loads((tmp_path / "consistent" / "summary.json").read_text())
    assert consistent["plant"]["encoder_counts"] == round(2 ** best["encoder_bits"])
    assert consistent["plant"]["sensor"] == best["sensor"]
    text = (tmp_path / "friction_study.md").read_text()
    assert "## The map of unmeasured parameters" in text
    assert "## Claims at each parameter set" in text
    assert (tmp_path / "map" / "friction_map.png").stat().st_size > 0
    from fuzzyarm.plants.gains import load_tuned

    stored, used = load_tuned(), json.loads((tmp_path / "tuned.json").read_text())
    assert {k: used["controllers"][k] for k in stored["controllers"]} == stored["controllers"]


@pytest.mark.slow
def test_quick_study_uses_the_stored_tuning_and_the_default_set_only(tmp_path, monkeypatch):
    import fuzzyarm.friction.tuning as tuning

    def no_tuning(*args, **kwargs):
        raise AssertionError("the quick study re-tuned")

    monkeypatch.setattr(tuning, "tune_all", no_tuning)
    result = study.run_all(tmp_path, quick=True, progress=False)
    assert list(result.data["by_set"]) == ["default", "report"]  # the report set: stored too
    assert not (tmp_path / "consistent").exists()
    default = {c.base_id: c for c in result.judged_at("default set")}
    assert {c.base_id for c in result.judged_at("report set")} == set(default)


def test_limit_table_and_note_name_what_each_controller_breaks():
    from fuzzyarm.experiments.friction import document

    def run(controller, joint, ripple, stiffness, hunting=False):
        return {"controller": controller, "joint": joint, "duration": 5.0,
                "direction": "N1->N2", "steady_state_error_deg": 0.02, "dynamic_error": 1.0,
                "max_error_deg": 0.2, "torque_ripple": ripple, "hunting": hunting,
                "rest_stiffness": stiffness, "stiffness_ratio": stiffness / 1000.0}

    rows = [run("fuzzy-e", j, 1.0, 5000.0) for j in (1, 2, 3)]
    rows += [run("pd", j, 3.0 if j == 1 else 0.5, 900.0, hunting=j == 3) for j in (1, 2, 3)]
    limits = runs.limit_rows(rows)
    by = {(r["controller"], r["joint"]): r for r in limits}
    assert by[("fuzzy-e", 1)]["broken"] == ["stiffness"]
    assert by[("pd", 1)]["broken"] == ["ripple"] and by[("pd", 3)]["broken"] == ["hunting"]
    assert by[("pd", 2)]["stiffness_limit"] == pytest.approx(1000.0)
    text = document.format_limits(limits)
    assert "5000 / 1000" in text and "**stiffness**" in text
    note = document.limits_note(limits, "report")
    assert "fuzzy-e stiffness (J1 ×5.0, J2 ×5.0, J3 ×5.0)" in note
    assert "pd ripple (J1 3.00/2.25 N·m)" in note and "pd hunting (J3)" in note
    costs = document.format_limit_costs({"default": limits, "report": limits})
    assert "0.020 / 1.00 / ×5.00 **S**" in costs
