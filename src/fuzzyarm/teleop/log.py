"""The session log: one row per loop cycle, saved as CSV, NPZ or Parquet, reloaded, replayed,
summarised.

Columns (units: s, in, rad, µs; flags 0/1): ``t`` (scheduled cycle time), ``t_wall`` (when
the cycle started), the input sample the cycle used in the robot frame ``in_t``, ``in_x`` …
``in_gamma`` (NaN before the first), the task target ``target_<row>``, the commanded joint
angles after the cycle ``q1`` … ``qN``, the measured angles the cycle saw ``qm1`` … ``qmN``,
the actual task vector ``tip_<row>`` (positions of the true tip), ``error`` (position error
‖target − tip‖ [in]), ``compute_us`` (input to setpoint), ``jitter_us`` (start − deadline),
``input_us`` (reading the input source: the device emulator's work), ``arm_us`` (arm
simulation), ``missed`` (deadlines skipped after the cycle), the flags
``watchdog``, ``estop``, ``limit``, the singularity ``scale``, ``status`` (a ``STATUSES`` name
in CSV), and the FIKM's ``rho`` and ``oscillating`` (NaN for other solvers). Sessions with the
operator front end add ``operator`` (its state's code in ``teleop.operator.STATES``) and
``glitches`` (jump-rejected samples so far); sessions with setpoint smoothing add ``sp1`` …
``spN`` (the smoothed setpoint the arm last received [rad]).

A log is an input stream too (:func:`fuzzyarm.teleop.inputs.load_stream` reads ``in_*``), so a
session replays exactly from its own log.
"""

from __future__ import annotations

import csv
import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import FuzzyarmError, InputError, ParseError
from fuzzyarm.infra.files import atomic_write, dumps_json
from fuzzyarm.infra.optional import require
from fuzzyarm.teleop.safety import STATUS_CODE, STATUSES
from fuzzyarm.teleop.workspace import POSE_FIELDS

_TAG = "# fuzzyarm-teleop "


def log_columns(task_names, n: int, operator: bool = False,
                setpoints: bool = False) -> list[str]:
    """Column names of a log for a robot with task rows ``task_names`` and n joints; with
    ``operator`` the operator front end's ``operator`` (an ``operator.STATES`` code) and
    ``glitches`` (cumulative), with ``setpoints`` the smoothed setpoints ``sp1`` … ``spN``
    [rad] the arm received (both appended at the end)."""
    extra = (["operator", "glitches"] if operator else []) + \
        ([f"sp{j + 1}" for j in range(n)] if setpoints else [])
    return ["t", "t_wall", "in_t", *(f"in_{f}" for f in POSE_FIELDS),
            *(f"target_{r}" for r in task_names), *(f"q{j + 1}" for j in range(n)),
            *(f"qm{j + 1}" for j in range(n)), *(f"tip_{r}" for r in task_names), "error",
            "compute_us", "jitter_us", "input_us", "arm_us", "missed", "watchdog", "estop", "limit",
            "scale", "status", "rho", "oscillating", *extra]


@dataclass(eq=False)
class SessionLog:
    """Rows ``data`` (cycles, len(columns)) of a session and its ``meta`` (configuration and
    counters: robot, rate, realtime, samples received/rejected/clamped, non-finite holds,
    watchdog trips, final error …)."""

    columns: list[str]
    data: np.ndarray
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._index = {name: k for k, name in enumerate(self.columns)}

    @property
    def cycles(self) -> int:
        return len(self.data)

    def column(self, name: str) -> np.ndarray:
        """One column (cycles,); KeyError names the valid ones."""
        if name not in self._index:
            raise InputError(f"log has no column {name!r}; columns: {', '.join(self.columns)}")
        return self.data[:, self._index[name]]

    def columns_like(self, prefix: str) -> list[str]:
        return [c for c in self.columns if c.startswith(prefix)]

    @property
    def statuses(self) -> list[str]:
        return [STATUSES[int(c)] for c in self.column("status")]

    # ---- metrics ---------------------------------------------------------------------------
    def summary(self) -> dict:
        """The session's metrics (the ``fuzzyarm teleop --json`` object)."""
        meta = self.meta
        n = self.cycles
        err = self.column("error")
        tracked = err[np.isfinite(err)]
        compute = self.column("compute_us")
        jitter = self.column("jitter_us")
        starts = self.column("t_wall")
        rate = meta.get("rate", float("nan"))
        if n > 1 and starts[-1] > starts[0]:
            rate = (n - 1) / (starts[-1] - starts[0])
        codes = self.column("status").astype(int)
        counts = {STATUSES[c]: int(k) for c, k in zip(*np.unique(codes, return_counts=True),
                                                        strict=True)}

        def pct(values, q):
            return float(np.percentile(values, q)) if len(values) else None

        return {
            "robot": meta.get("robot"), "method": meta.get("method"),
            "scheme": meta.get("scheme"), "arm": meta.get("arm"), "servo": meta.get("servo"),
            "input": meta.get("input"), "realtime": meta.get("realtime"),
            "rate_target_hz": meta.get("rate"), "rate_hz": rate, "cycles": n,
            "duration": meta.get("duration"),
            "missed_deadlines": int(self.column("missed").sum()),
            "compute_us_p50": pct(compute, 50), "compute_us_p99": pct(compute, 99),
            "compute_us_max": float(compute.max()) if n else None,
            "jitter_us_p99": pct(jitter, 99), "arm_us_p50": pct(self.column("arm_us"), 50),
            "max_error": float(tracked.max()) if len(tracked) else None,
            "rms_error": float(np.sqrt(np.mean(tracked**2))) if len(tracked) else None,
            "final_error": meta.get("final_error"),
            "watchdog_trips": meta.get("watchdog_trips", 0),
            "limit_hits": int(self.column("limit").sum()),
            "samples_received": meta.get("samples_received", 0),
            "samples_rejected": meta.get("samples_rejected", 0),
            "samples_clamped": meta.get("samples_clamped", 0),
            "nonfinite_holds": counts.get("non-finite", 0),
            "samples_glitched": meta.get("samples_glitched", 0),
            "reacquisitions": meta.get("reacquisitions", 0),
            "operator_holds": meta.get("operator_holds", 0),
            "clutch_engagements": meta.get("clutch_engagements", 0),
            "ik_substeps": meta.get("ik_substeps", 1),
            "smoothing": meta.get("smoothing", "off"),
            "operator": meta.get("operator"), "device": meta.get("device"),
            "status_counts": counts,
            "status": "fault" if meta.get("fault") else (STATUSES[codes[-1]] if n else "ok"),
            "fault": meta.get("fault"),
        }

    # ---- persistence -----------------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Write the log atomically as ``.csv`` (status by name, a JSON header line),
        ``.npz`` or ``.parquet`` (:mod:`fuzzyarm.teleop.recording`)."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix == ".parquet":
            return save_parquet(self, path)
        if suffix == ".npz":
            buffer = io.BytesIO()
            np.savez_compressed(buffer, data=self.data, columns=np.array(self.columns),
                                meta=np.array(dumps_json(self.meta)))
            return atomic_write(path, buffer.getvalue())
        if suffix != ".csv":
            raise InputError(f"log {path}: use a .parquet, .csv or .npz file name")
        out = io.StringIO()
        out.write(_TAG + dumps_json(self.meta) + "\n")
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(self.columns)
        status = self._index["status"]
        for row in self.data:
            cells = [repr(float(v)) for v in row]
            cells[status] = STATUSES[int(row[status])]
            writer.writerow(cells)
        return atomic_write(path, out.getvalue())

    @classmethod
    def load(cls, path: str | os.PathLike) -> SessionLog:
        """Read a log written by :meth:`save`; malformed files name the line."""
        path = Path(path)
        if path.suffix.lower() == ".parquet":
            return load_parquet(path)
        try:
            if path.suffix.lower() == ".npz":
                with np.load(path, allow_pickle=False) as z:
                    return cls([str(c) for c in z["columns"]], np.asarray(z["data"], float),
                               json.loads(str(z["meta"])))
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise InputError(f"{path}: no such log file") from None
        except FuzzyarmError:
            raise
        except (OSError, ValueError, KeyError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: not a teleoperation log ({exc})") from None
        lines = text.splitlines()
        if not lines or not lines[0].startswith(_TAG):
            raise ParseError("not a teleoperation log (missing the '# fuzzyarm-teleop' "
                             "header)", str(path), 1, 1)
        try:
            meta = json.loads(lines[0][len(_TAG):])
        except json.JSONDecodeError as exc:
            raise ParseError(f"bad header: {exc.msg}", str(path), 1, exc.colno) from None
        rows = list(csv.reader(lines[1:]))
        if not rows:
            raise ParseError("no column header", str(path), 2, 1)
        columns = rows[0]
        if "status" not in columns:
            raise ParseError("no 'status' column", str(path), 2, 1)
        status = columns.index("status")
        data = np.empty((len(rows) - 1, len(columns)))
        for i, row in enumerate(rows[1:]):
            line = i + 3
            if len(row) != len(columns):
                raise ParseError(f"expected {len(columns)} fields, found {len(row)}",
                                 str(path), line, 1)
            try:
                code = STATUS_CODE[row[status]]
            except KeyError:
                raise ParseError(f"unknown status {row[status]!r}", str(path), line,
                                 1) from None
            try:
                data[i] = [code if k == status else float(v) for k, v in enumerate(row)]
            except ValueError:
                raise ParseError("a value is not a number", str(path), line, 1) from None
        return cls(columns, data, meta)


class Recorder:
    """Collects log rows in fixed-size chunks: O(1) per cycle and never a copy of the rows
    so far while the loop runs (a growing array's copy would stall a fast loop)."""

    CHUNK = 4096

    def __init__(self, columns: list[str]) -> None:
        self.columns = columns
        self.index = {name: k for k, name in enumerate(columns)}
        self._chunks: list[np.ndarray] = []
        self._used = self.CHUNK  # rows used in the newest chunk
        self.rows = 0
        self._next_chunk = self._new_chunk()

    def _new_chunk(self) -> np.ndarray:
        return np.full((self.CHUNK, len(self.columns)), np.nan)

    def next_row(self) -> np.ndarray:
        """A NaN-filled row to fill in (a view into the current chunk)."""
        if self._used == self.CHUNK:
            self._chunks.append(self._next_chunk)
            self._next_chunk = None
            self._used = 0
        elif self._next_chunk is None and self._used == self.CHUNK // 2:
            self._next_chunk = self._new_chunk()  # half-way: prepare the next one early
        row = self._chunks[-1][self._used]
        self._used += 1
        self.rows += 1
        return row

    def log(self, meta: dict) -> SessionLog:
        data = (np.concatenate(self._chunks)[:self.rows] if self._chunks
                else np.zeros((0, len(self.columns))))
        return SessionLog(list(self.columns), data, dict(meta))


# ---- Parquet (``--log FILE.parquet``; :mod:`fuzzyarm.teleop.recording` streams it) ------
META_KEY = b"fuzzyarm-teleop"


def pyarrow_modules():
    """(pyarrow, pyarrow.parquet), or an InputError naming the extra to install."""
    require("pyarrow", "dask", "a Parquet session log")
    import pyarrow as pa
    import pyarrow.parquet as pq

    return pa, pq


def arrow_table(columns: list[str], data: np.ndarray, meta: dict | None):
    """The Arrow table of log rows ``data`` (status by name), ``meta`` in its schema."""
    pa, _ = pyarrow_modules()
    arrays = []
    for k, name in enumerate(columns):
        if name == "status":
            names = np.array(STATUSES, dtype=object)[data[:, k].astype(int)]
            arrays.append(pa.array(names, type=pa.string()).dictionary_encode())
        else:
            arrays.append(pa.array(np.ascontiguousarray(data[:, k]), type=pa.float64()))
    table = pa.Table.from_arrays(arrays, names=list(columns))
    if meta is not None:
        table = table.replace_schema_metadata({META_KEY: dumps_json(meta).encode()})
    return table


def save_parquet(log: SessionLog, path: str | os.PathLike) -> Path:
    """Write ``log`` as a Parquet file, atomically (the metadata in the file's key-value
    metadata and the Arrow schema's)."""
    _, pq = pyarrow_modules()
    buffer = io.BytesIO()
    table = arrow_table(log.columns, log.data, log.meta)
    with pq.ParquetWriter(buffer, table.schema) as writer:
        writer.write_table(table)
        writer.add_key_value_metadata({META_KEY: dumps_json(log.meta).encode()})
    return atomic_write(Path(path), buffer.getvalue())


def load_parquet(path: str | os.PathLike) -> SessionLog:
    """A log written by :func:`save_parquet` or :class:`StreamingRecorder`."""
    _, pq = pyarrow_modules()
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such log file")
    try:
        table = pq.read_table(path)
        raw = (pq.read_metadata(path).metadata or {}).get(META_KEY)
    except Exception as exc:  # pyarrow raises many types for a damaged file
        raise ParseError(f"not a Parquet table ({exc})", str(path), 1, 1) from None
    if raw is None or "status" not in table.column_names:
        raise ParseError("not a teleoperation log (no 'fuzzyarm-teleop' metadata or no "
                         "status column)", str(path), 1, 1)
    data = np.empty((table.num_rows, table.num_columns))
    for k, name in enumerate(table.column_names):
        column = table.column(name)
        if name == "status":
            try:
                data[:, k] = [STATUS_CODE[s] for s in column.to_pylist()]
            except KeyError as exc:
                raise ParseError(f"unknown status {exc.args[0]!r}", str(path), 1, 1) from None
        else:
            data[:, k] = column.to_numpy(zero_copy_only=False)
    return SessionLog(list(table.column_names), data, json.loads(raw))
