"""The workbench's panels driven through their callbacks, without a browser (a server is
started, no client connects): runs, playback, uploads, saving, the FLC sliders and edits."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("viser")

from fuzzyarm.infra.shipped import controller
from fuzzyarm.ui import flc, simulate
from fuzzyarm.ui.app import Workbench, loopback


@dataclass
class Client:
    """Stands in for a viser client: keeps what the page sends it."""

    notes: list = field(default_factory=list)
    downloads: list = field(default_factory=list)

    def add_notification(self, title, body, **_):
        self.notes.append((title, body))

    def send_file_download(self, name, content):
        self.downloads.append((name, content))


def event(client, target=None):
    return SimpleNamespace(client=client, client_id=1, target=target)


def upload(name: str, content: bytes):
    return SimpleNamespace(value=SimpleNamespace(name=name, content=content))


@pytest.fixture()
def bench(tmp_path):
    page = Workbench(port=0, workdir=tmp_path)
    yield page
    page.close()


def run_and_wait(page, client) -> None:
    page.simulate._on_run(event(client))
    page.simulate.wait(120)
    assert not page.simulate.running


def test_run_playback_ghost_and_saving(bench, tmp_path):
    page, client = bench.simulate, Client()
    run_and_wait(bench, client)
    assert page.run is not None and not client.notes
    assert page.run.summary == simulate.run(simulate.SimForm()).summary | {
        "step_us": page.run.summary["step_us"]}
    assert "max error" in page.metrics.content
    page.frame.value = 120
    page._on_frame(event(client))
    assert page.playback.frame == 120 and "frame 120" in page.now.content
    page._on_play(event(client))
    time.sleep(0.5)
    assert page.playback.playing and page.playback.frame > 120
    page._on_play(event(client))
    page._on_keep_ghost(event(client))
    assert page.ghost is page.run and "ghost" in page.metrics.content
    page.t_end.value = 6.0
    run_and_wait(bench, client)
    assert page.ghost is not page.run and page.run.summary["cycles"] == 240

    page.every.value = 10
    page.diagnostics.value = "step_us"
    page.save_name.value = "kept.npz"
    page._on_save(event(client))
    saved = simulate.load_run(tmp_path / "kept.npz")
    assert saved.result.cycles == 24 and list(saved.result.diagnostics) == ["step_us"]
    for name in ("../out.csv", "/tmp/out.csv", "sub/out.csv", "out.txt"):
        page.save_name.value = name
        page._on_save(event(client))
        assert client.notes[-1][0] == "Save"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.npz"]
    page.save_name.value = "run.json"
    page._on_download(event(client))
    assert client.downloads[-1][0] == "run.json"
    page.saved.options = page._saved_runs()
    page.saved.value = "kept.npz"
    page._on_load(event(client))
    assert page.run.result.cycles == 24 and page.playback.frames == 25


def test_bad_input_is_a_notification_and_the_page_stays(bench):
    page, client = bench.simulate, Client()
    run_and_wait(bench, client)
    shown = page.run
    page.target.value = "1e308, 0"
    run_and_wait(bench, client)
    assert client.notes[-1][0] == "Run failed" and page.run is shown
    page.target.value = ""
    page.rate.value = 0.0
    run_and_wait(bench, client)
    assert client.notes[-1][0] == "Run failed"
    page._on_robot_file(event(client, upload("r.yaml", b"lengths: [1, 2")))
    assert client.notes[-1][0] == "Robot file rejected"
    page._on_run_file(event(client, upload("r.csv", b"t\n1\n")))
    assert client.notes[-1][0] == "Run file rejected" and page.run is shown


def test_one_run_at_a_time_and_cancel(bench):
    page, client = bench.simulate, Client()
    page.t_end.value = 400.0
    page._on_run(event(client))
    page._on_run(event(client))
    assert client.notes[-1][0] == "Busy"
    page._cancel.set()
    page.wait(60)
    assert page.run is None and "cancelled" in page.status.content


def test_uploaded_robot_and_dragging(bench):
    page, client = bench.simulate, Client()
    page._on_robot_file(event(client, upload("arm.yaml", b"name: arm\ntype: planar\n"
                                                          b"lengths: [30, 30]\n"
                                                          b"q_home: [0.3, 0.9]\n")))
    assert page.robot.value == simulate.FILE and client.notes[-1][0] == "Robot loaded"
    gizmo = SimpleNamespace(position=tuple(np.array([35.0, 20.0, 0.0]) * 0.0254))
    page._on_gizmo(event(client, gizmo), "q0")
    q0 = np.array([float(v) for v in page.q0.value.split(",")])
    np.testing.assert_allclose(page.uploaded_robot.fk(q0), [35.0, 20.0], atol=0.01)
    page._on_gizmo(event(client, gizmo), "target")
    assert page.target.value == "35.0000, 20.0000"
    run_and_wait(bench, client)
    assert page.run.robot.name == "arm" and page.run.summary["status"] == "ok"


def test_flc_sliders_edits_uploads_and_saving(bench, tmp_path):
    page, client = bench.flc, Client()
    page.shipped.value = "friction/pd_tuning"
    page._on_shipped(event(client))
    assert page.ctl.name == flc.load_shipped("friction/pd_tuning").name
    slider = page._sliders["ae"]
    slider.value = 0.1
    page._on_slider(event(client, slider))
    expected = flc.load_shipped("friction/pd_tuning").evaluate({"ae": 0.1, "vn": 1.0})
    assert page.evaluation.outputs == expected
    assert f"kp = {expected['kp']:.12g}" in page.output_text.content
    assert "| rule | degree |" in page.fired.content

    page.edit_var.value = "ae"
    page._on_edit_var(event(client))
    before = page.surface.image.copy() if hasattr(page.surface.image, "copy") else None
    page.term_params.value = "0 0.3"  # term S of ae, widened
    page._on_apply_term(event(client))
    assert client.notes[-1][0] == "Term changed"
    assert page.evaluation.outputs != expected
    if before is not None:
        assert not np.array_equal(before, page.surface.image)
    page.term_params.value = "0.3 0.1 oops"
    page._on_apply_term(event(client))
    assert client.notes[-1][0] == "Term not changed"

    page.rule_number.value = 1
    page.rule_text.value = "IF nonsense"
    page._on_apply_rule(event(client))
    assert client.notes[-1][0] == "Rule not changed"
    page.save_name.value = "edited.fll"
    page._on_save(event(client))
    back = flc.load_upload("edited.fll", (tmp_path / "edited.fll").read_bytes())
    assert back.evaluate({"ae": 0.1, "vn": 1.0}) == page.ctl.evaluate({"ae": 0.1, "vn": 1.0})
    page.save_name.value = "../edited.fcl"
    page._on_save(event(client))
    assert client.notes[-1][0] == "Save"
    page.save_name.value = "x.fis"
    page._on_download(event(client))
    assert client.downloads[-1][0] == "x.fis"

    page._on_upload(event(client, upload("bad.fcl", b"FUNCTION_BLOCK x\nVAR_INPUT")))
    assert client.notes[-1][0] == "Controller rejected"
    page._on_upload(event(client, upload("speed.fcl", controller("speed").read_bytes())))
    assert page.ctl.name == "speed" and set(page._sliders) == {"speed"}

    page._on_compile(event(client))
    page._compile_worker.join(120)
    assert "max error" in page.compiled.content


def test_loopback_hosts():
    assert loopback("127.0.0.1") and loopback("localhost") and loopback("::1")
    assert not loopback("0.0.0.0") and not loopback("192.168.1.2")
