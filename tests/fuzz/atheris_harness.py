"""Coverage-guided fuzzing of the controller readers with atheris (optional: ``pip install
atheris``, Linux/macOS, CPython ≤ 3.11 wheels).

``python tests/fuzz/atheris_harness.py [-atheris_runs=N] [-max_total_time=S] CORPUS...``

Each input is decoded as UTF-8 (invalid bytes replaced) and run through ``oracle.check`` as FCL
or, if its first byte is odd, as .fis. A crash (``oracle.Crash``) is reported by atheris with
the input written to ``crash-*``; copy it to ``tests/fuzz/corpus/`` (as ``.fcl``/``.fis``) so
the test suite replays it. Start from the shipped controllers: pass
``src/fuzzyarm/data/controllers tests/fuzzy/data tests/fuzz/corpus`` as corpus folders.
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
    fmt = "fis" if data[:1] and data[0] % 2 else "fcl"
    oracle.check(data.decode("utf-8", errors="replace"), fmt, compile_=len(data) % 4 == 0)


if __name__ == "__main__":
    warnings.simplefilter("error", RuntimeWarning)
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
