"""Shipped data: every controller, golden table and the tuning file are package resources."""

from fuzzyarm import __version__, shipped
from fuzzyarm.cli import main


def test_every_shipped_file_exists_inside_the_package():
    assert shipped.DATA.name == "data" and shipped.DATA.parent.name == "fuzzyarm"
    for name in shipped.CONTROLLERS:
        assert shipped.controller(name).is_file()
        assert shipped.controller(name + ".fcl") == shipped.controller(name)
        assert shipped.summary(name).endswith((".", ")"))
    for stem in ("speed", "joint1_error_only", "fikm_element", "amplification"):
        assert shipped.golden(stem).is_file()
    assert shipped.TUNED.is_file()


def test_flc_examples_lists_and_copies(tmp_path, capsys):
    assert main(["flc", "examples"]) == 0
    out = capsys.readouterr().out
    for name in shipped.CONTROLLERS:
        assert name in out
    assert main(["flc", "examples", "--copy", str(tmp_path / "ctl")]) == 0
    copied = sorted(p.relative_to(tmp_path / "ctl").as_posix()
                    for p in (tmp_path / "ctl").rglob("*.fcl"))
    assert copied == sorted(shipped.CONTROLLERS.values())
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["flc", "examples", "--copy", str(blocker / "x")]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_names_work_where_files_are_expected(tmp_path, capsys):
    assert main(["flc", "eval", "joint1_error_only", "--input", "e=0.001", "--json"]) == 0
    assert '"u": 0.12807' in capsys.readouterr().out
    assert main(["flc", "convert", "friction/pd_tuning", str(tmp_path / "t.fis")]) == 0
    assert main(["flc", "eval", "joint1", "--input", "e=0"]) == 2
    assert "not a shipped controller" in capsys.readouterr().err


def test_the_version_has_one_source(capsys):
    import pytest

    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"fuzzyarm {__version__}"
