"""The one-command reproduction and the FLC test-vector study."""

from __future__ import annotations

import json

import pytest

from fuzzyarm.cli import main
from fuzzyarm.errors import DefinitionError, InputError
from fuzzyarm.experiments import flc_vectors
from fuzzyarm.experiments.reproduce import reproduce


def test_flc_vectors_all_reproduced():
    rows = flc_vectors.check_vectors()
    assert len(rows) == sum(len(vectors) for _, vectors in flc_vectors.VECTORS.values())
    failing = [row for row in rows if not row["ok"]]
    assert not failing


def test_flc_vectors_detect_a_wrong_controller(tmp_path):
    for file in flc_vectors.VECTORS:
        text = (flc_vectors.EXAMPLES / file).read_text()
        (tmp_path / file).write_text(text)
    joint1 = tmp_path / "joint1_error_only.fcl"
    joint1.write_text(joint1.read_text().replace("0.0026", "0.0030"))
    rows = flc_vectors.check_vectors(tmp_path)
    bad = {row["file"] for row in rows if not row["ok"]}
    assert bad == {"joint1_error_only.fcl"}


def test_missing_examples_folder_is_a_clear_error(tmp_path):
    with pytest.raises(DefinitionError, match="examples folder not found"):
        flc_vectors.check_vectors(tmp_path / "nowhere")


def test_reproduce_writes_summary(tmp_path, capsys):
    assert main(["reproduce", "--only", "flc", "--out", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "4/4 claims reproduced" in out
    summary = json.loads((tmp_path / "summary.json").read_text())
    claims = summary["studies"]["flc"]["claims"]
    assert all(claim["reproduced"] for claim in claims)
    assert (tmp_path / "flc" / "vectors.csv").is_file()
    assert "| claim | reproduced | detail |" in (tmp_path / "SUMMARY.md").read_text()


def test_reproduce_rejects_unknown_study(tmp_path):
    with pytest.raises(InputError, match="unknown study"):
        reproduce(tmp_path, studies=["nope"])
