"""The numba cache guard: edited callees in other modules are never run from a stale cache."""

from __future__ import annotations

import subprocess
import sys
import textwrap

from fuzzyarm.infra.jitcache import guard


def test_cache_guard_flushes_when_an_inlined_source_changes(tmp_path):
    from numba import njit

    calls = []

    class Cache:
        _cache_path = str(tmp_path)

        def flush(self):
            calls.append("flush")

    @njit
    def kernel(x):
        return x

    kernel._cache = Cache()
    source = tmp_path / "callee.py"
    source.write_text("a = 1\n")
    assert guard(kernel, [source]) and calls == ["flush"]     # no stamp yet
    assert not guard(kernel, [source]) and calls == ["flush"]  # unchanged source
    source.write_text("a = 2\n")
    assert guard(kernel, [source]) and calls == ["flush", "flush"]


def _run(folder) -> str:
    code = "import user; print(user.twice(1.0))"
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=folder, capture_output=True, text=True, check=True
    )
    return out.stdout.strip()


def test_guard_module_recompiles_after_a_callee_module_changes(tmp_path):
    callee = tmp_path / "callee.py"
    callee.write_text("from numba import njit\n\n@njit(cache=True)\ndef k(x):\n    return x\n")
    (tmp_path / "user.py").write_text(
        textwrap.dedent(
            """
            from numba import njit
            from callee import k
            from fuzzyarm.infra.jitcache import guard_module

            @njit(cache=True)
            def twice(x):
                return 2.0 * k(x)

            guard_module(__name__, [k])
            """
        )
    )
    assert _run(tmp_path) == "2.0"
    assert _run(tmp_path) == "2.0"  # from the cache
    callee.write_text(callee.read_text().replace("return x", "return 10.0 * x"))
    assert _run(tmp_path) == "20.0"  # numba alone would still print 2.0 (user.py unchanged)
