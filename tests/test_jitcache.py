"""The numba cache guard: edited callees in other modules are never run from a stale cache."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time


def _run(folder) -> str:
    code = "import user; print(user.twice(1.0))"
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=folder, capture_output=True, text=True, check=True
    )
    return out.stdout.strip()


def _write_modules(tmp_path):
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
    return callee


def test_guard_module_recompiles_after_a_callee_module_changes(tmp_path):
    callee = _write_modules(tmp_path)
    assert _run(tmp_path) == "2.0"
    assert _run(tmp_path) == "2.0"  # from the cache
    callee.write_text(callee.read_text().replace("return x", "return 10.0 * x"))
    assert _run(tmp_path) == "20.0"  # numba alone would still print 2.0 (user.py unchanged)


def test_a_process_started_before_the_edit_cannot_leave_its_old_code_in_the_cache(tmp_path):
    callee = _write_modules(tmp_path)
    go = tmp_path / "go"
    old = subprocess.Popen(  # imports the old callee, compiles and saves only after the edit
        [sys.executable, "-c", "import pathlib, time, user\n"
         "pathlib.Path('ready').touch()\n"
         "while not pathlib.Path('go').exists(): time.sleep(0.01)\n"
         "print(user.twice(1.0))"],
        cwd=tmp_path, stdout=subprocess.PIPE, text=True)
    while not (tmp_path / "ready").exists():
        assert old.poll() is None
        time.sleep(0.01)
    callee.write_text(callee.read_text().replace("return x", "return 10.0 * x"))
    assert _run(tmp_path) == "20.0"
    go.touch()
    assert old.communicate(timeout=120)[0].strip() == "2.0"  # its old code, saved last
    assert _run(tmp_path) == "20.0"  # never loaded by a process that has the new callee
