"""The runner's worker-process jobs and the process pool that maps them.

Each job takes one picklable tuple and returns bytes or plain data, so that
:class:`experiments.run.experiment.Experiment` can run it in a spawned process and
write its result into the stage cache in the parent.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import tempfile
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np

from common.files import atomic_write_bytes
from experiments.executors import WorkerLostError
from experiments.run.config import ExperimentConfig
from experiments.run.protocol import (
    SessionTable,
    make_env,
    run_episodes,
)
from s3g.episodes import EpisodeStats
from s3g.planner import NNQL, NNQLConfig
from s3g.training import save_model, train_gcn

__all__ = ["score_key", "parallel_map", "graph_executor", "GRAPH_PARALLEL_FRAMES"]

#: Frames (over every session) from which :func:`graph_executor` builds the scene graphs on worker processes:
#: starting them takes about a second, a serial build about 3 ms per frame and merge setting.
GRAPH_PARALLEL_FRAMES = 1000


def score_key(method: str, feature: str, merge: bool, edges: bool, db: str, query: str) -> str:
    """Name of a score table: ``method|feature|merge|edges|db|query`` (db ``-`` for the GCN)."""
    return f"{method}|{feature}|{int(merge)}|{int(edges)}|{db}|{query}"


def _cached_only(out: Path) -> None:
    raise RuntimeError(f"cache entry {out} vanished while the run was using it")


def _gcn_job(args: tuple) -> dict[str, bytes]:
    """Train one GCN (a worker-process job); returns its model folder as file name -> bytes."""
    import torch

    items, labels, mc, tc, seed, grid, merge = args
    torch.set_num_threads(1)
    res = train_gcn(items, labels, mc, tc, seed=seed, progress=False)
    with tempfile.TemporaryDirectory() as d:
        save_model(
            d,
            res.classifier,
            grid,
            extra={
                "merge": merge,
                "seed": seed,
                "best_epoch": res.best_epoch,
                "history": [{k: (None if v != v else v) for k, v in h.items()} for h in res.history],
            },
        )
        return {p.name: p.read_bytes() for p in sorted(Path(d).iterdir())}


def _episodes_job(args: tuple) -> EpisodeStats:
    """One evaluation run (a worker-process job): N episodes of a policy on one pair."""
    test, scores, route, cfg_dict, policy, seed = args
    cfg = ExperimentConfig.from_dict(cfg_dict)
    return run_episodes(make_env(test, scores, route, cfg), policy, cfg.episodes_per_pair, seed)


def _write_files(out: Path, files: dict[str, bytes]) -> None:
    for name, data in files.items():
        atomic_write_bytes(out / name, data)


def _nnql_job(args: tuple) -> bytes:
    """Train one NNQL planner (a worker-process job); returns its saved ``.npz`` bytes."""
    sc, along_m, place, cfg_dict, ncfg_dict, seed = args
    cfg = ExperimentConfig.from_dict(cfg_dict)
    n = len(along_m)
    tab = SessionTable("map", np.zeros(n, np.int64), np.zeros((n, 2)), along_m, place)
    planner = NNQL(sc.shape[1], cfg.env.num_actions, NNQLConfig(**ncfg_dict))
    planner.learn(make_env(tab, sc, tab, cfg), cfg.nnql_episodes, np.random.default_rng(seed), progress=False)
    with tempfile.TemporaryDirectory() as d:
        return planner.save(Path(d) / "nnql.npz").read_bytes()


def parallel_map(fn, jobs: list, workers: int) -> Iterator:
    """``map(fn, jobs)`` in order, over up to ``workers`` spawned processes (in-process for one).

    Children get one BLAS/OpenMP thread each: the jobs are small and the cores are the workers.
    """
    if workers <= 1 or len(jobs) <= 1:
        return map(fn, jobs)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=mp.get_context("spawn"))

    def results() -> Iterator:
        with pool:
            try:
                yield from pool.map(fn, jobs)
            except BrokenProcessPool:
                raise WorkerLostError(
                    f"a worker process died running {fn.__name__} (out of memory? see the kernel log)"
                ) from None

    return results()


def graph_executor(cfg: ExperimentConfig, src, seasons) -> contextlib.AbstractContextManager:
    """The executor of the runner's scene-graph builds (:func:`s3g.graph_dataset.build_graph_dataset`).

    ``cfg.workers`` (0: one per core) local processes when the sessions hold :data:`GRAPH_PARALLEL_FRAMES`
    frames or more, else None (in-process). One pool serves every session, started on the first build
    the cache does not hold; the graphs and cache files are those of a serial build. On the demo's render
    the ten builds took 16-19 s on 2 workers against 29 s serial.
    """
    from experiments.executors.local import UNTRIMMED_ENV, LocalProcessExecutor
    from s3g.datasets import load_session

    n = cfg.workers or os.cpu_count() or 1
    if n > 1:
        frames = sum(len(load_session(src.root, src.sessions[s], labels_root=src.labels_root).frames) for s in seasons)
        if frames >= GRAPH_PARALLEL_FRAMES:
            return LocalProcessExecutor(n, env=UNTRIMMED_ENV)
    return contextlib.nullcontext()
