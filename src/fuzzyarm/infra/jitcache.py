"""Keep numba's on-disk cache honest about the code a cached function inlines.

numba's ``cache=True`` stores the machine code of a function together with every njit
function it calls (they are compiled into it), but it checks only the timestamp of the
*defining* file. Editing a callee in another module (e.g. the control law or a friction
kernel) would then silently leave the old code running. :func:`guard` closes that hole: it
hashes the callees' source files and, when the hash differs from the one recorded next to
the cache, flushes that function's cache index so numba recompiles it. :func:`guard_module`
does it for every cached kernel of a module at once (call it at the module's end).
"""

from __future__ import annotations

import hashlib
import inspect
import os
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any


def source_digest(sources: Iterable[str | os.PathLike]) -> str:
    """SHA-256 over the contents of the given source files (order-independent)."""
    h = hashlib.sha256()
    for path in sorted(Path(p).resolve() for p in sources):
        h.update(str(path.name).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def guard(dispatcher: Any, sources: Iterable[str | os.PathLike], digest: str | None = None) -> bool:
    """Flush the on-disk cache of an njit ``dispatcher`` if any of ``sources`` changed.

    Call at import time, right after the function's definition (before its first call).
    ``digest`` may be passed precomputed (``source_digest(sources)``). Returns True when the
    cache was flushed. Without a usable cache directory it does nothing.
    """
    cache = getattr(dispatcher, "_cache", None)
    folder = getattr(cache, "_cache_path", None)
    if cache is None or folder is None:
        return False
    func = dispatcher.py_func
    stamp = Path(folder) / f"{func.__module__.rsplit('.', 1)[-1]}.{func.__qualname__}.deps"
    digest = source_digest(sources) if digest is None else digest
    try:
        if stamp.exists() and stamp.read_text() == digest:
            return False
    except OSError:
        pass
    cache.flush()
    try:
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # read-only install: numba then uses its own cache directory
        pass
    return True


def guard_module(module_name: str, callees: Iterable[Any]) -> list[str]:
    """:func:`guard` every njit function defined in module ``module_name``.

    ``callees`` are the njit functions of other modules that this module's kernels call;
    their source files are hashed. Returns the names of the kernels whose cache was flushed.
    """
    sources = sorted({inspect.getsourcefile(callee.py_func) for callee in callees})
    digest = source_digest(sources)
    flushed = []
    for name, value in vars(sys.modules[module_name]).items():
        func = getattr(value, "py_func", None)
        if func is not None and func.__module__ == module_name and guard(value, sources, digest):
            flushed.append(name)
    return flushed
