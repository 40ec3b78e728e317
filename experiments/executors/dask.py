"""The Dask backend: tasks as futures on a ``dask.distributed`` cluster (dask is imported lazily)."""

from __future__ import annotations

import collections
import os
import time
import uuid
from collections.abc import Callable
from typing import Any

from experiments.executors.local import ExecutorError, WorkerLostError, _Base, _call, single_threaded

__all__ = ["DaskExecutor", "check_shared_folder"]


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

    def __init__(
        self, client, *, cluster=None, initializer: Callable[[], None] | None = single_threaded, max_resubmits: int = 3
    ) -> None:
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
        cluster = dd.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=":0")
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
                f = self.client.submit(
                    _call, fn, self._init, tasks[i], pure=False, key=f"{name}-{token}-{i}-{tries[i]}"
                )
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
                    raise WorkerLostError(
                        f"Dask workers died running task {i} ({tries[i] + 1} submissions; "
                        f"out of memory? see the workers' logs)"
                    )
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
        raise ExecutorError(
            f"{path}: not visible to Dask workers {', '.join(missing[:3])}{more}; the output folder "
            f"must be on a filesystem shared by the client and every worker"
        )


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ExecutorError("a Dask scheduler needs dask.distributed: pip install -e '.[dask]'") from None
    return distributed
