"""Result writing: atomic files, strict JSON, figures."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.files import atomic_write, dumps_json, save_figure


def test_atomic_write_replaces_whole_file(tmp_path):
    target = tmp_path / "sub" / "out.txt"
    atomic_write(target, "first")
    atomic_write(target, "second")
    assert target.read_text() == "second"
    assert [p.name for p in target.parent.iterdir()] == ["out.txt"]
    assert target.stat().st_mode & 0o044 == 0o044  # readable by others (umask 022), not 0600


def test_dumps_json_writes_null_for_nan():
    text = dumps_json({"a": math.nan, "b": np.arange(2), "c": np.float64(1.5)})
    assert json.loads(text) == {"a": None, "b": [0, 1], "c": 1.5}


def test_failed_write_leaves_the_old_file(tmp_path):
    target = tmp_path / "out.txt"
    atomic_write(target, "kept")
    with pytest.raises(TypeError):
        atomic_write(target, 12345)  # not str/bytes: the write fails midway
    assert target.read_text() == "kept"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_save_figure_formats(tmp_path, suffix):
    from matplotlib.figure import Figure

    fig = Figure()
    fig.add_subplot().plot([0, 1], [1, 0])
    path = save_figure(fig, tmp_path / f"fig{suffix}")
    head = path.read_bytes()[:5]
    assert head == {".png": b"\x89PNG\r", ".svg": b"<?xml", ".pdf": b"%PDF-"}[suffix]


def test_save_figure_rejects_unknown_format(tmp_path):
    from matplotlib.figure import Figure

    with pytest.raises(InputError, match=r"use a \.png, \.svg or \.pdf"):
        save_figure(Figure(), tmp_path / "fig.jpg")
    assert not list(tmp_path.iterdir())


def test_whole_folder_replaces_a_previous_run_only_when_the_new_one_completes(tmp_path):
    from fuzzyarm.infra.files import MANIFEST, whole_folder

    study = tmp_path / "study"
    with whole_folder(study) as out:
        (out / "claims.json").write_text("old")
        (out / "old_only.csv").write_text("old")
    assert json.loads((study / MANIFEST).read_text())["files"] == {
        "claims.json": 3, "old_only.csv": 3}
    with pytest.raises(KeyboardInterrupt), whole_folder(study) as out:
        (out / "claims.json").write_text("new, half-written")
        raise KeyboardInterrupt
    assert sorted(p.name for p in study.iterdir()) == sorted([MANIFEST, "claims.json",
                                                              "old_only.csv"])
    assert (study / "claims.json").read_text() == "old"
    with whole_folder(study) as out:
        (out / "claims.json").write_text("new")
    assert sorted(p.name for p in study.iterdir()) == [MANIFEST, "claims.json"]
    assert [p.name for p in tmp_path.iterdir()] == ["study"]  # no sibling left behind


def test_whole_folder_repairs_what_a_killed_run_left(tmp_path):
    from fuzzyarm.infra.files import MANIFEST, whole_folder

    study, previous = tmp_path / "study", tmp_path / ".study.previous"
    previous.mkdir()
    (previous / MANIFEST).write_text("{}")
    (previous / "claims.json").write_text("complete")
    study.mkdir()
    (study / "steady_state.csv").write_text("partial")  # killed mid-run: no manifest
    with pytest.raises(RuntimeError), whole_folder(study):
        raise RuntimeError("this run fails too")
    assert (study / "claims.json").read_text() == "complete"
    assert not (study / "steady_state.csv").exists() and not previous.exists()


def test_whole_folder_refuses_folders_it_did_not_write(tmp_path, monkeypatch):
    from fuzzyarm.infra.files import whole_folder

    mine = tmp_path / "documents"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious")
    with pytest.raises(InputError, match="not a fuzzyarm result"), whole_folder(mine):
        pass
    assert (mine / "thesis.tex").read_text() == "precious"
    monkeypatch.chdir(mine)
    with pytest.raises(InputError, match="working folder"), whole_folder("."):
        pass
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="is a file"), whole_folder(tmp_path / "file"):
        pass


def test_whole_folder_removes_a_killed_runs_partial_folder(tmp_path):
    from fuzzyarm.infra.files import MANIFEST, PARTIAL, whole_folder

    study = tmp_path / "study"
    study.mkdir()
    (study / PARTIAL).write_text("")
    (study / "steady_state.csv").write_text("partial")
    with whole_folder(study) as out:
        (out / "claims.json").write_text("new")
    assert sorted(p.name for p in study.iterdir()) == [MANIFEST, "claims.json"]


def test_a_killed_study_command_leaves_the_previous_results(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    from fuzzyarm.infra.files import MANIFEST

    out = tmp_path / "teleop"
    command = [sys.executable, "-m", "fuzzyarm", "teleop", "study", "--quick",
               "--no-progress", "--out", str(out)]
    out.mkdir()
    (out / MANIFEST).write_text("{}")
    (out / "claims.json").write_text("the previous run")
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 60
    while not (tmp_path / ".teleop.previous").exists() and time.monotonic() < deadline:
        time.sleep(0.05)  # the run has set the previous results aside and started
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    # 130, or death by SIGINT, which a shell reports as 130 too: CPython ends that way,
    # although the command caught the KeyboardInterrupt and printed its line, when the kill
    # lands while a module is being imported (seen in numpy.ma's and in re's compiler)
    assert proc.returncode in (130, -signal.SIGINT), proc.returncode
    assert "interrupted" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["teleop"]
    assert (out / "claims.json").read_text() == "the previous run"


def test_a_kill_whose_interrupt_was_swallowed_still_completes_nothing(tmp_path, monkeypatch):
    """numba's compiler can swallow the KeyboardInterrupt of a SIGTERM: the stop mark
    still keeps the folder from completing, and the command says it was interrupted."""
    import threading

    import fuzzyarm.infra.files as files
    from fuzzyarm.cli import main
    from fuzzyarm.infra.files import MANIFEST, whole_folder

    monkeypatch.setattr(files, "_STOPPING", threading.Event())
    study = tmp_path / "study"
    with whole_folder(study) as out:
        (out / "claims.json").write_text("old")
    with pytest.raises(KeyboardInterrupt), whole_folder(study) as out:
        (out / "claims.json").write_text("new")
        files.stop()  # the interrupt itself never arrives here
    assert (study / "claims.json").read_text() == "old" and (study / MANIFEST).exists()
    assert main(["flc", "eval", "joint1_error_only", "--input", "e=0.001"]) == 130
