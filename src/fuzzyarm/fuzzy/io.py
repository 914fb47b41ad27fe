"""Load and save controllers as files, choosing the format by extension (.fcl, .fis or .fll)."""

from __future__ import annotations

import os
from pathlib import Path

from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fcl import dumps_fcl, loads_fcl
from fuzzyarm.fuzzy.fis import dumps_fis, loads_fis
from fuzzyarm.fuzzy.fll import dumps_fll, loads_fll
from fuzzyarm.infra.errors import FuzzyarmError, InputError

__all__ = ["load", "save"]

FORMATS = {
    ".fcl": (loads_fcl, dumps_fcl),
    ".fis": (loads_fis, dumps_fis),
    ".fll": (loads_fll, dumps_fll),
}


def _format(path: Path):
    try:
        return FORMATS[path.suffix.lower()]
    except KeyError:
        raise InputError(
            f"{path}: unknown controller file type {path.suffix or '(none)'!r} "
            f"(supported: {', '.join(FORMATS)})"
        ) from None


def load(path: str | os.PathLike) -> Controller:
    """Read a controller from an FCL (``.fcl``), MATLAB (``.fis``) or fuzzylite (``.fll``) file."""
    path = Path(path)
    loads, _ = _format(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a text file ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    return loads(text, file=str(path))


def save(ctl: Controller, path: str | os.PathLike) -> Path:
    """Write ``ctl`` to ``path`` (format from the extension), atomically; returns the path.

    Raises ``DefinitionError`` if the format cannot express the controller (nothing written).
    """
    from fuzzyarm.infra.files import atomic_write

    path = Path(path)
    _, dumps = _format(path)
    text = dumps(ctl)
    try:
        return atomic_write(path, text)
    except OSError as exc:
        raise FuzzyarmError(f"{path}: cannot write ({exc.strerror})") from None
