"""Result writing: atomic files, strict JSON, figures."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fuzzyarm.errors import InputError
from fuzzyarm.files import atomic_write, dumps_json, save_figure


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
