"""Make the shared oracle (``oracle.py`` beside this file) importable by the fuzz tests."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
