"""The FIKM study: the fixed benchmark set, zero steady-state error, verdicts and outputs."""

import json

import numpy as np
import pytest

from fuzzyarm.experiments.fikm import data, runs, study
from fuzzyarm.experiments.fikm.verdicts import verdicts
from fuzzyarm.ik.fikm import FIKM
from fuzzyarm.infra.errors import InputError
from fuzzyarm.kinematics import preset


def test_benchmark_set_is_fixed_and_covers_the_report_cases():
    for robot in data.ROBOTS:
        set_ = data.benchmarks(robot)
        assert len([b for b in set_ if b.via is None]) >= 6
        example = next(b for b in set_ if b.number == 7)
        assert example.q0[:2] == (-2.0, 2.2) and example.via == (60.0, 0.0)
        assert example.target == (30.0, 30.0)
        stretched = next(b for b in set_ if b.number == 8)
        arm = preset(robot)
        assert np.hypot(*stretched.via) == pytest.approx(np.sum(arm.dh[:, 2]))
    # the 2-link starts are the documented tips
    tips = [preset("planar2").fk(np.array(b.q0)) for b in data.benchmarks("planar2")[:6]]
    np.testing.assert_allclose(tips[2], [77.0, -12.0], atol=1e-2)


@pytest.mark.parametrize("bench", data.BENCHMARKS, ids=lambda b: f"{b.robot}-{b.number}")
def test_scheme_3_has_zero_steady_state_error_on_every_benchmark(bench):
    result = runs.simulate_benchmark(bench, scheme=3)
    assert result.status == "ok"
    assert np.all(np.isfinite(result.q)) and np.all(np.isfinite(result.dq))
    assert result.metrics()["final_error"] < data.STEADY_TOL


def test_unreachable_target_stays_finite_and_is_reported():
    start = data.benchmarks("planar2")[0]
    bench = data.Benchmark(9, "unreachable", "planar2", start.q0, data.UNREACHABLE["planar2"])
    result = runs.simulate_benchmark(bench, scheme=3)
    assert result.status == "unreachable"
    assert np.all(np.isfinite(result.dq))
    # the arm ends (nearly) stretched towards the target, at the reach circle
    assert result.metrics()["final_error"] == pytest.approx(np.hypot(90, 10) - 80, abs=0.15)


def _rows(values):
    """Synthetic Tables 10/11 rows: values[scheme] = (max, integral) for 4 trajectories."""
    return [{"robot": "planar2", "trajectory": t, "name": f"t{t}", "scheme": s,
             "max_error": values[s][0] * (t + 1), "integral_error": values[s][1] * (t + 1),
             "final_error": 0.0, "status": "ok", "settling_time": 0.5}
            for t in range(4) for s in (1, 2, 3)]


def _claim(claims, claim_id):
    (claim,) = [c for c in claims if c.id == claim_id]
    return claim


def test_verdicts_follow_the_data():
    report_like = verdicts({"tables_10_11": _rows({1: (2, 10), 2: (3, 5), 3: (1, 2)})})
    assert _claim(report_like, "fikm.schemes.detection_raises_max").reproduced
    assert _claim(report_like, "fikm.schemes.detection_lowers_integral").reproduced
    assert _claim(report_like, "fikm.schemes.filter_lowers_both").reproduced
    assert _claim(report_like, "fikm.table11.ordering").reproduced
    contrary = verdicts({"tables_10_11": _rows({1: (1, 2), 2: (1, 3), 3: (2, 4)})})
    for claim_id in ("fikm.schemes.detection_raises_max",
                     "fikm.schemes.detection_lowers_integral", "fikm.schemes.filter_lowers_both",
                     "fikm.table11.ordering", "fikm.schemes.s3_improves"):
        assert not _claim(contrary, claim_id).reproduced
    ss = verdicts({"steady_state": [
        {"robot": "planar2", "trajectory": 1, "final_error": 2e-3, "zero_steady_state": False,
         "settling_time": None}]})
    assert not _claim(ss, "fikm.steady_state.zero").reproduced


def test_every_claim_has_a_stable_id_statement_and_half():
    assert all(claim_id.startswith("fikm.") and spec.statement and spec.depends_on
               and spec.half in ("fit", "check") for claim_id, spec in data.CLAIMS.items())


def test_cycle_gain_predicts_the_asymptotic_convergence_rate():
    """The bare closed loop shrinks the error by 1 − λ_min(G) per cycle near the target, and
    the 6-row SM² task has a much smaller λ_min than a 2-row planar arm (SPEC §6.4 study)."""
    robot = preset("sm2")
    q = robot.q_home.copy()
    target = robot.fk(q + np.array([0.1, -0.1, 0.15, -0.05, 0.1, 0.2, -0.1]))
    solver, errors = FIKM(robot, scheme=0), []
    for _ in range(301):
        e = target - robot.fk(q)
        errors.append(np.linalg.norm(e))
        q = q + solver.step(q, e)
    measured = (errors[300] / errors[200]) ** (1 / 100)
    gain = np.linalg.eigvals(runs.cycle_gain(robot, q)).real
    assert measured == pytest.approx(1 - gain.min(), abs=2e-3)
    planar = preset("planar3")
    assert runs.cycle_gain(planar, planar.q_home).shape == (2, 2)
    assert np.linalg.eigvals(runs.cycle_gain(planar, planar.q_home)).real.min() > 2 * gain.min()


def test_spatial_verdict_reports_the_convergence_mechanism():
    def row(rate, final, gain, reached):
        return {"method": "fikm", "scheme": 3, "rate": rate, "final_error": final,
                "final_orientation_error": 1e-6, "gain_min": gain, "gain_max": 1.6,
                "cycles_after_t_set": int(2 * rate), "detected_after_t_set": 5,
                "reached_after": reached}

    slow = verdicts({"spatial": [row(15.0, 0.4, 0.045, 6.9), row(15.0, 1e-4, 0.125, 0.7),
                                 row(40.0, 4e-3, 0.045, 1.5)]})
    v = _claim(slow, "fikm.spatial.works_15hz")
    assert not v.reproduced
    assert "λ_min = 0.045–0.125" in v.measured and "30 cycles" in v.measured
    assert "1/(f·λ_min) = 0.53–1.48 s" in v.measured and "reached 0.7–6.9 s" in v.measured
    fast = verdicts({"spatial": [row(15.0, 1e-3, 0.2, 0.3)]})
    assert _claim(fast, "fikm.spatial.works_15hz").reproduced


def test_spatial_study_passes_fikm_options_to_every_fikm_run():
    rows = runs.spatial(quick=True, rates=(40.0,), fikm_options={"amplification": False})
    fikm = [r for r in rows if r["method"] == "fikm"]
    assert len(fikm) == 6 and all(r["rho_after_t_set"] == 1.0 for r in fikm)
    assert all(r["gain_min"] is None for r in rows if r["method"] == "dls")


def test_smoothness_verdict_compares_fikm_and_pinv_joint_speeds():
    def rows(fikm, pinv):
        return [{"robot": "planar2", "trajectory": t, "name": name, "method": method,
                 "peak_joint_speed": speed}
                for t, name in ((8, "through stretched-out"), (9, "unreachable target"))
                for method, speed in (("fikm", fikm), ("pinv", pinv))]

    smooth = verdicts({"baselines": rows(1.0, 50.0)})
    assert _claim(smooth, "fikm.baselines.smooth_near_stretch").reproduced
    jerky = verdicts({"baselines": rows(50.0, 1.0)})
    assert not _claim(jerky, "fikm.baselines.smooth_near_stretch").reproduced


def test_unknown_study_name_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="tables-10-11"):
        study.run("table-10", tmp_path)


def test_run_all_quick_writes_tables_figures_and_verdicts(tmp_path):
    result = study.run_all(tmp_path, quick=True, progress=False)
    for name in ("tables_10_11.csv", "tables_12_13.csv", "steady_state.csv", "parity.csv",
                 "jdn.csv", "jdn_summary.json", "baselines.csv", "claims.json", "spatial.csv",
                 "summary.json", "fikm_tables_10_11.png", "fikm_baselines.png",
                 "fikm_jdn_ratio.png", "fikm_planar2_7_s3_path.png", "fikm_steady_state.png",
                 "fikm_parity.png", "fikm_link_compensation.png", "fikm_spatial.png",
                 "thresholds.csv", "p12.csv"):
        assert (tmp_path / name).stat().st_size > 0, name
    claims = json.loads((tmp_path / "claims.json").read_text())  # keyed by id
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert claims == summary["claims"] == {c.id: c.to_json() for c in result.claims}
    # quick: the SPEC set only, the recovery's claims then the study-only ones
    assert list(claims) == [*data.CLAIMS, *data.STUDY_CLAIMS] and len(claims) >= 14
    assert all(set(c) == {"id", "claim", "statement", "parameters", "reproduced", "detail",
                          "reason", "margin"} for c in claims.values())
    assert all((c["margin"] > 0) == c["reproduced"] for c in claims.values())
    assert result.claim("fikm.steady_state.zero").reproduced
    header = (tmp_path / "tables_10_11.csv").read_text().splitlines()[0]
    assert "max_error" in header and "oscillation" in header


def _threshold_rows(changed: float):
    """Synthetic threshold rows: 4 runs, threshold 3 and 5 change both errors by ``changed``."""
    return [{"robot": "planar2", "trajectory": t, "scheme": 2, "threshold": k,
             "max_error": 1.0 + (k != 4) * changed, "integral_error": 2.0,
             "mid_count_share": 0.1 * t}
            for t in range(4) for k in data.THRESHOLDS]


def test_threshold_verdict_uses_the_stated_tolerance():
    from fuzzyarm.experiments.fikm.verdicts import study_verdicts

    same = _claim(study_verdicts({"thresholds": _threshold_rows(0.05)}),
                  "fikm.threshold.not_critical")
    assert same.reproduced and "4/4" in same.measured and "10%" in same.measured
    apart = _claim(study_verdicts({"thresholds": _threshold_rows(0.2)}),
                   "fikm.threshold.not_critical")
    assert not apart.reproduced and apart.margin < 0
    assert "up to 30%" in apart.measured


def test_p12_averages_to_zero_over_the_workspace_with_a_wide_spread():
    from fuzzyarm.experiments.fikm.verdicts import study_verdicts

    rows = runs.p12_workspace(samples=4000)
    assert [r["robot"] for r in rows] == ["planar2", "planar3"]
    for r in rows:
        assert abs(r["p12_mean"]) < 4 * r["p12_se"] and r["p12_std"] > 0.2
        assert 0 <= r["p11_min"] <= r["p11_max"] <= 1
    claim = _claim(study_verdicts({"p12": rows}), "fikm.p12.average_zero")
    assert claim.reproduced == all(abs(r["p12_mean"]) <= 3 * r["p12_se"] for r in rows)
    biased = [{**rows[0], "p12_mean": 0.1}]
    assert not _claim(study_verdicts({"p12": biased}), "fikm.p12.average_zero").reproduced


def test_the_new_claims_have_ids_outside_the_recovery():
    from fuzzyarm.experiments.fikm import recovery

    assert set(data.STUDY_CLAIMS).isdisjoint(data.CLAIMS)
    assert set(data.STUDY_CLAIMS).isdisjoint(recovery.FIT + recovery.CHECK)
    assert {"threshold", "p12"} <= set(study.STUDY_NAMES)


def test_p12_study_writes_its_table_and_claim(tmp_path):
    result = study.run("p12", tmp_path)
    assert (tmp_path / "p12.csv").is_file()
    saved = json.loads((tmp_path / "claims.json").read_text())
    assert list(saved) == ["fikm.p12.average_zero"]
    assert result.claim("fikm.p12.average_zero").reproduced
