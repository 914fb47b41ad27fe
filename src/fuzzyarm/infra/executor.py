"""Running many independent tasks: in this process, on local worker processes, or on Dask.

Every executor maps a module-level function over a list of argument tuples and returns the
results in task order, whichever finished first::

    with make_executor("local") as ex:            # "serial", "local" or "dask"
        rows = ex.map(simulate_one, [(k, "fikm") for k in range(1000)], shared=spec)

``fn(shared, *task)`` is called when ``shared`` is given: the shared object (a robot, a
tuning, a plant) travels to each worker once, not with every task (a pickle file that each
local worker reads once; a Dask ``scatter`` with broadcast). Tasks are pure functions of their
arguments (seeds travel inside them), so the results are the same bit for bit on every
executor. ``errors="record"`` returns a :class:`TaskError` in place of a task that raised and
goes on; ``done(i, result)`` is called as task i finishes (progress bars, results saved as
they come).

- ``serial``: this process, in order.
- ``local``: a pool of ``workers`` processes (default: one per CPU), started with "spawn"
  (safe with numba and threads). Tasks go in chunks (16 or more per worker, at most 64
  tasks each) to keep the per-task overhead small and the load even.
- ``dask``: ``dask.distributed`` (optional group ``[dask]``): a running scheduler at
  ``scheduler`` ("tcp://host:8786"), or a ``LocalCluster`` of ``workers`` single-threaded
  processes started here. Dask reruns the tasks of a worker that dies.

Workers load the numba kernels from the on-disk cache; compile them once in the parent (run
one task here, or call a warm-up) before a first map so that they find it complete.
"""

from __future__ import annotations

import math
import os
import pickle
import sys
import tempfile
import uuid
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import require

EXECUTORS = ("serial", "local", "dask")
_NOTHING = object()


@dataclass(frozen=True)
class TaskError:
    """A task that raised (``errors="record"``): its index and ``"Type: message"``."""

    index: int
    error: str


def _run_chunk(fn: Callable, shared: Any, chunk: Sequence[tuple[int, tuple]],
               record: bool, with_shared: bool) -> list[tuple[int, Any]]:
    """Run ``(index, task)`` pairs in order (``fn(shared, *task)`` when ``with_shared``); with
    ``record`` a raising task becomes a :class:`TaskError` and the rest go on."""
    out = []
    head = (shared,) if with_shared else ()
    for index, task in chunk:
        if not record:
            out.append((index, fn(*head, *task)))
            continue
        try:
            out.append((index, fn(*head, *task)))
        except Exception as exc:  # recorded, with its type, for the caller to report
            out.append((index, TaskError(index, f"{type(exc).__name__}: {exc}")))
    return out


# ---- the shared object of local workers: read once per process --------------------------------
_SHARED: dict[str, Any] = {}


def _shared_from(token: str, path: str) -> Any:
    if token not in _SHARED:
        if len(_SHARED) >= 4:  # a few maps' worth
            _SHARED.pop(next(iter(_SHARED)))
        with open(path, "rb") as handle:
            _SHARED[token] = pickle.load(handle)
    return _SHARED[token]


def _run_local_chunk(fn: Callable, token: str | None, path: str | None,
                     chunk: Sequence[tuple[int, tuple]], record: bool) -> list:
    shared = None if token is None else _shared_from(token, path)
    return _run_chunk(fn, shared, chunk, record, token is not None)


def _chunks(n: int, workers: int, limit: int = 64) -> list[range]:
    """Index ranges of at least 16 chunks per worker (so that uneven task times balance out)
    and at most ``limit`` tasks each (so that per-task overhead stays small)."""
    size = max(1, min(limit, math.ceil(n / (16 * max(workers, 1)))))
    return [range(start, min(start + size, n)) for start in range(0, n, size)]


class Executor:
    """The common interface (see the module docstring); use as a context manager."""

    kind = "serial"

    def __init__(self, workers: int = 1) -> None:
        self.workers = workers
        self._owned = True

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        pass

    def map(self, fn: Callable, tasks: Iterable[tuple], *, shared: Any = _NOTHING,
            done: Callable[[int, Any], None] | None = None, errors: str = "raise") -> list:
        """``[fn(*t) for t in tasks]`` (``fn(shared, *t)`` with ``shared``), in task order."""
        tasks = list(tasks)
        if errors not in ("raise", "record"):
            raise InputError(f"errors must be 'raise' or 'record', got {errors!r}")
        if not tasks:
            return []
        return self._map(fn, tasks, shared, done, errors == "record")

    def _map(self, fn, tasks, shared, done, record) -> list:
        out = []
        for index, task in enumerate(tasks):
            out.append(_run_chunk(fn, shared, [(index, task)], record,
                                  shared is not _NOTHING)[0][1])
            if done is not None:
                done(index, out[-1])
        return out

    def __repr__(self) -> str:
        return f"{self.kind} executor ({self.workers} worker{'s' * (self.workers != 1)})"


class LocalExecutor(Executor):
    """A pool of worker processes on this machine (see the module docstring)."""

    kind = "local"

    def __init__(self, workers: int | None = None) -> None:
        super().__init__(_positive(workers, os.cpu_count() or 1, "workers"))
        self._pool = None
        self._dir: tempfile.TemporaryDirectory | None = None

    def __enter__(self) -> LocalExecutor:
        if self._owned and self._pool is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            main = getattr(sys.modules.get("__main__"), "__file__", None)
            if main is not None and not os.path.exists(main):
                raise InputError(f"{self.workers} worker processes cannot re-import the main "
                                 f"program {main!r} (stdin?); run it from a file or use the "
                                 "serial executor")
            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("spawn"))
            self._dir = tempfile.TemporaryDirectory(prefix="fuzzyarm-shared-")
            # start every process now (imports included), not inside the first map
            for future in [self._pool.submit(os.getpid) for _ in range(self.workers)]:
                future.result()
        return self

    def __exit__(self, *exc) -> None:
        if self._owned and self._pool is not None:
            self._pool.shutdown(cancel_futures=exc[0] is not None)
            self._dir.cleanup()
        self._pool = self._dir = None

    def _map(self, fn, tasks, shared, done, record) -> list:
        if self._pool is None:
            raise InputError("local executor: open it first, in a with statement (no pool)")
        from concurrent.futures import as_completed

        token = path = None
        if shared is not _NOTHING:
            token = uuid.uuid4().hex
            path = str(Path(self._dir.name) / f"{token}.pickle")
            with open(path, "wb") as handle:
                pickle.dump(shared, handle, protocol=pickle.HIGHEST_PROTOCOL)
        out: list = [None] * len(tasks)
        futures = [self._pool.submit(_run_local_chunk, fn, token, path,
                                     [(i, tasks[i]) for i in chunk], record)
                   for chunk in _chunks(len(tasks), self.workers)]
        try:
            for future in as_completed(futures):
                for index, result in future.result():  # a worker's error is raised here
                    out[index] = result
                    if done is not None:
                        done(index, result)
        except BaseException:
            for future in futures:
                future.cancel()
            raise
        return out


class DaskExecutor(Executor):
    """``dask.distributed``: a running scheduler or a local cluster (see the module docstring)."""

    kind = "dask"

    def __init__(self, workers: int | None = None, scheduler: str | None = None) -> None:
        super().__init__(_positive(workers, os.cpu_count() or 1, "workers"))
        self.scheduler = scheduler
        self.client = None
        self._cluster = None

    def __enter__(self) -> DaskExecutor:
        if self.client is not None or not self._owned:
            return self
        distributed = require("distributed", "dask", "the Dask executor")
        Client, LocalCluster = distributed.Client, distributed.LocalCluster
        try:
            if self.scheduler:
                self.client = Client(self.scheduler, timeout="10s")
                self.workers = max(len(self.client.scheduler_info()["workers"]), 1)
            else:
                self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                             processes=True, dashboard_address=None)
                self.client = Client(self._cluster)
        except OSError as exc:
            self.__exit__(None, None, None)
            raise InputError(f"`scheduler` {self.scheduler}: cannot connect ({exc})") from None
        return self

    def __exit__(self, *exc) -> None:
        if not self._owned:
            return
        if self.client is not None:
            self.client.close()
        if self._cluster is not None:
            self._cluster.close()
        self.client = self._cluster = None

    def _map(self, fn, tasks, shared, done, record) -> list:
        if self.client is None:
            raise InputError("dask executor: open it first, in a with statement (no client)")
        from distributed import as_completed

        with_shared = shared is not _NOTHING
        if with_shared:
            # hash=False: a fresh key each map (re-scattering equal data under the key
            # of a just-released future can leave tasks waiting for it)
            [shared] = self.client.scatter([shared], broadcast=True, hash=False)
        out: list = [None] * len(tasks)
        futures = [self.client.submit(_run_chunk, fn, shared if with_shared else None,
                                      [(i, tasks[i]) for i in chunk], record, with_shared,
                                      pure=False)
                   for chunk in _chunks(len(tasks), self.workers)]
        try:
            for future in as_completed(futures):
                for index, result in future.result():
                    out[index] = result
                    if done is not None:
                        done(index, result)
        except BaseException:
            self.client.cancel(futures)
            raise
        return out


def _positive(value: int | None, default: int, name: str) -> int:
    value = default if value is None else value
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InputError(f"`{name}`: need a whole number >= 1, got {value!r}")
    return value


def make_executor(kind: str = "local", workers: int | None = None,
                  scheduler: str | None = None) -> Executor:
    """An executor by name (``EXECUTORS``); open it with ``with``."""
    if kind == "serial":
        if scheduler:
            raise InputError("`scheduler` needs `kind` dask")
        return Executor()
    if kind == "local":
        if scheduler:
            raise InputError("`scheduler` needs `kind` dask")
        return LocalExecutor(workers)
    if kind == "dask":
        return DaskExecutor(workers, scheduler)
    raise InputError(f"unknown executor {kind!r}; valid: {', '.join(EXECUTORS)}")


def executor_of(jobs: int | Executor | None) -> Executor:
    """An executor for a ``jobs`` argument: an open executor is borrowed (``with`` leaves it
    open), a number of processes makes one (1: serial; None: one per CPU)."""
    if isinstance(jobs, Executor):
        borrowed = jobs.__class__.__new__(jobs.__class__)
        borrowed.__dict__.update(jobs.__dict__)
        borrowed._owned = False
        return borrowed
    jobs = _positive(jobs, os.cpu_count() or 1, "jobs")
    return Executor() if jobs == 1 else LocalExecutor(jobs)
