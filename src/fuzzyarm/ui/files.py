"""What the workbench page may read and write: uploads checked in memory, saves only inside
the folder given at start.

The page is a server, so a name it sends is never used as a path: :func:`inside` accepts a
bare file name (no folder part, no leading dot) with an allowed extension and joins it to the
work folder; anything else is an :class:`~fuzzyarm.infra.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path

from fuzzyarm.infra.errors import InputError

MAX_TEXT_UPLOAD = 1 << 20
"""Largest controller or robot file accepted from the page [bytes] (1 MiB)."""
MAX_RUN_UPLOAD = 64 << 20
"""Largest saved run accepted from the page [bytes] (64 MiB, about 500 000 cycles as NPZ)."""


def check_upload(name: str, content: bytes, suffixes: tuple[str, ...], limit: int) -> str:
    """The lower-case extension of an uploaded file, after checking its size (at most
    ``limit`` bytes, not empty) and that its extension is one of ``suffixes``."""
    suffix = Path(name).suffix.lower()
    if suffix not in suffixes:
        raise InputError(f"{name or 'the file'}: expected a {', '.join(suffixes)} file")
    if not content:
        raise InputError(f"{name}: the file is empty")
    if len(content) > limit:
        raise InputError(f"{name}: {len(content)} bytes is more than the page accepts "
                         f"({limit} bytes)")
    return suffix


def text_of(name: str, content: bytes) -> str:
    """An upload as text (UTF-8, a byte-order mark allowed)."""
    try:
        return content.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: not a text file ({exc.reason} at byte {exc.start})") from None


def inside(workdir: Path, name: str, suffixes: tuple[str, ...]) -> Path:
    """``workdir / name`` for a bare file name with one of ``suffixes``; never a path
    outside ``workdir`` (folders, ``..``, absolute paths and hidden names are refused)."""
    name = name.strip()
    if not name or name != Path(name).name or "/" in name or "\\" in name or \
            name.startswith(".") or "\x00" in name:
        raise InputError(f"{name!r}: give a plain file name (it is saved in the work folder "
                         "given at start)")
    if Path(name).suffix.lower() not in suffixes:
        raise InputError(f"{name}: the name must end in {', '.join(suffixes)}")
    root = Path(workdir).resolve()
    path = (root / name).resolve()
    if path.parent != root:  # a symbolic link pointing elsewhere
        raise InputError(f"{name}: not inside the work folder")
    return path


def listed(workdir: Path, suffixes: tuple[str, ...]) -> list[str]:
    """Names of the files in ``workdir`` (not below it) with one of ``suffixes``, sorted."""
    try:
        return sorted(p.name for p in Path(workdir).iterdir()
                      if p.is_file() and p.suffix.lower() in suffixes
                      and not p.name.startswith("."))
    except OSError:
        return []
