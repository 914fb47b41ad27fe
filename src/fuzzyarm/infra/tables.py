"""Tidy result tables on disk that grow in atomic chunks and can be resumed.

A :class:`ChunkedTable` is a folder of part files, each one chunk of rows written atomically
(``part-000000.parquet`` when pyarrow is installed, else ``.csv``), so an interrupted sweep
leaves whole parts and never a half-written file. ``rows()`` reads every part back,
``keys(column)`` tells which tasks are already done (``--resume``), and ``finish(path)`` writes
the whole table as one file, sorted by a key column, atomically.

Values are numbers, strings, booleans or None (written as an empty CSV cell or a Parquet
null). CSV keeps floats exactly (``repr``) and reads back numbers, ``True``/``False`` and
empty cells; a string that looks like a number comes back as one, so give such columns text
that does not (``"#1"``, ``"fikm:3"``).
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.infra.files import atomic_write
from fuzzyarm.infra.optional import available


def parquet_available() -> bool:
    """True when pyarrow (``fuzzyarm[dask]``) is importable, for Parquet tables."""
    return available("pyarrow")


def _cell(value) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _parse(text: str):
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _columns(rows: Sequence[dict]) -> list[str]:
    return list(dict.fromkeys(key for row in rows for key in row))


def table_bytes(rows: Sequence[dict], fmt: str) -> bytes:
    """``rows`` as one CSV or Parquet file."""
    columns = _columns(rows)
    if fmt == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist([{c: row.get(c) for c in columns} for row in rows])
        buffer = io.BytesIO()
        pq.write_table(table, buffer)
        return buffer.getvalue()
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in columns])
    return out.getvalue().encode()


def read_table(path: str | os.PathLike) -> list[dict]:
    """Rows of a CSV or Parquet table written by this module."""
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        try:
            return pq.read_table(path).to_pylist()
        except Exception as exc:  # pyarrow raises many types for a damaged file
            raise ParseError(f"not a Parquet table ({exc})", str(path), 1, 1) from None
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the table ({exc})") from None
    reader = csv.reader(text.splitlines())
    header = next(reader, None)
    if header is None:
        return []
    rows = []
    for line, fields in enumerate(reader, start=2):
        if len(fields) != len(header):
            raise ParseError(f"expected {len(header)} fields, found {len(fields)}", str(path),
                             line, 1)
        rows.append({c: _parse(v) for c, v in zip(header, fields, strict=True)})
    return rows


class ChunkedTable:
    """A folder of atomically written parts (see the module docstring)."""

    def __init__(self, folder: str | os.PathLike, fmt: str | None = None) -> None:
        self.folder = Path(folder)
        self.fmt = fmt or ("parquet" if parquet_available() else "csv")
        if self.fmt not in ("parquet", "csv"):
            raise InputError(f"table format must be parquet or csv, got {self.fmt!r}")
        if self.fmt == "parquet" and not parquet_available():
            raise InputError("Parquet tables need pyarrow (pip install pyarrow)")

    def _parts(self) -> list[Path]:
        if not self.folder.is_dir():
            return []
        return sorted(self.folder.glob(f"part-*.{self.fmt}"))

    def append(self, rows: Sequence[dict]) -> Path | None:
        """Write ``rows`` as the next part, atomically (nothing for no rows)."""
        if not rows:
            return None
        parts = self._parts()
        number = int(parts[-1].stem.split("-")[1]) + 1 if parts else 0
        return atomic_write(self.folder / f"part-{number:06d}.{self.fmt}",
                            table_bytes(rows, self.fmt))

    def rows(self) -> list[dict]:
        """Every row of every part, in part order."""
        return [row for part in self._parts() for row in read_table(part)]

    def keys(self, column: str) -> set:
        """The values of ``column`` over the rows already written."""
        return {row.get(column) for row in self.rows()}

    def clear(self) -> None:
        """Remove the parts (a fresh sweep)."""
        for part in self._parts():
            part.unlink()

    def finish(self, path: str | os.PathLike, key: str | None = None) -> tuple[Path, list]:
        """All rows (sorted by ``key``) as one table file at ``path`` (extension from the
        format); returns the path and the rows."""
        rows = self.rows()
        if key is not None:
            rows.sort(key=lambda row: row.get(key))
        path = Path(path).with_suffix(f".{self.fmt}")
        return atomic_write(path, table_bytes(rows, self.fmt)), rows


def write_rows(rows: Iterable[dict], path: str | os.PathLike) -> Path:
    """``rows`` as one table file; the format from the extension (.csv or .parquet)."""
    path = Path(path)
    fmt = path.suffix.lstrip(".")
    if fmt not in ("csv", "parquet"):
        raise InputError(f"{path}: use a .csv or .parquet file name")
    return atomic_write(path, table_bytes(list(rows), fmt))
