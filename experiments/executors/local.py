"""Executors on this machine: inline and local worker processes; the executor protocol and errors."""

from __future__ import annotations

import collections
import concurrent.futures as cf
import contextlib
import multiprocessing as mp
import os
import re
import sys
import threading
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, runtime_checkable

__all__ = [
    "Executor",
    "ExecutorError",
    "WorkerLostError",
    "InlineExecutor",
    "LocalProcessExecutor",
    "single_threaded",
    "SCHEDULER_HELP",
    "WORKER_ENV",
    "UNTRIMMED_ENV",
]

SCHEDULER_HELP = (
    "where chunks run: local (worker processes, default), local:N, inline, "
    "local-cluster:N (a Dask LocalCluster of N one-thread worker processes) or "
    "tcp://HOST:PORT (a running Dask scheduler; needs pip install -e '.[dask]')"
)
_ADDRESS = re.compile(r"(tcp|tls|ws|wss|ucx)://[^\s:/]+:\d{1,5}")


# What a Dask nanny puts in a new worker's environment (distributed.nanny.pre-spawn-environ):
# one-thread BLAS/OpenMP pools and eager malloc trimming. Local workers get the same,
# so that equal worker counts compare equal work. A value the user set wins.
WORKER_ENV = {
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MALLOC_TRIM_THRESHOLD_": "65536",
}
#: :data:`WORKER_ENV` without the malloc trimming, for workers that allocate and free large arrays per task
#: (a fixed trim threshold also turns off glibc's adaptive mmap threshold, so every large array is mapped and
#: unmapped afresh): the experiments' scene-graph builds of the demo's render took 22 s with it, 16-19 s
#: without (serial: 29 s), and the demo's segmenter ran 4.5 times slower per frame with it.
UNTRIMMED_ENV = {k: v for k, v in WORKER_ENV.items() if k != "MALLOC_TRIM_THRESHOLD_"}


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
    environment a Dask nanny gives its workers (:data:`WORKER_ENV`; ``env`` to change it). A worker that dies (OOM
    killer, ``kill -9``) breaks the pool: it is restarted and the unfinished tasks
    run again, at most ``max_restarts`` times per call (``restarts`` counts them).

    Args:
        workers: processes (default: CPU cores).
        initializer: run once in each worker before its first task.
        start_method: ``spawn`` or ``forkserver`` (``fork`` would copy pybullet clients).
        max_restarts: pool restarts per :meth:`map_unordered` call before giving up.
        env: the variables new workers get where the user has not set them: :data:`WORKER_ENV` (the
            default, a Dask worker's) or :data:`UNTRIMMED_ENV`.
    """

    def __init__(
        self,
        workers: int | None = None,
        *,
        initializer: Callable[[], None] | None = single_threaded,
        start_method: str = "spawn",
        max_restarts: int = 3,
        env: dict[str, str] | None = None,
    ) -> None:
        n = (os.cpu_count() or 1) if workers is None else int(workers)
        if n < 1:
            raise ExecutorError(f"workers: expected >= 1, got {workers}")
        if start_method not in ("spawn", "forkserver"):
            raise ExecutorError(f"start_method: expected spawn or forkserver, got {start_method!r}")
        self.workers, self._init, self._method, self.max_restarts = n, initializer, start_method, max_restarts
        self._env = dict(WORKER_ENV if env is None else env)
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
        if self._pool is not None and getattr(self._pool, "_broken", False):
            self._drop_pool()  # a worker died between calls (idle kill, OOM): start afresh
            self.restarts += 1
        try:
            while queue or running:
                pool = self._get_pool()
                # A bounded window: tasks stay on this side until a slot frees up, and a
                # broken pool loses at most the window.
                broken = False
                while queue and len(running) < 2 * self.workers:
                    i = queue.popleft()
                    try:
                        with _spawn_env(self._env):  # submit() starts the pool's processes on demand
                            running[pool.submit(_call, fn, self._init, tasks[i])] = i
                    except BrokenProcessPool:  # a worker died since the last wait
                        queue.appendleft(i)
                        broken = True
                        break
                done = set() if broken else cf.wait(running, return_when=cf.FIRST_COMPLETED)[0]
                if broken or any(isinstance(f.exception(), BrokenProcessPool) for f in done):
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
                        raise WorkerLostError(
                            f"worker processes died {restarts} times; {len(queue)} tasks "
                            f"unfinished (out of memory? see the kernel log)"
                        )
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
