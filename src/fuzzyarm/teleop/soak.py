"""The soak benchmark's parts: a long real-time session with a streamed log (issue #23, item 5).

:class:`RssMonitor` is an ``on_cycle`` callback that samples the process's resident memory
every ``every`` s of session time; :func:`soak_summary` reads the figures the benchmark
reports — missed deadlines, compute p99, RSS growth after the warm-up, log size — from the
Parquet log a :class:`~fuzzyarm.teleop.recording.StreamingRecorder` wrote. The benchmark
itself is ``benchmarks/teleop_soak.py`` (not part of the test suite).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from fuzzyarm.infra.optional import require


def rss_bytes() -> int:
    """Resident memory of this process [bytes] (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm", "rb") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


class RssMonitor:
    """``on_cycle`` callback: (session time [s], RSS [bytes]) every ``every`` s."""

    def __init__(self, every: float = 1.0, read=rss_bytes) -> None:
        self.every, self.read = float(every), read
        self.samples: list[tuple[float, int]] = []
        self._next = 0.0

    def __call__(self, snapshot: dict) -> None:
        t = snapshot["t"]
        if t >= self._next:
            self.samples.append((t, self.read()))
            self._next = t + self.every


def soak_summary(path: str | os.PathLike, rss: list[tuple[float, int]],
                 warm_up: float = 60.0) -> dict:
    """Figures of a soak whose Parquet log is at ``path``: cycles, missed deadlines, compute
    p50/p99/max [µs], RSS [MB] after ``warm_up`` s and its growth to the end (max − first),
    log size [MB]."""
    pq = require("pyarrow.parquet", "dask", "the soak summary")
    table = pq.read_table(path, columns=["t", "compute_us", "missed"])
    compute = table.column("compute_us").to_numpy()
    after = [b for t, b in rss if t >= warm_up] or [b for _, b in rss]
    return {"cycles": table.num_rows,
            "duration_s": float(table.column("t").to_numpy()[-1]) if table.num_rows else 0.0,
            "missed_deadlines": int(np.nansum(table.column("missed").to_numpy())),
            "compute_us_p50": float(np.percentile(compute, 50)),
            "compute_us_p99": float(np.percentile(compute, 99)),
            "compute_us_max": float(compute.max()),
            "rss_mb_start": after[0] / 2**20 if after else None,
            "rss_growth_mb": (max(after) - after[0]) / 2**20 if after else None,
            "log_mb": Path(path).stat().st_size / 2**20}
