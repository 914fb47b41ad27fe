"""``fuzzyarm ik study profile``: the JSON contract and shares (not the timing values)."""

import json

import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments.fikm import profile


@pytest.mark.parametrize("robot", [None, "planar3"])
def test_profile_json_has_the_contract_shape_and_shares_sum_to_one(robot, capsys):
    argv = ["ik", "study", "profile", "--json"] + (["--robot", robot] if robot else [])
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert list(doc) == ["interpreted", "compiled"]
    for shares in doc.values():
        assert list(shares) == ["flc", "jacobian_weighting", "other"]
        assert all(0.0 <= v <= 1.0 for v in shares.values())
        assert sum(shares.values()) == pytest.approx(1.0, abs=1e-9)


def test_profile_table_prints_the_report_beside_and_options_are_checked(capsys):
    result = {"interpreted": {"flc": 0.9, "jacobian_weighting": 0.09, "other": 0.01},
              "compiled": {"flc": 0.3, "jacobian_weighting": 0.6, "other": 0.1},
              "us": {v: {"flc": 1.0, "jacobian_weighting": 1.0, "other": 1.0}
                     for v in ("interpreted", "compiled")}}
    text = profile.table(result, "sm2")
    assert "≈80%" in text and "≈15%" in text and "<5%" in text and "90.0%" in text
    assert profile.shares_json(result) == {k: result[k] for k in ("interpreted", "compiled")}
    assert main(["ik", "study", "profile", "--params", "report-fit"]) == 2
    assert main(["ik", "study", "spatial", "--json"]) == 2
    assert "profile study only" in capsys.readouterr().err
