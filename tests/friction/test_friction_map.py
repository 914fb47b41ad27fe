"""The map of unmeasured parameters: judging points against the report, the executor-
independence of a small map, the committed map and its command."""

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments.friction import map as fmap
from fuzzyarm.experiments.friction.data import REPORT_TABLES
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.executor import executor_of
from fuzzyarm.infra.tables import write_rows

SMALL = (("encoder_bits", (12.0, 18.0)), ("control_rate", (100.0, 500.0)),
         ("sensor", ("motor",)), ("friction_model", ("lugre",)))


def synthetic_rows(point: dict, scale: dict[str, float], feasible: bool = True) -> list[dict]:
    """Map rows at ``point`` whose steady states are the report's × scale[controller]."""
    rows = []
    for c in fmap.COMPARED:
        row = {**point, "controller": c, "feasible": feasible}
        for j in (1, 2, 3):
            row[f"ss_deg_j{j}"] = REPORT_TABLES[5.0][c][j][2] * scale[c]
            row[f"ss_deg_j{j}_10s"] = REPORT_TABLES[10.0][c][j][2] * scale[c]
        rows.append(row)
    return rows


def point(bits: float, rate: float) -> dict:
    return {"encoder_bits": bits, "control_rate": rate, "sensor": "motor",
            "friction_model": "lugre"}


def test_a_point_with_the_reports_numbers_scores_zero_and_holds_everything():
    exact = fmap.judge(synthetic_rows(point(12.0, 100.0), dict.fromkeys(fmap.COMPARED, 1.0)),
                       SMALL)[0]
    assert exact["score"] == pytest.approx(0.0, abs=1e-3)  # the report rounds its ratios
    assert exact["within"] == exact["cells"] == 18
    assert exact["order_5s"] and exact["order_10s"] and exact["feasible"]
    # everything 10× off: one decade, nothing within ×3, the ratios (Tables 5–6) still exact
    off = fmap.judge(synthetic_rows(point(12.0, 100.0), dict.fromkeys(fmap.COMPARED, 10.0)),
                     SMALL)[0]
    assert off["within"] == 0 and off["score"] == pytest.approx(0.5, abs=1e-3)
    # PD far better than the report's: the ordering breaks
    flipped = fmap.judge(synthetic_rows(point(12.0, 100.0),
                                        {"pd": 0.001, "pid": 1.0, "fuzzy-e": 1.0}), SMALL)[0]
    assert not flipped["order_5s"] and flipped["score"] > 0.5


def test_most_consistent_is_the_lowest_score_among_feasible_points():
    rows = (synthetic_rows(point(12.0, 100.0), dict.fromkeys(fmap.COMPARED, 1.0), False)
            + synthetic_rows(point(12.0, 500.0), dict.fromkeys(fmap.COMPARED, 2.0))
            + synthetic_rows(point(18.0, 100.0), dict.fromkeys(fmap.COMPARED, 5.0)))
    verdicts = fmap.judge(rows, SMALL)
    assert fmap.most_consistent(verdicts)["set"] == point(12.0, 500.0)  # not the infeasible one
    table = fmap.format_map(verdicts, SMALL)
    assert "(infeasible)" in table and "—" in table  # (18, 500) is missing from the rows
    assert fmap.find(verdicts, point(18.0, 500.0)) is None


def test_small_map_is_identical_on_the_serial_and_local_executors(tmp_path):
    serial = fmap.run_map(tmp_path / "serial", executor_of(1), SMALL, budget=4, progress=False)
    local = fmap.run_map(tmp_path / "local", executor_of(2), SMALL, budget=4, progress=False)
    assert [v["ss"] for v in serial["verdicts"]] == [v["ss"] for v in local["verdicts"]]
    assert serial["markdown"] == local["markdown"]
    rows = fmap.load_map(tmp_path / "serial")
    assert len(rows) == 4 * 3 and {r["controller"] for r in rows} == set(fmap.COMPARED)
    assert rows == fmap.load_map(tmp_path / "local")
    for name in ("friction_map.md", "friction_map.json", "friction_map.png"):
        assert (tmp_path / "serial" / name).stat().st_size > 0


def test_map_tables_that_are_not_maps_are_refused(tmp_path):
    with pytest.raises(InputError, match="no such map"):
        fmap.load_map(tmp_path / "nothing.csv")
    with pytest.raises(InputError, match="no map here"):
        fmap.load_map(tmp_path)
    write_rows([{"controller": "pd", "ss_deg_j1": 1.0}], tmp_path / "bad.csv")
    with pytest.raises(InputError, match="missing"):
        fmap.load_map(tmp_path / "bad.csv")
    with pytest.raises(InputError, match="axes"):
        fmap.map_sweep((("payload", (1.0,)),))


def test_committed_map_covers_the_grid_and_the_default_set():
    rows = fmap.load_map()
    verdicts = fmap.judge(rows)
    assert len(fmap.today(verdicts)) == int(np.prod([len(v) for _, v in fmap.GRID]))
    assert fmap.find(verdicts, fmap.DEFAULT_SET) is not None
    assert {"ripple_limit", "stiffness_limit", "compensation"} <= set(rows[0])
    assert len(fmap.at_default_set(verdicts)) > 1
    best = fmap.most_consistent(verdicts)
    assert best["feasible"] and best["score"] == min(v["score"] for v in verdicts
                                                      if v["feasible"])


def test_map_command_reports_the_committed_map(tmp_path, capsys):
    assert main(["friction", "study", "map", "--cached", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "most consistent set" in out and "fuzzy < PID < PD" in out
    assert (tmp_path / "friction_map.png").stat().st_size > 0
    assert main(["friction", "study", "map", "--param", "payload=1,2",
                 "--out", str(tmp_path)]) == 2
    assert "axes" in capsys.readouterr().err


def test_policy_axes_parse_split_and_scale_the_limits():
    import math

    from fuzzyarm.experiments.sweeps import POLICY_TODAY, parse_param, split_point
    from fuzzyarm.friction.tuning import violation

    assert parse_param("ripple_limit=1,3,none") == ("ripple_limit", (1.0, 3.0, math.inf))
    assert parse_param("compensation=band,reference")[1] == ("band", "reference")
    for bad in ("stiffness_limit=0", "stiffness_limit=x", "compensation=sgn"):
        with pytest.raises(InputError):
            parse_param(bad)
    plant, policy = split_point({"encoder_bits": 12.0, "stiffness_limit": math.inf})
    assert plant == {"encoder_bits": 12.0}
    assert policy == {**POLICY_TODAY, "stiffness_limit": math.inf}
    row = {"torque_ripple": 2.0, "hunting": False, "stiffness_ratio": 2.0}
    assert violation([row], 20.0) == pytest.approx(1.0 + 1.0)  # ripple 2/1 − 1, stiffness 2 − 1
    assert violation([row], 20.0, scales=(2.0, 2.0)) == 0.0
    assert violation([{**row, "hunting": True}], 20.0, scales=(math.inf, math.inf)) == 1.0


def test_policy_block_is_judged_apart_from_the_plant_grid(tmp_path):
    import math

    rows = synthetic_rows(point(12.0, 100.0), dict.fromkeys(fmap.COMPARED, 5.0))
    base = {**fmap.DEFAULT_SET}
    for ripple, stiff, comp, scale in ((1.0, 1.0, "band", 10.0), (math.inf, 0.1, "band", 1.0),
                                       (1.0, math.inf, "reference", 4.0)):
        rows += synthetic_rows({**base, "ripple_limit": ripple, "stiffness_limit": stiff,
                                "compensation": comp}, dict.fromkeys(fmap.COMPARED, scale))
    rows[:3] = [{**r, **dict(zip(("ripple_limit", "stiffness_limit", "compensation"),
                                 (1.0, 1.0, "band"), strict=True))} for r in rows[:3]]
    summary = fmap.write_report(rows, tmp_path)
    assert summary["points"] == 2  # the plant grid at today's limits
    policy = summary["policy"]
    assert policy["points"] == 3
    assert policy["all_within"] == ["no ripple limit, stiffness limit ×0.1, band compensation"]
    assert policy["best_within"] == 18
    assert "Limits and compensation form" in summary["markdown"]
    assert "stiffness none" in summary["markdown"]
    limits = tmp_path / "friction_map_limits.png"  # the policy axes' figure, beside the map's
    assert str(limits) in summary["files"] and limits.stat().st_size > 1000
    assert fmap.describe({**base, "compensation": "reference"}).endswith(
        "τ0·sgn(v_ref) compensation")


def test_sweep_task_tunes_with_the_points_limits_and_compensation():
    import math

    from fuzzyarm.experiments.sweeps import FrictionSweep, friction_task

    spec = FrictionSweep(controllers=("pd",), retune=True, budget=3, params=(
        ("ripple_limit", (math.inf,)), ("stiffness_limit", (math.inf,)),
        ("compensation", ("reference",))))
    row = friction_task(spec, "x", 0, "pd")
    assert row["compensation"] == "reference" and row["ripple_limit"] == math.inf
    assert row["feasible"] == (not row["hunting"])  # no ripple or stiffness limit left
    with pytest.raises(InputError, match="retune"):
        friction_task(FrictionSweep(params=(("compensation", ("reference",)),)), "x", 0, "pd")
