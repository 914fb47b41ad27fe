"""Shipped data: every controller, golden table and the tuning file are package resources."""

import pytest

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


TABLE_7 = {  # SPEC §4.2, rows c, columns dx NB NS ZE PS PB
    "NM": ("PB", "PS", "ZE", "NS", "NB"), "NS": ("PVB", "PM", "ZE", "NM", "NVB"),
    "ZE": ("ZE",) * 5, "PS": ("NVB", "NM", "ZE", "PM", "PVB"),
    "PM": ("NB", "NS", "ZE", "PS", "PB"),
}


def test_table7_is_the_reports_one_link_rule_base():
    from fuzzyarm.fuzzy import load

    ctl = load(shipped.controller("table7"))
    cells = {}
    for rule in ctl.rules:
        words = str(rule).split()  # IF c IS .. AND dx IS .. THEN dtheta IS ..
        c, dx, out = words[words.index("c") + 2], words[words.index("dx") + 2], words[-1]
        cells[(c, dx)] = out
    assert len(cells) == 25
    for row, outs in TABLE_7.items():
        for dx, out in zip(("NB", "NS", "ZE", "PS", "PB"), outs, strict=True):
            assert cells[(row, dx)] == out
    # at the centroids |dθ| = |dx| / |c| exactly, with sign(dθ) = sign(dx)·sign(c)
    for c in (-0.8, -0.3, 0.3, 0.8):
        for dx in (-0.04, -0.01, 0.01, 0.04):
            assert ctl.evaluate({"c": c, "dx": dx})["dtheta"] == pytest.approx(dx / c)
    assert ctl.evaluate({"c": 0.0, "dx": 0.04})["dtheta"] == 0.0


def test_the_one_link_demo_converges():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).parents[1] / "examples" / "fikm_one_link.py"
    spec = importlib.util.spec_from_file_location("fikm_one_link", path)
    demo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(demo)
    rows = demo.one_link(1.2, 10.0, cycles=12)
    assert abs(rows[-1][3]) < 1e-4 and abs(rows[0][3]) > 4
