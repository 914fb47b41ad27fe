"""Chunked tidy tables: exact round trips in CSV and Parquet, atomic parts, resume keys."""

import pytest

from fuzzyarm.infra.errors import ParseError
from fuzzyarm.infra.tables import ChunkedTable, parquet_available, read_table, write_rows

ROWS = [{"task": "0001:fikm:3", "x": 0.1 + 0.2, "n": 3, "ok": True, "note": None},
        {"task": "0000:dls", "x": -1e-300, "n": 4, "ok": False, "note": "unknown scheme"}]
FORMATS = ["csv", *(["parquet"] if parquet_available() else [])]


@pytest.mark.parametrize("fmt", FORMATS)
def test_parts_round_trip_exactly_and_finish_sorted(tmp_path, fmt):
    table = ChunkedTable(tmp_path / "parts", fmt=fmt)
    table.append(ROWS[:1])
    table.append([])  # nothing to write
    table.append(ROWS[1:])
    assert sorted(p.name for p in (tmp_path / "parts").iterdir()) == [
        f"part-000000.{fmt}", f"part-000001.{fmt}"]
    assert table.rows() == ROWS
    assert table.keys("task") == {"0001:fikm:3", "0000:dls"}
    path, rows = table.finish(tmp_path / "results", key="task")
    assert path.suffix == f".{fmt}" and rows == ROWS[::-1]
    assert read_table(path) == ROWS[::-1]
    table.clear()
    assert table.rows() == []


def test_a_damaged_csv_names_the_line(tmp_path):
    path = write_rows(ROWS, tmp_path / "t.csv")
    path.write_text(path.read_text() + "1,2\n")
    with pytest.raises(ParseError, match=":4:1: expected 5 fields"):
        read_table(path)
