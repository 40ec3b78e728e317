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

import os

from experiments.executors.dask import DaskExecutor, check_shared_folder
from experiments.executors.local import (
    _ADDRESS,
    SCHEDULER_HELP,
    WORKER_ENV,
    Executor,
    ExecutorError,
    InlineExecutor,
    LocalProcessExecutor,
    WorkerLostError,
    single_threaded,
)

__all__ = [
    "Executor",
    "ExecutorError",
    "WorkerLostError",
    "InlineExecutor",
    "LocalProcessExecutor",
    "DaskExecutor",
    "make_executor",
    "check_shared_folder",
    "single_threaded",
    "SCHEDULER_HELP",
    "WORKER_ENV",
]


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
    raise ExecutorError(f"--scheduler {text!r}: expected local, local:N, inline, local-cluster:N or tcp://HOST:PORT")
