"""Parquet session logs: round trip, pandas, replay, the streaming recorder and the soak parts."""

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.teleop import ReplaySource, SessionConfig, SessionLog, build_loop, load_stream
from fuzzyarm.teleop import loop as loop_module

pq = pytest.importorskip("pyarrow.parquet")

from fuzzyarm.teleop.recording import (  # noqa: E402
    META_KEY,
    StreamingRecorder,
    load_parquet,
    load_stream_parquet,
    save_parquet,
)
from fuzzyarm.teleop.soak import RssMonitor, soak_summary  # noqa: E402


@pytest.fixture(scope="module")
def session_log():
    config = SessionConfig(robot="sm2-planar3", rate=30.0, scheme=3)
    return build_loop(config).run(4.0)


def test_parquet_round_trip_keeps_rows_columns_statuses_and_metadata(session_log, tmp_path):
    path = save_parquet(session_log, tmp_path / "s.parquet")
    back = load_parquet(path)
    assert back.columns == session_log.columns and back.meta == session_log.meta
    np.testing.assert_array_equal(back.data, session_log.data)
    assert back.statuses == session_log.statuses
    assert back.summary() == session_log.summary()
    table = pq.read_table(path)
    assert table.schema.field("status").type.value_type == "string"
    assert META_KEY in pq.read_metadata(path).metadata


def test_pandas_reads_a_parquet_log(session_log, tmp_path):
    pd = pytest.importorskip("pandas")
    path = save_parquet(session_log, tmp_path / "s.parquet")
    frame = pd.read_parquet(path)
    assert frame.shape == session_log.data.shape
    assert list(frame["status"].astype(str)) == session_log.statuses
    np.testing.assert_array_equal(frame["error"].to_numpy(), session_log.column("error"))


def test_a_parquet_log_is_a_replay_stream_like_its_csv(session_log, tmp_path):
    csv = session_log.save(tmp_path / "s.csv")
    parquet = save_parquet(session_log, tmp_path / "s.parquet")
    t_csv, poses_csv = load_stream(csv)
    t_pq, poses_pq = load_stream_parquet(parquet)
    np.testing.assert_array_equal(t_pq, t_csv)
    np.testing.assert_array_equal(poses_pq, poses_csv)
    replay = ReplaySource(t_pq, poses_pq)
    assert replay.latest(t_pq[3]).seq == 3


def test_parquet_errors_name_the_file(tmp_path):
    with pytest.raises(InputError, match="no such log file"):
        load_parquet(tmp_path / "missing.parquet")
    (tmp_path / "junk.parquet").write_bytes(b"not parquet at all")
    with pytest.raises(ParseError, match=r"junk\.parquet:1:1: not a Parquet table"):
        load_parquet(tmp_path / "junk.parquet")
    import pyarrow as pa

    pq.write_table(pa.table({"a": [1.0]}), tmp_path / "other.parquet")
    with pytest.raises(ParseError, match="not a teleoperation log"):
        load_parquet(tmp_path / "other.parquet")
    with pytest.raises(InputError, match="cannot write"):
        StreamingRecorder(["t", "status"], tmp_path / "no" / "such" / "dir" / "x.parquet")


def test_streaming_recorder_writes_every_row_and_keeps_only_a_tail(tmp_path):
    columns = ["t", "error", "status"]
    rec = StreamingRecorder(columns, tmp_path / "big.parquet", keep=100)
    n = 3 * StreamingRecorder.CHUNK + 17
    for k in range(n):
        row = rec.next_row()
        row[0], row[1], row[2] = k * 1e-3, k % 7, k % 2
        assert len(rec._tail) <= 2  # what stays in memory: the newest chunks
    log = rec.log({"robot": "test"})
    assert log.data.shape == (100, 3) and log.data[-1, 0] == pytest.approx((n - 1) * 1e-3)
    back = load_parquet(tmp_path / "big.parquet")
    assert back.cycles == n and back.meta["rows_on_disk"] == n and back.meta["robot"] == "test"
    np.testing.assert_array_equal(back.column("error"), np.arange(n) % 7)
    assert back.statuses[:2] == ["ok", "decelerating"]
    assert not (tmp_path / "big.parquet.partial").exists()


def test_soak_parts_on_a_short_streamed_session(tmp_path, monkeypatch):
    path = tmp_path / "soak.parquet"
    monkeypatch.setattr(loop_module, "Recorder", lambda columns: StreamingRecorder(columns,
                                                                                   path))
    loop = build_loop(SessionConfig(robot="sm2", rate=1000.0))
    memory = iter(range(100, 200))
    monitor = RssMonitor(every=0.5, read=lambda: next(memory) * 2**20)
    log = loop.run(3.0, on_cycle=monitor)
    assert isinstance(log, SessionLog) and log.meta["rows_on_disk"] == 3000
    assert [t for t, _ in monitor.samples] == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    figures = soak_summary(path, monitor.samples, warm_up=1.0)
    assert figures["cycles"] == 3000 and figures["missed_deadlines"] == 0
    assert figures["rss_mb_start"] == 102 and figures["rss_growth_mb"] == 3
    assert 0 < figures["log_mb"] < 5 and figures["compute_us_p99"] > 0
