"""Keep numba's on-disk cache honest about the code a cached function inlines.

numba's ``cache=True`` stores the machine code of a function together with every njit
function it calls (they are compiled into it), but it checks only the timestamp of the
*defining* file. Editing a callee in another module (e.g. the control law or a friction
kernel) would then silently leave the old code running. :func:`guard` closes that hole: it
hashes the callees' source files and keys the function's cache index by that hash, so code
compiled against other callee sources is never loaded — not even when a process started
before the edit writes its compiled code after it. :func:`guard_module` does it for every
cached kernel of a module at once (call it at the module's end).
"""

from __future__ import annotations

import hashlib
import inspect
import os
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from numba.core.caching import IndexDataCacheFile


def source_digest(sources: Iterable[str | os.PathLike]) -> str:
    """SHA-256 over the contents of the given source files (order-independent)."""
    h = hashlib.sha256()
    for path in sorted(Path(p).resolve() for p in sources):
        h.update(str(path.name).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def guard(dispatcher: Any, sources: Iterable[str | os.PathLike], digest: str | None = None) -> bool:
    """Key the on-disk cache of an njit ``dispatcher`` by the contents of ``sources``.

    Call at import time, right after the function's definition (before its first call).
    ``digest`` may be passed precomputed (``source_digest(sources)``). The cache index and
    data files get the first 16 hex digits of the digest in their names, so each version
    of the callees has its own entries. Returns True when the cache was re-keyed; without
    a usable cache it does nothing and returns False.
    """
    cache = getattr(dispatcher, "_cache", None)
    index = getattr(cache, "_cache_file", None)
    if not isinstance(index, IndexDataCacheFile):
        return False
    digest = source_digest(sources) if digest is None else digest
    base = index._index_name.removesuffix(".nbi")
    cache._cache_file = IndexDataCacheFile(cache_path=index._cache_path,
                                           filename_base=f"{base}-{digest[:16]}",
                                           source_stamp=index._source_stamp)
    return True


def guard_module(module_name: str, callees: Iterable[Any]) -> list[str]:
    """:func:`guard` every njit function defined in module ``module_name``.

    ``callees`` are the njit functions of other modules that this module's kernels call;
    their source files are hashed. Returns the names of the kernels whose cache was re-keyed.
    """
    sources = sorted({inspect.getsourcefile(callee.py_func) for callee in callees})
    digest = source_digest(sources)
    keyed = []
    for name, value in vars(sys.modules[module_name]).items():
        func = getattr(value, "py_func", None)
        if func is not None and func.__module__ == module_name and guard(value, sources, digest):
            keyed.append(name)
    return keyed
