"""Coverage-guided fuzzing of the controller readers with atheris (optional: ``pip install
atheris``, Linux/macOS, CPython ≤ 3.11 wheels).

``python tests/fuzz/atheris_harness.py [-atheris_runs=N] [-max_total_time=S] CORPUS...``

Each input is decoded as UTF-8 (invalid bytes replaced) and run through ``oracle.check`` as
.fis if it holds ``[System]``, as FCL if it holds ``FUNCTION_BLOCK``, else as FLL (so a
mutated seed keeps its format). A crash (``oracle.Crash``) is reported by atheris
with the input written to ``crash-*``; copy it to ``tests/fuzz/corpus/`` (with the extension of
its format) so the test suite replays it. libFuzzer adds the inputs it finds to the first
corpus folder: give a scratch folder first, then the seeds
(``src/fuzzyarm/data/controllers tests/fuzzy/data tests/fuzz/seeds tests/fuzz/corpus``).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import atheris

with atheris.instrument_imports():
    import oracle


def one_input(data: bytes) -> None:
    text = data.decode("utf-8", errors="replace")
    upper = text.upper()
    fmt = "fis" if "[SYSTEM]" in upper else "fcl" if "FUNCTION_BLOCK" in upper else "fll"
    oracle.check(text, fmt, compile_=len(data) % 4 == 0)


if __name__ == "__main__":
    warnings.simplefilter("error", RuntimeWarning)
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
