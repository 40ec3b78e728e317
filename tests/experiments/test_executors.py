"""Executors: --scheduler parsing, same results on every backend, errors, dead workers, no dask by default."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import executor_tasks as tasks
import pytest

from experiments.executors import (
    WORKER_ENV,
    DaskExecutor,
    Executor,
    ExecutorError,
    InlineExecutor,
    LocalProcessExecutor,
    WorkerLostError,
    make_executor,
)

ROOT = Path(__file__).resolve().parents[2]
HAVE_DASK = importlib.util.find_spec("distributed") is not None
needs_dask = pytest.mark.skipif(not HAVE_DASK, reason="dask.distributed not installed (pip install -e '.[dask]')")


@pytest.fixture(scope="module")
def local2():
    with LocalProcessExecutor(2) as ex:
        yield ex


@pytest.fixture(scope="module")
def dask2():
    if not HAVE_DASK:
        pytest.skip("dask.distributed not installed (pip install -e '.[dask]')")
    with DaskExecutor.local_cluster(2) as ex:
        yield ex


@pytest.fixture(params=["inline", "local", "dask"])
def executor(request):
    if request.param == "inline":
        return InlineExecutor()
    return request.getfixturevalue({"local": "local2", "dask": "dask2"}[request.param])


def test_make_executor_parses_scheduler_values():
    assert isinstance(make_executor(None), LocalProcessExecutor)
    assert isinstance(make_executor(""), LocalProcessExecutor)
    assert make_executor("local", workers=3).workers == 3
    assert make_executor("local:5").workers == 5
    assert make_executor(" local:2 ").workers == 2
    assert isinstance(make_executor("inline"), InlineExecutor)
    for bad, match in [
        ("local:0", "local:0"),
        ("local:x", "local:x"),
        ("local-cluster:-1", "local-cluster:-1"),
        ("inline:2", "inline:2"),
        ("dask", "'dask'"),
        ("tcp://host", "tcp://host"),
        ("http://h:8786", "http://h:8786"),
    ]:
        with pytest.raises(ExecutorError, match=match):
            make_executor(bad)


def test_every_backend_gives_each_result_once(executor):
    assert isinstance(executor, Executor)
    got = list(executor.map_unordered(tasks.digest, range(20)))
    assert sorted(i for i, _ in got) == list(range(20))
    assert dict(got) == {i: tasks.digest(i) for i in range(20)}
    assert list(executor.map_unordered(tasks.digest, [])) == []


def test_task_exception_reaches_the_caller_unretried(executor, tmp_path):
    with pytest.raises(ValueError, match="task 3: refused"):
        list(executor.map_unordered(tasks.fail_on_three, range(6)))
    with pytest.raises(ValueError, match="task 0: refused"):
        list(executor.map_unordered(tasks.count_then_fail, [(str(tmp_path), 0)]))
    assert (tmp_path / "attempts-0").read_text() == "x\n"  # a failing task is not run again
    # The executor is still usable afterwards.
    assert dict(executor.map_unordered(tasks.digest, [7])) == {0: tasks.digest(7)}


@pytest.mark.parametrize("backend", ["local", "dask"])
def test_workers_get_one_thread_blas_and_malloc_trim(backend, request):
    import os

    ex = request.getfixturevalue({"local": "local2", "dask": "dask2"}[backend])
    before = dict(os.environ)
    ((_, env),) = ex.map_unordered(tasks.environ, [tuple(WORKER_ENV)])
    assert env == {k: os.environ.get(k, v) for k, v in WORKER_ENV.items()}
    assert dict(os.environ) == before  # the client's environment is left as it was


def test_untrimmed_workers_get_the_worker_env_less_malloc_trim(monkeypatch):
    from experiments.executors.local import UNTRIMMED_ENV

    assert UNTRIMMED_ENV == {k: v for k, v in WORKER_ENV.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    with LocalProcessExecutor(1, env=UNTRIMMED_ENV) as ex:
        ((_, env),) = ex.map_unordered(tasks.environ, [tuple(WORKER_ENV)])
    assert env["MALLOC_TRIM_THRESHOLD_"] is None
    assert {k: env[k] for k in UNTRIMMED_ENV} == {k: os.environ.get(k, v) for k, v in UNTRIMMED_ENV.items()}


def test_stopping_early_leaves_the_executor_usable(executor):
    it = executor.map_unordered(tasks.digest, range(12))
    next(it)
    it.close()
    assert dict(executor.map_unordered(tasks.digest, range(3))) == {i: tasks.digest(i) for i in range(3)}


@pytest.mark.parametrize("backend", ["local", "dask"])
def test_a_killed_worker_is_replaced_and_its_task_rerun(backend, request, tmp_path):
    ex = request.getfixturevalue({"local": "local2", "dask": "dask2"}[backend])
    # Dask: one death (two at once would leave no worker until a nanny restarts one).
    killed = (2, 5) if backend == "local" else (3,)
    work = [(str(tmp_path), i, i in killed) for i in range(8)]
    got = dict(ex.map_unordered(tasks.die_once, work))
    assert sorted(got) == list(range(8))
    assert all(got[i][0] == i for i in got)
    for i in killed:  # the first attempt died; the task ran again in another (or a restarted) process
        assert got[i][1] != int((tmp_path / f"killed-{i}").read_text())


def _kill_a_worker_and_wait(ex: LocalProcessExecutor) -> None:
    import signal
    import time

    os.kill(next(iter(ex.worker_pids().values())), signal.SIGKILL)
    deadline = time.monotonic() + 30
    while not ex._pool._broken:  # the pool's manager thread notices the death
        assert time.monotonic() < deadline, "the pool never noticed its dead worker"
        time.sleep(0.05)


def test_a_worker_killed_between_calls_or_while_the_caller_holds_a_result():
    with LocalProcessExecutor(2) as ex:
        assert dict(ex.map_unordered(tasks.digest, range(4))) == {i: tasks.digest(i) for i in range(4)}
        _kill_a_worker_and_wait(ex)  # idle pool, broken before the next call
        assert dict(ex.map_unordered(tasks.digest, range(3))) == {i: tasks.digest(i) for i in range(3)}
        assert ex.restarts == 1
        # Broken while the generator is suspended at a yield, with tasks still to submit.
        it = ex.map_unordered(tasks.digest, range(12))
        got = dict([next(it)])
        _kill_a_worker_and_wait(ex)
        got.update(it)
        assert got == {i: tasks.digest(i) for i in range(12)}
        assert ex.restarts == 2


def test_local_gives_up_after_max_restarts():
    with LocalProcessExecutor(1, max_restarts=1) as ex:
        with pytest.raises(WorkerLostError, match="died 2 times"):
            list(ex.map_unordered(tasks.always_die, range(2)))


def test_cli_reports_lost_workers_in_one_line(tmp_path):
    # `s3g render` on 2 local workers whose every chunk kills its process: one stderr line, exit 2.
    code = f"""
import sys
from pathlib import Path
import executor_tasks, worlds
import render.dataset
from experiments.cli import main
render.dataset.render_chunk = executor_tasks.always_die
w = Path({str(tmp_path)!r})
(w / "world.json").write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
sys.exit(main(["render", "--world", str(w / "world.json"), "--sessions", "WI", "--out", str(w / "D"),
               "--size", "32x40", "--step", "6", "--workers", "2", "--no-progress"]))
"""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(ROOT / "tests" / "experiments")])}
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    lines = [ln for ln in out.stderr.strip().splitlines() if not ln.startswith("pybullet build time")]  # its banner
    assert len(lines) == 1 and lines[0].startswith("s3g render: error: worker processes died 4 times"), out.stderr


def test_default_path_does_not_import_dask(tmp_path):
    # A real `s3g render` on 2 local worker processes (the default executor), then graphs of a session.
    code = f"""
import sys
from pathlib import Path
import worlds
from experiments.cli import main
from s3g.graph_dataset import build_graph_dataset
w = Path({str(tmp_path)!r})
(w / "world.json").write_text(worlds.generate_world(worlds.WorldConfig.preset("tiny"), seed=0).to_json())
rc = main(["render", "--world", str(w / "world.json"), "--sessions", "WI", "--out", str(w / "D"), "--size", "64x80",
           "--step", "6", "--workers", "2", "--chunk-frames", "4", "--no-progress"])
assert rc == 0, rc
assert len(build_graph_dataset(w / "D", "WI", progress=False)) > 4
print("BAD", sorted(m for m in sys.modules if m.split(".")[0] in ("dask", "distributed")))
"""
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    assert "BAD []" in out.stdout


@pytest.mark.parametrize("backend", ["local", "dask"])
def test_graph_dataset_on_an_executor_equals_the_serial_build(backend, request, nclt_fixture, tmp_path):
    import numpy as np

    from s3g.graph_dataset import build_graph_dataset

    ex = request.getfixturevalue({"local": "local2", "dask": "dask2"}[backend])
    root, labels = nclt_fixture
    kw = dict(labels_root=labels, progress=False)
    ref = build_graph_dataset(root, "2012-01-22", cache_dir=tmp_path / "serial", **kw)
    got = build_graph_dataset(root, "2012-01-22", cache_dir=tmp_path / "ex", executor=ex, chunk_frames=7, **kw)
    assert got.cache_path.name == ref.cache_path.name and len(got) == len(ref) == 60
    with np.load(ref.cache_path) as a, np.load(got.cache_path) as b:
        assert a.files == b.files
        for k in a.files:
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), k
    for x, y in zip(ref, got, strict=True):
        assert x.utime == y.utime and np.array_equal(x.regions, y.regions)
        assert np.array_equal(x.graph.code, y.graph.code) and np.array_equal(x.graph.edge_index, y.graph.edge_index)


def test_check_shared_folder(tmp_path, dask2):
    from experiments.executors import check_shared_folder

    check_shared_folder(InlineExecutor(), tmp_path / "not-created")  # local: nothing to check
    assert not (tmp_path / "not-created").exists()
    check_shared_folder(dask2, tmp_path / "out")  # created, and both workers see it
    assert (tmp_path / "out").is_dir()
    assert dask2.missing_path(str(tmp_path / "nowhere")) == sorted(dask2.worker_pids())

    class Remote:
        def missing_path(self, path):
            return ["tcp://10.0.0.5:4000", "tcp://10.0.0.6:4000"]

    with pytest.raises(ExecutorError, match=r"out2: not visible to Dask workers tcp://10.0.0.5:4000, tcp://10.0.0.6"):
        check_shared_folder(Remote(), tmp_path / "out2")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ExecutorError, match="cannot create"):
        check_shared_folder(Remote(), tmp_path / "file" / "sub")
