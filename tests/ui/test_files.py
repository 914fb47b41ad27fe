"""The workbench writes only plain names inside its work folder; uploads are size-checked."""

from __future__ import annotations

import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.ui.files import check_upload, inside, listed, text_of


def test_plain_names_inside_the_work_folder(tmp_path):
    assert inside(tmp_path, "run.csv", (".csv",)) == (tmp_path / "run.csv").resolve()
    assert inside(tmp_path, " a b.CSV ", (".csv",)).name == "a b.CSV"


@pytest.mark.parametrize("name", ["../run.csv", "/tmp/run.csv", "sub/run.csv", "sub\\run.csv",
                                  ".run.csv", "", "   ", "run.txt", "run", "..", "a\x00.csv"])
def test_anything_else_is_refused(tmp_path, name):
    with pytest.raises(InputError):
        inside(tmp_path, name, (".csv",))


def test_a_link_out_of_the_folder_is_refused(tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    work = tmp_path / "work"
    work.mkdir()
    (work / "link.csv").symlink_to(outside / "target.csv")
    with pytest.raises(InputError):
        inside(work, "link.csv", (".csv",))


def test_listing(tmp_path):
    for name in ("b.csv", "a.NPZ", ".hidden.csv", "c.txt"):
        (tmp_path / name).write_text("")
    (tmp_path / "d.csv").mkdir()
    assert listed(tmp_path, (".csv", ".npz")) == ["a.NPZ", "b.csv"]
    assert listed(tmp_path / "missing", (".csv",)) == []


def test_uploads():
    assert check_upload("c.FCL", b"x", (".fcl",), 10) == ".fcl"
    for name, content in [("c.fcl", b""), ("c.fcl", b"x" * 11), ("c.txt", b"x")]:
        with pytest.raises(InputError):
            check_upload(name, content, (".fcl",), 10)
    assert text_of("c", "\ufeffé".encode()) == "é"
    with pytest.raises(InputError):
        text_of("c", b"\xff\xfe")
