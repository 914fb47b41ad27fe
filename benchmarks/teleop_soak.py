"""Soak benchmark (issue #23, item 5): a long real-time session at 1 kHz with a streamed log.

Figures: cycles, missed deadlines, compute p50/p99/max [µs], resident memory after the first
minute (by then the recorder's few chunks and the writer's buffers are in place) and its
growth to the end (target: flat within 5 MB), and the Parquet log's size.
The session's rows stream to disk through :class:`~fuzzyarm.teleop.recording.StreamingRecorder`
(memory stays flat however long it runs). Run:
``python benchmarks/teleop_soak.py [--minutes 10] [--rate 1000] [--log soak.parquet]``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fuzzyarm.teleop import SessionConfig, build_loop
from fuzzyarm.teleop.recording import StreamingRecorder
from fuzzyarm.teleop.soak import RssMonitor, soak_summary


def soak(minutes: float, rate: float, path: Path, robot: str = "sm2") -> dict:
    """Run the soak; its figures."""
    loop = build_loop(SessionConfig(robot=robot, rate=rate, realtime=True))
    monitor = RssMonitor(every=1.0)
    loop.run(60.0 * minutes, on_cycle=monitor,
             recorder=lambda columns: StreamingRecorder(columns, path))
    return {"robot": robot, "rate_hz": rate, "minutes": minutes,
            **soak_summary(path, monitor.samples)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=10.0)
    parser.add_argument("--rate", type=float, default=1000.0)
    parser.add_argument("--log", type=Path, default=Path("soak.parquet"))
    args = parser.parse_args()
    print(json.dumps(soak(args.minutes, args.rate, args.log), indent=1))


if __name__ == "__main__":
    main()
