"""Session logs as Parquet (``--log FILE.parquet``), a replay stream from one, and a recorder
that streams rows to disk so an hours-long session keeps a flat memory footprint.

A Parquet log has one row per cycle with the columns of the CSV/NPZ log (float64; ``status``
as its name, a dictionary-encoded string) and the session's metadata as JSON under the schema
metadata key ``fuzzyarm-teleop`` — ``pandas.read_parquet`` reads it as a table, pyarrow gives
the metadata too. Needs pyarrow (``pip install 'fuzzyarm[dask]'``). ``save_parquet`` and
``load_parquet`` live in :mod:`fuzzyarm.teleop.log` (``SessionLog.save``/``load`` use them)
and are re-exported here.
"""

from __future__ import annotations

import math
import os
import queue
import threading
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.infra.files import dumps_json
from fuzzyarm.teleop.log import (
    META_KEY,
    SessionLog,
    arrow_table,
    load_parquet,
    pyarrow_modules,
    save_parquet,
)
from fuzzyarm.teleop.workspace import POSE_FIELDS

__all__ = ["META_KEY", "StreamingRecorder", "load_parquet", "load_stream_parquet",
           "save_parquet"]


def load_stream_parquet(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Times (N,) [s] and poses (N, 5) of the input samples of a Parquet log (``--input
    replay FILE.parquet``): one row per distinct input time, in order."""
    log = load_parquet(path)
    t = log.column("in_t")
    poses = np.column_stack([log.column(f"in_{f}") for f in POSE_FIELDS])
    keep = np.isfinite(t)
    keep[1:] &= t[1:] != t[:-1]
    t, poses = t[keep], poses[keep]
    if len(t) == 0:
        raise ParseError("the log has no input samples", str(path), 1, 1)
    if np.any(np.diff(t) <= 0):
        raise ParseError("input times must increase", str(path), 1, 1)
    return t.copy(), poses.copy()


class StreamingRecorder:
    """A drop-in for the loop's :class:`~fuzzyarm.teleop.log.Recorder` that writes every
    filled chunk of rows as a Parquet row group to ``path`` from a background thread, so
    memory stays flat however long the session runs. ``log(meta)`` waits for the writer,
    finishes the file with the metadata, and returns a :class:`SessionLog` of the last
    ``keep`` rows (the file has them all; ``meta["rows_on_disk"]`` counts them)."""

    CHUNK = 4096

    def __init__(self, columns: list[str], path: str | os.PathLike, keep: int = 4096) -> None:
        _, pq = pyarrow_modules()
        self.columns, self.path, self.keep = list(columns), Path(path), int(keep)
        self.index = {name: k for k, name in enumerate(self.columns)}
        self.rows = 0
        self._chunk, self._spare = self._new_chunk(), None
        self._used = 0
        self._tail: list[np.ndarray] = []
        self._partial = self.path.with_name(self.path.name + ".partial")
        schema = arrow_table(self.columns, np.zeros((0, len(self.columns))), None).schema
        try:
            self._writer = pq.ParquetWriter(self._partial, schema)
        except OSError as exc:
            raise InputError(f"`log` {self.path}: cannot write ({exc})") from None
        self._queue: queue.Queue = queue.Queue()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._write, name="teleop-log", daemon=True)
        self._thread.start()

    def _write(self) -> None:
        while (chunk := self._queue.get()) is not None:
            try:
                self._writer.write_table(arrow_table(self.columns, chunk, None))
            except Exception as exc:  # reported by log()
                self._error = exc

    def next_row(self) -> np.ndarray:
        """A NaN-filled row to fill in (a view into the current chunk)."""
        if self._used == self.CHUNK:
            self._hand_over(self._chunk)
            self._chunk = self._spare if self._spare is not None else self._new_chunk()
            self._spare, self._used = None, 0
        elif self._spare is None and self._used == self.CHUNK // 2:
            self._spare = self._new_chunk()  # half-way: prepare the next one early
        row = self._chunk[self._used]
        self._used += 1
        self.rows += 1
        return row

    def _new_chunk(self) -> np.ndarray:
        return np.full((self.CHUNK, len(self.columns)), np.nan)

    def _hand_over(self, chunk: np.ndarray) -> None:
        """Queue a chunk for the writer (never reused: the writer may still read it)."""
        self._queue.put(chunk)
        self._tail = [*self._tail, chunk][-(math.ceil(self.keep / self.CHUNK) + 1):]

    def log(self, meta: dict) -> SessionLog:
        if self._used:
            self._hand_over(self._chunk[:self._used])
        self._queue.put(None)
        self._thread.join()
        meta = {**meta, "rows_on_disk": self.rows, "log": str(self.path)}
        self._writer.add_key_value_metadata({META_KEY: dumps_json(meta).encode()})
        self._writer.close()
        if self._error is not None:
            raise InputError(f"{self.path}: cannot write the log ({self._error})")
        os.replace(self._partial, self.path)
        data = (np.concatenate(self._tail)[-self.keep:] if self._tail
                else np.zeros((0, len(self.columns))))
        return SessionLog(list(self.columns), data, meta)
