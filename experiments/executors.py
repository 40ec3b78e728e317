"""Where the chunks of a job run: local worker processes (the default) or a Dask cluster.

``render.render_dataset``, ``s3g.graph_dataset.build_graph_dataset`` and the stress
sweeps take an optional ``executor``. Those packages may not import ``experiments``
(nor dask), so the executor is a duck-typed protocol, :class:`Executor`:

* ``map_unordered(fn, tasks)`` runs the picklable module-level ``fn`` on every task
  and yields ``(task_index, result)`` as tasks finish, in any order;
* ``workers`` is the number of tasks that can run at once (int, may change on a cluster);
* ``close()`` releases the workers (executors are also context managers).

The same task function runs under every backend. Tasks must be idempotent (the
render chunks are: a chunk skips frames that are complete on disk), because a task
whose worker dies is run again: by Dask's scheduler, or by :class:`LocalProcessExecutor`
restarting its pool. A task that raises is not retried; its exception reaches the
caller. Inside one worker process tasks run one at a time, since the task functions
keep per-process caches (a loaded pybullet scene) that are not thread-safe.

:func:`make_executor` turns a ``--scheduler`` value into an executor. Only the Dask
backends import dask, so the default path runs without it installed.

Example:
    >>> with make_executor("inline") as ex:
    ...     sorted(ex.map_unordered(abs, [-2, 3]))
    [(0, 2), (1, 3)]
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import contextlib
import multiprocessing as mp
import os
import re
import sys
import threading
import time
import uuid
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, runtime_checkable

__all__ = ["Executor", "ExecutorError", "WorkerLostError", "InlineExecutor", "LocalProcessExecutor",
           "DaskExecutor", "make_executor", "check_shared_folder", "single_threaded", "SCHEDULER_HELP", "WORKER_ENV"]  # fmt: skip

SCHEDULER_HELP = ("where chunks run: local (worker processes, default), local:N, inline, "
                  "local-cluster:N (a Dask LocalCluster of N one-thread worker processes) or "
                  "tcp://HOST:PORT (a running Dask scheduler; needs pip install -e '.[dask]')")  # fmt: skip
_ADDRESS = re.compile(r"(tcp|tls|ws|wss|ucx)://[^\s:/]+:\d{1,5}")


# What a Dask nanny puts in a new worker's environment (distributed.nanny.pre-spawn-environ):
# one-thread BLAS/OpenMP pools and eager malloc trimming. Local workers get the same,
# so that equal worker counts compare equal work. A value the user set wins.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
              "MALLOC_TRIM_THRESHOLD_": "65536"}  # fmt: skip


@contextlib.contextmanager
def _spawn_env(env: dict[str, str]):
    """Put ``env`` (unless already set) into os.environ while new processes start, then restore it."""
    added = [k for k in env if k not in os.environ]
    os.environ.update({k: env[k] for k in added})
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


class ExecutorError(ValueError):
    """A bad ``--scheduler`` value, a missing dask install, or a scheduler that cannot be reached."""


class WorkerLostError(RuntimeError):
    """Worker processes kept dying: the job gave up after the allowed restarts (local pool) or
    resubmissions (Dask ``KilledWorker``). The ``s3g`` CLI prints it as one line, exit code 2."""


@runtime_checkable
class Executor(Protocol):
    """What render, s3g and the stress sweeps need from an executor."""

    @property
    def workers(self) -> int: ...

    def map_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[tuple[int, Any]]: ...

    def close(self) -> None: ...


def single_threaded() -> None:
    """Pin native thread pools to one thread per process: one worker is one core."""
    import cv2

    cv2.setNumThreads(1)
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)


_TASK_LOCK = threading.Lock()
_READY: set = set()


def _call(fn: Callable[[Any], Any], init: Callable[[], None] | None, task: Any) -> Any:
    """Run ``fn(task)`` in a worker: ``init`` once per process, one task at a time."""
    with _TASK_LOCK:
        if init is not None and init not in _READY:
            init()
            _READY.add(init)
        return fn(task)


class _Base:
    workers: int

    def close(self) -> None:  # pragma: no cover - overridden
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class InlineExecutor(_Base):
    """Runs tasks one after another in this process (debugging, tests, one-core machines)."""

    workers = 1

    def __init__(self, *, initializer: Callable[[], None] | None = None) -> None:
        self._init = initializer

    def map_unordered(self, fn, tasks):
        for i, t in enumerate(list(tasks)):
            yield i, _call(fn, self._init, t)


class LocalProcessExecutor(_Base):
    """A pool of worker processes on this machine (``spawn``: each starts clean).

    The pool is created on first use and kept until :meth:`close`, so the workers'
    caches (a loaded scene) carry over between calls. Workers start with the
    environment a Dask nanny gives its workers (:data:`WORKER_ENV`). A worker that dies (OOM
    killer, ``kill -9``) breaks the pool: it is restarted and the unfinished tasks
    run again, at most ``max_restarts`` times per call (``restarts`` counts them).

    Args:
        workers: processes (default: CPU cores).
        initializer: run once in each worker before its first task.
        start_method: ``spawn`` or ``forkserver`` (``fork`` would copy pybullet clients).
        max_restarts: pool restarts per :meth:`map_unordered` call before giving up.
    """

    def __init__(self, workers: int | None = None, *, initializer: Callable[[], None] | None = single_threaded,
                 start_method: str = "spawn", max_restarts: int = 3) -> None:  # fmt: skip
        n = (os.cpu_count() or 1) if workers is None else int(workers)
        if n < 1:
            raise ExecutorError(f"workers: expected >= 1, got {workers}")
        if start_method not in ("spawn", "forkserver"):
            raise ExecutorError(f"start_method: expected spawn or forkserver, got {start_method!r}")
        self.workers, self._init, self._method, self.max_restarts = n, initializer, start_method, max_restarts
        self._pool: cf.ProcessPoolExecutor | None = None
        self.restarts = 0  # pool restarts after a dead worker, over the executor's life

    def _get_pool(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            self._pool = cf.ProcessPoolExecutor(self.workers, mp_context=mp.get_context(self._method))
        return self._pool

    def _drop_pool(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def map_unordered(self, fn, tasks):
        tasks = list(tasks)
        queue = collections.deque(range(len(tasks)))
        running: dict[cf.Future, int] = {}
        restarts = 0
        try:
            while queue or running:
                pool = self._get_pool()
                # A bounded window: tasks stay on this side until a slot frees up, and a
                # broken pool loses at most the window.
                while queue and len(running) < 2 * self.workers:
                    i = queue.popleft()
                    with _spawn_env(WORKER_ENV):  # submit() starts the pool's processes on demand
                        running[pool.submit(_call, fn, self._init, tasks[i])] = i
                done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                if any(isinstance(f.exception(), BrokenProcessPool) for f in done):
                    done, _ = cf.wait(running)  # the broken pool fails every future it holds
                    lost = []
                    for f in done:
                        i = running.pop(f)
                        if isinstance(f.exception(), BrokenProcessPool):
                            lost.append(i)
                        else:
                            yield i, f.result()  # finished before the break: keep it
                    queue.extendleft(sorted(lost, reverse=True))
                    self._drop_pool()
                    restarts += 1
                    self.restarts += 1
                    if restarts > self.max_restarts:
                        raise WorkerLostError(f"worker processes died {restarts} times; {len(queue)} tasks "
                                              f"unfinished (out of memory? see the kernel log)")  # fmt: skip
                    continue
                for f in done:
                    yield running.pop(f), f.result()  # a task's own exception propagates
        finally:
            for f in running:
                f.cancel()

    def worker_pids(self) -> dict[str, int]:
        """Worker name -> process id of the current pool (empty before the first task)."""
        procs = dict(self._pool._processes or {}) if self._pool is not None else {}
        return {f"process-{k}": pid for k, pid in enumerate(sorted(procs))}

    def close(self) -> None:
        self._drop_pool()


class DaskExecutor(_Base):
    """Tasks as Dask futures on a ``dask.distributed`` cluster.

    The scheduler re-runs the tasks of a worker that dies on the other workers (a
    ``LocalCluster``'s nanny also restarts it). When a task outlives
    ``distributed.scheduler.allowed-failures`` worker deaths Dask gives up with
    ``KilledWorker``; this executor then submits it afresh, at most ``max_resubmits``
    times. Build one with :meth:`connect` or :meth:`local_cluster`, or wrap a client.

    Args:
        client: a connected ``distributed.Client``.
        cluster: a cluster this executor owns and closes with the client.
        initializer: run once in each worker process before its first task.
        max_resubmits: fresh submissions of a task after ``KilledWorker``.
    """

    def __init__(self, client, *, cluster=None, initializer: Callable[[], None] | None = single_threaded,
                 max_resubmits: int = 3) -> None:  # fmt: skip
        self.client, self._cluster, self._init, self.max_resubmits = client, cluster, initializer, max_resubmits

    @classmethod
    def connect(cls, address: str, *, timeout_s: float = 20.0, **kw) -> DaskExecutor:
        """Connect to a running scheduler at ``address`` (``tcp://HOST:PORT``)."""
        Client = _distributed().Client
        try:
            client = Client(address, timeout=f"{timeout_s}s")
        except OSError as exc:  # TimeoutError and refused connections are OSErrors
            raise ExecutorError(f"--scheduler {address}: cannot connect ({exc})") from None
        return cls(client, **kw)

    @classmethod
    def local_cluster(cls, n_workers: int, **kw) -> DaskExecutor:
        """Start a ``LocalCluster`` of ``n_workers`` one-thread worker processes (closed with the executor)."""
        dd = _distributed()
        if n_workers < 1:
            raise ExecutorError(f"--scheduler local-cluster:{n_workers}: expected >= 1 workers")
        # ":0": a free port for the dashboard/HTTP server, so that several clusters can run at once.
        cluster = dd.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                  dashboard_address=":0")  # fmt: skip
        return cls(dd.Client(cluster), cluster=cluster, **kw)

    @property
    def workers(self) -> int:
        return int(sum(self.client.nthreads().values()))

    def map_unordered(self, fn, tasks):
        dd = _distributed()
        tasks = list(tasks)
        queue = collections.deque(range(len(tasks)))
        tries: collections.Counter = collections.Counter()
        token, name = uuid.uuid4().hex[:8], getattr(fn, "__name__", "task")
        index: dict[str, int] = {}
        live: dict[str, Any] = {}
        ac = dd.as_completed()
        window, refreshed = max(4, 2 * self.workers), time.monotonic()

        def fill() -> None:
            while queue and len(index) < window:
                i = queue.popleft()
                f = self.client.submit(_call, fn, self._init, tasks[i], pure=False,
                                       key=f"{name}-{token}-{i}-{tries[i]}")  # fmt: skip
                index[f.key], live[f.key] = i, f
                ac.add(f)

        fill()
        try:
            for f in ac:
                i = index.pop(f.key)
                live.pop(f.key)
                killed = f.status == "error" and isinstance(f.exception(), dd.KilledWorker)
                if killed and tries[i] < self.max_resubmits:
                    tries[i] += 1
                    queue.appendleft(i)
                elif killed:
                    raise WorkerLostError(f"Dask workers died running task {i} ({tries[i] + 1} submissions; "
                                          f"out of memory? see the workers' logs)")  # fmt: skip
                else:
                    result = f.result()  # raises the task's exception with its remote traceback
                    f.release()
                    yield i, result
                if time.monotonic() - refreshed > 2.0:  # workers join and leave a real cluster
                    window, refreshed = max(4, 2 * self.workers), time.monotonic()
                fill()
        finally:
            if live:  # the caller stopped early or a task failed: drop the rest
                self.client.cancel(list(live.values()))

    def worker_pids(self) -> dict[str, int]:
        """Worker address -> process id (for tests and diagnostics)."""
        return self.client.run(os.getpid)

    def missing_path(self, path: str) -> list[str]:
        """Addresses of workers that do not see the folder ``path`` (expected on a shared filesystem)."""
        seen = self.client.run(os.path.isdir, str(path))
        return sorted(addr for addr, ok in seen.items() if not ok)

    def close(self) -> None:
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


def check_shared_folder(executor, folder) -> None:
    """Raise unless every worker of ``executor`` sees ``folder`` (created here if missing).

    Local executors share this machine's filesystem (nothing to check); Dask
    workers on other nodes must see the folder at the same path (a shared filesystem).

    Raises:
        ExecutorError: naming the folder and the workers that do not see it, or
            that the folder cannot be created.
    """
    if not hasattr(executor, "missing_path"):
        return
    path = os.path.abspath(folder)
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as exc:
        raise ExecutorError(f"output folder {path}: cannot create it ({exc.strerror or exc})") from None
    missing = executor.missing_path(path)
    if missing:
        more = f" and {len(missing) - 3} more" if len(missing) > 3 else ""
        raise ExecutorError(f"{path}: not visible to Dask workers {', '.join(missing[:3])}{more}; the output folder "
                            f"must be on a filesystem shared by the client and every worker")  # fmt: skip


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ExecutorError("a Dask scheduler needs dask.distributed: pip install -e '.[dask]'") from None
    return distributed


def make_executor(spec: str | None = None, *, workers: int | None = None):
    """The executor a ``--scheduler`` value names.

    Args:
        spec: None, ``local`` or ``local:N`` (worker processes), ``inline`` (this
            process), ``local-cluster`` or ``local-cluster:N`` (Dask ``LocalCluster``),
            or a scheduler address ``tcp://HOST:PORT``.
        workers: worker count for ``local`` and ``local-cluster`` without ``:N``
            (default: CPU cores).

    Raises:
        ExecutorError: an unknown value, a bad worker count, dask missing, or no scheduler at the address.
    """
    text = "local" if spec is None or not str(spec).strip() else str(spec).strip()
    kind, sep, count = text.partition(":")
    if _ADDRESS.fullmatch(text):
        return DaskExecutor.connect(text)
    if kind in ("local", "local-cluster", "inline") and not (sep and kind == "inline"):
        if sep:
            if not count.isdigit() or int(count) < 1:
                raise ExecutorError(f"--scheduler {text}: expected {kind}:N with N >= 1 workers")
            n = int(count)
        else:
            n = workers if workers is not None else os.cpu_count() or 1
        if kind == "inline":
            return InlineExecutor(initializer=None)
        return LocalProcessExecutor(n) if kind == "local" else DaskExecutor.local_cluster(n)
    raise ExecutorError(f"--scheduler {text!r}: expected local, local:N, inline, local-cluster:N or "
                        f"tcp://HOST:PORT")  # fmt: skip
