"""`fuzzyarm ik study`: writes the study files, prints verdicts; the issue's done-when run."""

from __future__ import annotations

import json

import pytest

from fuzzyarm.cli import main
from fuzzyarm.cli.ik_study import NAMES
from fuzzyarm.experiments.fikm.study import STUDY_NAMES


def test_names_mirror_the_study_module():
    assert NAMES == (*STUDY_NAMES, "recovery", "profile")


def test_parity_study_writes_files_and_prints_verdicts(capsys, tmp_path):
    assert main(["ik", "study", "parity", "--out", str(tmp_path), "--quick",
                 "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "2-link and 3-link errors are of the same magnitude" in out
    assert (tmp_path / "parity.csv").read_text().startswith("trajectory,")
    claims = json.loads((tmp_path / "claims.json").read_text())  # keyed by id
    assert claims["fikm.parity.same_magnitude"]["id"] == "fikm.parity.same_magnitude"


def test_unwritable_out_folder_fails_before_running(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["ik", "study", "spatial", "--out", str(blocker / "x"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and err.count("\n") == 1


def test_unknown_study_is_rejected_by_the_parser(capsys):
    with pytest.raises(SystemExit):
        main(["ik", "study", "tables-99"])


@pytest.mark.parametrize("scheme", ["1", "2", "3"])
def test_simulate_with_fikm_schemes(capsys, scheme):
    argv = ["ik", "simulate", "--robot", "planar2", "--q0=-2.0,2.2", "--via", "60,0",
            "--target", "30,30", "--trajectory", "ellipse3", "--method", "fikm",
            "--scheme", scheme, "--json"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["method"] == "fikm" and doc["status"] == "ok"
    if scheme == "3":  # the done-when
        assert doc["final_error"] < 1e-3
    if scheme == "1":  # the reconstruction's scheme 1 keeps oscillating (SPEC §5.6.4)
        assert doc["final_error"] == pytest.approx(0.92, abs=0.01)
