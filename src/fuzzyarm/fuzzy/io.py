"""Load and save controllers as files, choosing the format by extension (.fcl, .fis or .fll).

Text is read as UTF-8 (a byte-order mark allowed) or, failing that, as Windows-1252, the
encoding MATLAB on Windows writes names with accents in; ``encoding=`` declares another. A
file that is neither is refused with the line and column of the first byte that is not text.
"""

from __future__ import annotations

import codecs
import os
from pathlib import Path

from fuzzyarm.fuzzy.controller import Controller
from fuzzyarm.fuzzy.fcl import dumps_fcl, loads_fcl
from fuzzyarm.fuzzy.fis import dumps_fis, loads_fis
from fuzzyarm.fuzzy.fll import dumps_fll, loads_fll
from fuzzyarm.infra.errors import FuzzyarmError, InputError, ParseError

__all__ = ["load", "save"]

FORMATS = {
    ".fcl": (loads_fcl, dumps_fcl),
    ".fis": (loads_fis, dumps_fis),
    ".fll": (loads_fll, dumps_fll),
}
_DETECTED = ("utf-8-sig", "cp1252")  # tried in turn when no encoding is given


def _format(path: Path):
    try:
        return FORMATS[path.suffix.lower()]
    except KeyError:
        raise InputError(
            f"{path}: unknown controller file type {path.suffix or '(none)'!r} "
            f"(supported: {', '.join(FORMATS)})"
        ) from None


def _decode(data: bytes, path: Path, encoding: str | None) -> str:
    """The text of ``data``: in ``encoding``, else the first of UTF-8 and Windows-1252 that
    decodes it (``ParseError`` at the first byte none of them decodes)."""
    if encoding is not None:
        try:
            codecs.lookup(encoding)
        except LookupError:
            raise InputError(f"unknown `encoding` {encoding!r}") from None
    error = None
    for name in (encoding,) if encoding else _DETECTED:
        try:
            return data.decode(name)
        except UnicodeDecodeError as exc:
            error = error or exc
    line = data.count(b"\n", 0, error.start) + 1
    column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
    tried = encoding or "UTF-8 nor Windows-1252"
    raise ParseError(
        f"not {tried} text (byte 0x{data[error.start]:02x}); give the file's encoding (`encoding`)",
        str(path),
        line,
        column,
    )


def load(
    path: str | os.PathLike, semantics: str | None = None, encoding: str | None = None
) -> Controller:
    """Read a controller from an FCL (``.fcl``), MATLAB (``.fis``) or fuzzylite (``.fll``) file.

    ``semantics`` (``.fis`` only): ``"matlab"`` (the default) or ``"fuzzylite"``, see
    :func:`fuzzyarm.fuzzy.fis.loads_fis`. ``encoding``: the file's text encoding (default:
    UTF-8, else Windows-1252).
    """
    path = Path(path)
    loads, _ = _format(path)
    if semantics is not None and loads is not loads_fis:
        raise InputError(f"`semantics` applies to .fis files, not {path.suffix}")
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    if b"\x00" in data and not encoding:  # UTF-16 and binary files: not text we detect
        raise InputError(f"{path}: not a text file (a NUL byte at byte {data.index(0)})")
    text = _decode(data, path, encoding)
    if semantics is not None:
        return loads_fis(text, file=str(path), semantics=semantics)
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
