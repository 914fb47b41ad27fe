"""The record of one closed-loop run, saved and reloaded as CSV, JSON or NPZ (atomically).

States (``t``, ``x_ref``, ``x``, ``q``) have N+1 samples k = 0…N (t_k = k/f_c); commands
(``dx``, ``dq``) and the solver ``diagnostics`` have N, one per cycle: cycle k sees x_k and
commands dx_k = x_ref(t_{k+1}) − x_k, dq_k. Lengths in the robot unit (inches), angles in
radians, times in seconds; ``diagnostics["step_us"]`` is each solver step's compute time [µs].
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
from fuzzyarm.sim.metrics import INCH, tracking_metrics

STATUSES = ("ok", "unreachable", "joint-limit", "nan")
_ARRAYS = ("t", "x_ref", "x", "q", "dx", "dq")
_CSV_TAG = "# fuzzyarm-sim "


@dataclass(frozen=True, eq=False)
class SimResult:
    """Arrays of one run plus its ``status`` (one of ``STATUSES``) and configuration."""

    t: np.ndarray
    x_ref: np.ndarray
    x: np.ndarray
    q: np.ndarray
    dx: np.ndarray
    dq: np.ndarray
    diagnostics: dict[str, np.ndarray]
    status: str
    robot_name: str
    method: str
    config: dict = field(default_factory=dict)

    @property
    def cycles(self) -> int:
        """Number of controller cycles N (= t_end·f_c in mode 2)."""
        return len(self.dq)

    @property
    def position_rows(self) -> tuple[int, ...]:
        """Task rows that are positions."""
        return tuple(self.config.get("position_rows", range(self.x.shape[1])))

    @property
    def error(self) -> np.ndarray:
        """Position error vectors x_ref − x (N+1, len(position_rows))."""
        rows = list(self.position_rows)
        return self.x_ref[:, rows] - self.x[:, rows]

    def metrics(self, tol: float | None = None) -> dict:
        """max_error [in], integral_error [in·s], final_error [in], settling_time [s after
        t_set, None if never within ``tol``; default 0.01 in, in the robot's unit], path
        deviation / time lag, oscillation flag, status and step_us (median solver step time
        [µs]); lengths in the robot's unit."""
        if len(self.t) < 2:
            raise InputError("simulation result has no cycles to evaluate")
        if tol is None:  # 0.01 in, in the run's unit
            tol = 0.01 * INCH.get(self.config.get("unit", "in"), 1.0)
        out = tracking_metrics(self.t, self.x_ref, self.x, self.position_rows,
                               float(self.config.get("t_set", self.t[-1])), tol,
                               float(self.config.get("l_max", 1.0)),
                               self.diagnostics.get("n_flags"),
                               self.config.get("rotation_rows", ()))
        steps = self.diagnostics.get("step_us")
        out["status"] = self.status
        out["step_us"] = float(np.median(steps)) if steps is not None and len(steps) else None
        out["cycles"] = self.cycles
        if "limit_clamps" in self.config:  # runs saved before the count have none
            out["limit_clamps"] = int(self.config["limit_clamps"])
        return out

    # ---- persistence ---------------------------------------------------------------------
    def _meta(self) -> dict:
        return {"status": self.status, "robot_name": self.robot_name, "method": self.method,
                "config": self.config, "n": self.q.shape[1], "m": self.x.shape[1],
                "diagnostics": list(self.diagnostics)}

    def save(self, path: str | os.PathLike) -> Path:
        """Write to ``.csv``, ``.json`` or ``.npz`` (chosen by extension), atomically."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix == ".npz":
            buf = io.BytesIO()
            arrays = {k: getattr(self, k) for k in _ARRAYS}
            arrays |= {f"diag__{k}": v for k, v in self.diagnostics.items()}
            np.savez(buf, meta=np.array(json.dumps(self._meta())), **arrays)
            return atomic_write(path, buf.getvalue())
        if suffix == ".json":
            doc = self._meta() | {k: getattr(self, k) for k in _ARRAYS}
            doc["diagnostics"] = self.diagnostics
            return atomic_write(path, dumps_json(doc))
        if suffix == ".csv":
            return atomic_write(path, self._csv())
        raise InputError(f"cannot save a simulation result as {suffix!r}; use .csv, .json, .npz")

    def _csv(self) -> str:
        n, m = self.q.shape[1], self.x.shape[1]
        header = (["t"] + [f"x_ref{i}" for i in range(m)] + [f"x{i}" for i in range(m)]
                  + [f"q{j}" for j in range(n)] + [f"dx{i}" for i in range(m)]
                  + [f"dq{j}" for j in range(n)] + [f"diag_{k}" for k in self.diagnostics])
        buf = io.StringIO()
        buf.write(_CSV_TAG + dumps_json(self._meta()) + "\n")
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(header)
        cmd = np.column_stack([self.dx, self.dq] + [v for v in self.diagnostics.values()])
        for k in range(len(self.t)):
            row = [self.t[k], *self.x_ref[k], *self.x[k], *self.q[k]]
            row += [repr(float(v)) for v in cmd[k]] if k < len(cmd) else [""] * cmd.shape[1]
            writer.writerow([v if isinstance(v, str) else repr(float(v)) for v in row])
        return buf.getvalue()

    @classmethod
    def load(cls, path: str | os.PathLike) -> SimResult:
        """Read a result written by ``save``."""
        path = Path(path)
        if not path.is_file():
            raise InputError(f"simulation result not found: {path}")
        suffix = path.suffix.lower()
        if suffix not in (".npz", ".json", ".csv"):
            raise InputError(f"cannot load a simulation result from {suffix!r} files; use "
                             ".csv, .json or .npz")
        try:
            if suffix == ".npz":
                with np.load(path, allow_pickle=False) as data:
                    meta = json.loads(str(data["meta"]))
                    arrays = {k: data[k] for k in _ARRAYS}
                    diag = {k: data[f"diag__{k}"] for k in meta["diagnostics"]}
            elif suffix == ".json":
                meta = json.loads(path.read_text(encoding="utf-8"))
                arrays = {k: _array(meta[k]) for k in _ARRAYS}
                diag = {k: _array(v) for k, v in meta["diagnostics"].items()}
            else:
                meta, arrays, diag = _read_csv(path)
            m, n = meta["m"], meta["n"]
            for key, width in (("x_ref", m), ("x", m), ("q", n), ("dx", m), ("dq", n)):
                arrays[key] = np.asarray(arrays[key], float).reshape(-1, width)
            states = {len(arrays[k]) for k in ("t", "x_ref", "x", "q")}
            commands = {len(arrays[k]) for k in ("dx", "dq")} | {len(v) for v in diag.values()}
            if len(states) != 1 or commands != {states.pop() - 1}:
                raise ValueError("inconsistent numbers of samples")
            return cls(diagnostics=diag, status=meta["status"], robot_name=meta["robot_name"],
                       method=meta["method"], config=meta["config"], **arrays)
        except FuzzyarmError:
            raise
        except (KeyError, ValueError, TypeError, AttributeError, OSError) as exc:
            raise ParseError(f"not a fuzzyarm simulation result ({exc})", str(path)) from None


def _read_csv(path: Path):
    with path.open(encoding="utf-8", newline="") as handle:
        first = handle.readline()
        if not first.startswith(_CSV_TAG):
            raise ParseError("missing '# fuzzyarm-sim' header line", str(path), 1, 1)
        meta = json.loads(first[len(_CSV_TAG):])
        rows = list(csv.reader(handle))
    n, m = meta["n"], meta["m"]
    body = rows[1:]
    width = 1 + 3 * m + 2 * n + len(meta["diagnostics"])
    table = np.empty((len(body), width))
    for i, row in enumerate(body):
        if len(row) != width:
            raise ParseError(f"expected {width} columns, got {len(row)}", str(path), i + 3, 1)
        try:
            table[i] = [float(v) if v != "" else np.nan for v in row]
        except ValueError:
            raise ParseError("expected numbers", str(path), i + 3, 1) from None
    cmds = table[:-1, 1 + 2 * m + n:]
    arrays = {"t": table[:, 0], "x_ref": table[:, 1:1 + m], "x": table[:, 1 + m:1 + 2 * m],
              "q": table[:, 1 + 2 * m:1 + 2 * m + n], "dx": cmds[:, :m], "dq": cmds[:, m:m + n]}
    diag = {k: cmds[:, m + n + i] for i, k in enumerate(meta["diagnostics"])}
    return meta, arrays, diag


def _array(values) -> np.ndarray:
    """JSON list (None = NaN) → float array."""
    return np.array(values, dtype=float)
