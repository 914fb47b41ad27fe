"""Writing results: atomic file writes, whole result folders, strict JSON and figures.

Every file the project writes goes through ``atomic_write``: the data lands in a temporary
file in the same folder, which then replaces the target, so a crash never leaves a
half-written result behind. A study's folder is written inside ``whole_folder``, so it
always holds one run's results (or the previous run's, if this one failed).
"""

from __future__ import annotations

import io
import json
import math
import os
import shutil
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fuzzyarm.infra.errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FIGURE_FORMATS = ("png", "svg", "pdf")


def atomic_write(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename).

    Creates missing parent folders; the file gets the usual mode (0666 less the umask).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600
        with os.fdopen(fd, mode) as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


_STOPPING = threading.Event()


def stop() -> None:
    """Mark this process as stopping (a SIGTERM): from now on no result folder completes.
    The KeyboardInterrupt that announces a kill can be lost on the way (raised inside a
    callback whose exceptions are ignored, as in numba's compiler); this cannot."""
    _STOPPING.set()


def stopping() -> bool:
    """Whether :func:`stop` was called."""
    return _STOPPING.is_set()


MANIFEST = "MANIFEST.json"
"""The file that marks a result folder complete (written last by :func:`whole_folder`)."""
PARTIAL = ".fuzzyarm-partial"
"""The file that marks a result folder being written (removed when it completes)."""


@contextmanager
def whole_folder(path: str | os.PathLike) -> Iterator[Path]:
    """Write one run's results into the folder ``path``, whole or not at all.

    The previous contents move aside to a hidden sibling (``.NAME.previous``) and the body
    writes into an empty ``path``. On success a manifest (:data:`MANIFEST`: every file and
    its size) is written last and the previous contents are deleted; if the body raises
    (Ctrl-C included) the partial folder is deleted and the previous one restored. What a
    killed process leaves (a folder marked :data:`PARTIAL`, a previous folder set aside) is
    repaired the next time. Refuses (InputError) a folder that holds other files and no
    manifest, the working folder, or its parents.
    """
    folder = Path(path).absolute()
    here = Path.cwd().absolute()
    if folder == here or folder in here.parents:
        raise InputError(f"{path}: results need a folder of their own, not the working folder "
                         "or one of its parents")
    previous = folder.with_name(f".{folder.name}.previous")
    if previous.exists():  # a killed run: keep the complete one of the two
        if (folder / MANIFEST).exists():
            shutil.rmtree(previous)
        else:
            shutil.rmtree(folder, ignore_errors=True)
            os.replace(previous, folder)
    if folder.is_file():
        raise InputError(f"{path}: is a file, not a folder")
    if (folder / PARTIAL).exists():  # a killed run's partial results, nothing to keep
        shutil.rmtree(folder)
    if folder.exists():
        if any(folder.iterdir()) and not (folder / MANIFEST).exists():
            raise InputError(f"{path}: holds files that are not a fuzzyarm result (no "
                             f"{MANIFEST}); remove them or choose another folder")
        os.replace(folder, previous)
    try:
        folder.mkdir(parents=True)
        (folder / PARTIAL).write_text("")
        yield folder
        if stopping():  # the kill's KeyboardInterrupt was swallowed: do not complete
            raise KeyboardInterrupt
        (folder / PARTIAL).unlink()
        files = sorted(p for p in folder.rglob("*") if p.is_file())
        atomic_write(folder / MANIFEST, dumps_json(
            {"complete": True, "files": {p.relative_to(folder).as_posix(): p.stat().st_size
                                         for p in files}}, indent=1) + "\n")
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        if previous.exists():
            os.replace(previous, folder)
        raise
    if previous.exists():
        shutil.rmtree(previous, ignore_errors=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def save_figure(fig: Figure, path: str | os.PathLike, dpi: int = 120, **savefig: Any) -> Path:
    """Render a matplotlib figure to ``path`` (.png, .svg or .pdf, by extension) atomically."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FIGURE_FORMATS:
        raise InputError(f"figure {path}: use a .png, .svg or .pdf file name")
    buffer = io.BytesIO()
    fig.savefig(buffer, format=fmt, dpi=dpi, **savefig)
    return atomic_write(path, buffer.getvalue())


def dumps_json(obj: Any, indent: int | None = None) -> str:
    """Strict JSON: NaN/inf written as null, NumPy scalars and arrays converted to lists."""
    return json.dumps(_plain(obj), indent=indent, allow_nan=False)


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "tolist"):
        return _plain(obj.tolist())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
