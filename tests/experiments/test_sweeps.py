"""Sweeps: the same table on every executor, errors recorded, worker loss survived, resume."""

from __future__ import annotations

import os
import threading
import time

import numpy as np
import pytest

from fuzzyarm.cli import main
from fuzzyarm.experiments.sweeps import (
    FikmSweep,
    FrictionSweep,
    fikm_task,
    friction_task,
    parse_param,
    plant_at,
    run_sweep,
    warm_up_fikm,
)
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.executor import Executor, make_executor
from fuzzyarm.infra.tables import ChunkedTable, read_table

SPEC = FikmSweep(robot="planar3", trajectories=40, methods=("fikm:3", "dls"), seed=5)


def sweep(executor, out, spec=SPEC, tasks=None, **kw):
    return run_sweep(spec.tasks() if tasks is None else tasks, fikm_task, spec, executor, out,
                     spec.describe, progress=False, **kw)


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    warm_up_fikm(SPEC)
    return sweep(make_executor("serial"), tmp_path_factory.mktemp("serial"))["rows"]


def test_trajectories_are_feasible_and_every_row_is_complete(serial_rows):
    assert len(serial_rows) == 80
    assert {r["status"] for r in serial_rows} <= {"ok", "joint-limit"}
    kinds = {r["kind"] for r in serial_rows}
    assert kinds == {"linear", "ellipse3"}
    fikm = [r for r in serial_rows if r["method"] == "fikm:3"]
    dls = [r for r in serial_rows if r["method"] == "dls"]
    assert np.median([r["max_error"] for r in dls]) < np.median([r["max_error"] for r in fikm])
    assert all(r["final_error"] < 1e-2 for r in dls)


@pytest.mark.parametrize("kind", ["local", "dask"])
def test_the_table_is_the_same_on_every_executor(serial_rows, tmp_path, kind):
    if kind == "dask":
        pytest.importorskip("distributed")
    rows = sweep(make_executor(kind, workers=2), tmp_path)["rows"]
    assert rows == serial_rows


def test_a_task_that_raises_is_recorded_and_the_rest_complete(tmp_path):
    tasks = [*SPEC.tasks()[:6], ("9999999:fikm:9", 3, "fikm:9")]  # scheme 9 does not exist
    result = sweep(make_executor("local", workers=2), tmp_path, tasks=tasks)
    assert len(result["rows"]) == 7
    [bad] = result["errors"]
    assert bad["task"] == "9999999:fikm:9" and bad["trajectory"] == 3
    assert "unknown scheme" in bad["error"]
    assert sum(r["status"] == "ok" for r in result["rows"]) == 6


def test_losing_a_dask_worker_mid_sweep_loses_no_row(tmp_path):
    pytest.importorskip("distributed")
    # long runs (20 s at 100 Hz, ~30 ms each): the sweep lasts seconds on two workers
    spec = FikmSweep(robot="sm2", trajectories=200, methods=("fikm:3",), rate=100.0,
                     t_end=20.0, seed=2)
    warm_up_fikm(spec)
    executor = make_executor("dask", workers=2)
    killed = []

    def kill_one_worker():
        time.sleep(1.0)
        os.kill(victim, 9)
        killed.append(len(ChunkedTable(tmp_path / "parts").rows()))

    with executor:
        victim = sorted(executor.client.run(os.getpid).values())[0]
        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        result = run_sweep(spec.tasks(), fikm_task, spec, executor, tmp_path, spec.describe,
                           progress=False)
        killer.join()
    assert killed and killed[0] < 200  # the worker died while tasks were left
    assert len(result["rows"]) == 200 and not result["errors"]
    assert sorted(r["trajectory"] for r in result["rows"]) == list(range(200))


class Interrupted(Executor):
    """A serial executor that is interrupted (Ctrl-C) after ``after`` tasks."""

    def __init__(self, after: int) -> None:
        super().__init__()
        self.after = after

    def _map(self, fn, tasks, shared, done, record):
        def stop_after(i, result):
            done(i, result)
            if i + 1 >= self.after:
                raise KeyboardInterrupt

        return super()._map(fn, tasks, shared, stop_after, record)


def test_resume_after_an_interruption_gives_the_uninterrupted_table(serial_rows, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        sweep(Interrupted(after=25), tmp_path)
    assert len(ChunkedTable(tmp_path / "parts").rows()) == 25  # nothing finished is lost
    result = sweep(make_executor("serial"), tmp_path, resume=True)
    assert result["skipped"] == 25
    assert result["rows"] == serial_rows
    assert read_table(result["table"]) == serial_rows


def test_friction_grid_rows_and_parameters(tmp_path):
    spec = FrictionSweep(controllers=("pd", "fuzzy-e"),
                         params=(parse_param("friction_scale=0.8:1.2:2"),
                                 parse_param("friction_model=lugre,stribeck")))
    result = run_sweep(spec.tasks(), friction_task, spec, make_executor("serial"), tmp_path,
                       spec.describe, progress=False)
    rows = result["rows"]
    assert len(rows) == 8 and not result["errors"]
    row = rows[0]
    for j in (1, 2, 3):
        for d in ("n1n2", "n2n1"):
            assert f"ss_deg_j{j}_{d}" in row and f"hunting_j{j}_{d}" in row
    assert {r["friction_model"] for r in rows} == {"lugre", "stribeck"}
    high = [r["ss_deg_j1"] for r in rows if r["friction_scale"] == 1.2]
    assert all(np.isfinite(high))


def test_plant_parameters_map_onto_the_joint_plant():
    plant = plant_at({"encoder_bits": 12.0, "control_rate": 300.0, "payload": 3.0})
    assert plant.encoder_counts == 4096 and plant.control_rate == 300.0
    assert plant.physics_rate % plant.control_rate == 0 and plant.physics_rate >= 5000
    assert plant_at({"friction_model": "karnopp"}).friction.params.model == "karnopp"
    assert parse_param("sensor=motor,link") == ("sensor", ("motor", "link"))
    assert plant_at({"sensor": "link"}).sensed_index == 4
    for text, message in (("friction_scale", "expected NAME"), ("mass=1:2:3", "valid names"),
                          ("payload=1:2:0", "LO:HI:N"), ("payload=a,b", "LO:HI:N"),
                          ("friction_model=ice", "'ice' is not valid"), ("payload=nan", "finite"),
                          ("sensor=elbow", "valid: motor, link")):
        with pytest.raises(InputError, match=message):
            parse_param(text)


def test_retuning_at_each_point_uses_the_tuner(tmp_path):
    spec = FrictionSweep(controllers=("pd",), params=(parse_param("payload=2"),),
                         retune=True, budget=3)
    [row] = run_sweep(spec.tasks(), friction_task, spec, make_executor("serial"), tmp_path,
                      spec.describe, progress=False)["rows"]
    assert row["retuned"] is True and np.isfinite(row["ss_deg_j1"])


def test_sweep_commands_write_tables_and_figures(tmp_path, capsys):
    out = tmp_path / "fikm"
    assert main(["sweep", "fikm", "--robot", "planar2", "--trajectories", "4", "--method",
                 "fikm,dls", "--scheme", "1,3", "--executor", "serial", "--out", str(out),
                 "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "12 rows" in text and "fikm:1" in text and "dls" in text
    assert (out / "errors.png").is_file() and list(out.glob("results.*"))
    out = tmp_path / "friction"
    assert main(["sweep", "friction", "--controller", "pd", "--param", "payload=1,3",
                 "--executor", "serial", "--out", str(out), "--no-progress"]) == 0
    assert "2 rows" in capsys.readouterr().out and (out / "steady_state.png").is_file()


@pytest.mark.parametrize("argv,message", [
    (["sweep", "fikm", "--trajectories", "0"], "error: --trajectories must be a whole number"),
    (["sweep", "fikm", "--method", "magic"], "unknown IK method"),
    (["sweep", "fikm", "--method", "dls", "--scheme", "2", "--rate", "-1"],
     "error: --rate must be in (0, 10000] Hz"),
    (["sweep", "friction", "--controller", "bang-bang"], "error: --controller 'bang-bang'"),
    (["sweep", "friction", "--param", "payload"], "error: --param: expected NAME"),
    (["sweep", "friction", "--param", "payload=1", "--param", "payload=2"],
     "error: --param: each parameter once"),
    (["sweep", "friction", "--budget", "1", "--retune"], "error: --budget must be"),
    (["sweep", "fikm", "--executor", "local", "--scheduler", "tcp://x:1"],
     "error: --scheduler needs --executor dask"),
])
def test_sweep_mistakes_are_one_line_errors(tmp_path, capsys, argv, message):
    code = main([*argv, "--out", str(tmp_path), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
