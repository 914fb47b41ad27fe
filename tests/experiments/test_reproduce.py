"""The one-command reproduction, its report (report.html / report.md) and the FLC test-vector
study."""

from __future__ import annotations

import base64
import io
import json
from html.parser import HTMLParser

import matplotlib.pyplot as plt
import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments import flc_vectors
from fuzzyarm.experiments.reproduce import STUDIES, Study, reproduce
from fuzzyarm.infra.errors import DefinitionError, InputError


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
    claims = summary["studies"]["flc"]["claims"]  # keyed by id
    assert list(claims) == [f"flc.vectors.{file.removesuffix('.fcl')}"
                            for file in flc_vectors.VECTORS]
    assert all(claim["reproduced"] and claim["id"] == key for key, claim in claims.items())
    assert (tmp_path / "flc" / "vectors.csv").is_file()
    assert "| claim | reproduced | detail |" in (tmp_path / "SUMMARY.md").read_text()


def test_reproduce_rejects_unknown_study(tmp_path):
    with pytest.raises(InputError, match="unknown study"):
        reproduce(tmp_path, studies=["nope"])


# ---- the reproduction report -------------------------------------------------------------
VOID = {"meta", "img", "br", "hr", "link", "input", "col", "source"}


class _Checked(HTMLParser):
    """Collects images and claim rows; fails on unbalanced tags."""

    def __init__(self):
        super().__init__()
        self.stack, self.images, self.rows = [], [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs["src"])
        if tag == "tr" and attrs.get("class") in ("yes", "no"):
            self.rows.append(attrs["class"])
        if tag not in VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes {self.stack[-1:]}"
        self.stack.pop()


ONE_QUICK_RUN = pytest.mark.xdist_group("quick_run")  # its tests share one worker, so one run


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    return out, reproduce(out, quick=True, progress=False)


@ONE_QUICK_RUN
def test_quick_report_has_every_claim_every_figure_and_parses(quick_run):
    out, summary = quick_run
    assert not summary["failed"] and set(summary["studies"]) == set(STUDIES)
    page = _Checked()
    page.feed((out / "report.html").read_text(encoding="utf-8"))
    page.close()
    assert page.stack == []
    claims = [c for s in summary["studies"].values() for c in s["claims"].values()]
    assert page.rows == ["yes" if c["reproduced"] else "no" for c in claims]
    assert all(c["reason"] for c in claims if not c["reproduced"])  # what it depends on
    figures = [f for s in summary["studies"].values() for f in s["figures"]]
    assert len(page.images) == len(figures) >= 10
    for src in page.images:
        head, data = src.split(",", 1)
        assert head == "data:image/png;base64"  # embedded: no network, no side files
        image = plt.imread(io.BytesIO(base64.b64decode(data)), format="png")
        assert image.shape[0] > 50 and image.shape[1] > 50
    text = (out / "report.md").read_text(encoding="utf-8")
    for name, study in summary["studies"].items():
        for c in study["claims"].values():
            assert c["claim"].replace("|", "\\|") in text
        for f in study["figures"]:
            assert f"]({name}/{f['file']})" in text and f["command"] in text
    assert "Table 3" in text and "Table 11's legible column" in text
    assert "| FLC call" in text  # the performance section


@ONE_QUICK_RUN
def test_render_only_rebuilds_the_same_documents(quick_run, capsys):
    out, _ = quick_run
    before = {n: (out / n).read_bytes() for n in ("report.html", "report.md")}
    for n in before:
        (out / n).unlink()
    assert main(["reproduce", "--render-only", "--out", str(out)]) == 0
    assert {n: (out / n).read_bytes() for n in before} == before
    with pytest.raises(InputError, match="no saved results"):
        reproduce(out / "elsewhere", render_only=True)


@ONE_QUICK_RUN
def test_report_renders_in_a_real_browser(quick_run, headless_chromium, tmp_path):
    out, _ = quick_run
    page = headless_chromium.new_page(viewport={"width": 1200, "height": 900})
    page.goto((out / "report.html").as_uri())
    broken = page.evaluate("[...document.images].filter(i => !i.complete || "
                           "i.naturalWidth === 0).length")
    assert page.evaluate("document.images.length") >= 10 and broken == 0
    shot = page.screenshot(path=str(tmp_path / "first_screen.png"))
    pixels = plt.imread(io.BytesIO(shot), format="png")
    assert pixels.std() > 0.05  # text and tables, not a blank page


def test_a_failing_study_is_reported_and_the_others_complete(tmp_path, monkeypatch, capsys):
    code = tmp_path / "code"  # a module the worker processes can import too
    code.mkdir()
    (code / "fuzzyarm_test_boom.py").write_text(
        "from pathlib import Path\n\n\n"
        "def run_all(out_dir, quick=False, progress=True):\n"
        "    (Path(out_dir) / 'steady_state.csv').write_text('half a result')\n"
        "    raise RuntimeError('the plant exploded')\n")
    monkeypatch.syspath_prepend(str(code))
    monkeypatch.setitem(STUDIES, "boom", Study("fuzzyarm_test_boom", "A study that raises"))
    tmp_path = tmp_path / "results"
    assert main(["reproduce", "--only", "flc,boom", "--out", str(tmp_path),
                 "--no-progress"]) == 1
    captured = capsys.readouterr()
    assert "failed: boom" in captured.err and "the plant exploded" in captured.out
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["failed"] == ["boom"] and summary["studies"]["flc"]["status"] == "ok"
    assert not (tmp_path / "boom").exists()  # whole or absent
    page = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "This study failed" in page and "RuntimeError: the plant exploded" in page
    assert "4 of 4 claims reproduced" in page


def test_saved_results_are_reused_for_the_same_configuration(tmp_path):
    first = reproduce(tmp_path, studies=["flc"], progress=False)["studies"]["flc"]
    again = reproduce(tmp_path, studies=["flc"], progress=False)["studies"]["flc"]
    assert not first["cached"] and again["cached"] and again["claims"] == first["claims"]
    other = reproduce(tmp_path, studies=["flc"], quick=True, progress=False)["studies"]["flc"]
    forced = reproduce(tmp_path, studies=["flc"], quick=True, force=True,
                       progress=False)["studies"]["flc"]
    assert not other["cached"] and not forced["cached"]


@pytest.mark.slow
def test_side_by_side_quick_run_gives_the_same_verdicts_as_one_by_one(tmp_path, monkeypatch):
    import fuzzyarm.experiments.reproduce as rep

    together = reproduce(tmp_path / "a", studies=["flc", "fikm"], quick=True, progress=False)
    monkeypatch.setattr(rep, "_side_by_side", rep._one_by_one)
    alone = reproduce(tmp_path / "b", studies=["flc", "fikm"], quick=True, progress=False)
    for name in ("flc", "fikm"):
        assert ({k: c["detail"] for k, c in together["studies"][name]["claims"].items()}
                == {k: c["detail"] for k, c in alone["studies"][name]["claims"].items()})
