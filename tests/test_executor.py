"""The executor layer: the same results in task order on serial, local and Dask executors."""

import math
import sys

import pytest

from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.executor import EXECUTORS, TaskError, executor_of, make_executor


def _local_kinds():
    kinds = ["serial", "local"]
    try:
        import distributed  # noqa: F401
    except ImportError:
        return kinds
    return [*kinds, "dask"]


@pytest.fixture(scope="module", params=_local_kinds())
def executor(request):
    with make_executor(request.param, workers=2) as ex:
        yield ex


def test_results_come_in_task_order_with_progress(executor):
    seen = []
    tasks = [(float(v),) for v in range(50)]
    out = executor.map(math.sqrt, tasks, done=lambda i, r: seen.append((i, r)))
    assert out == [math.sqrt(v) for v in range(50)]
    assert sorted(seen) == list(enumerate(out))


def test_shared_object_is_the_first_argument(executor):
    out = executor.map(pow, [(2,), (3,)], shared=10)  # pow(10, 2), pow(10, 3)
    assert out == [100, 1000]


def test_a_raising_task_is_recorded_or_raised(executor):
    out = executor.map(math.sqrt, [(4.0,), (-1.0,), (9.0,)], errors="record")
    assert out[0] == 2.0 and out[2] == 3.0
    assert isinstance(out[1], TaskError) and out[1].index == 1
    assert out[1].error.startswith("ValueError: math domain error")
    with pytest.raises(ValueError):
        executor.map(math.sqrt, [(4.0,), (-1.0,)])


def test_bad_executor_arguments_are_clear_errors(monkeypatch):
    with pytest.raises(InputError, match="unknown executor"):
        make_executor("cluster")
    with pytest.raises(InputError, match="workers"):
        make_executor("local", workers=0)
    with pytest.raises(InputError, match="`scheduler` needs `kind` dask") as caught:
        make_executor("local", scheduler="tcp://127.0.0.1:1")
    assert caught.value.parameters == ("scheduler", "kind")
    with pytest.raises(InputError, match="jobs"):
        executor_of(0)
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(InputError, match=r"fuzzyarm\[dask\]"), make_executor("dask"):
        pass
    assert EXECUTORS == ("serial", "local", "dask")


def test_an_unreachable_scheduler_is_a_clear_error():
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match="cannot connect"), \
            make_executor("dask", scheduler="tcp://127.0.0.1:9"):
        pass


def test_a_borrowed_executor_stays_open():
    with make_executor("local", workers=2) as ex:
        with executor_of(ex) as view:
            assert view.map(abs, [(-1,)]) == [1]
        assert ex.map(abs, [(-2,)]) == [2]  # still open
    assert executor_of(1).kind == "serial" and executor_of(3).workers == 3


def test_the_same_shared_object_twice_in_a_row(executor):
    """Regression: Dask re-scattering equal data under a just-released key hung the map."""
    for _ in range(3):
        assert executor.map(pow, [(2,), (3,)], shared=7) == [49, 343]
