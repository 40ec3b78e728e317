"""The "more results" of the protocol: nodes, bits and milliseconds per S2G.

- Nodes (and edges) per S2G, with and without region merging, over every frame of
  every session.
- Bits per S2G from :func:`s3g.codec.bit_costs`: node codes, topology and edge
  codes, each fixed-width (the paper's 8 bits per node) and entropy-coded, plus the
  real container size. Averaged over an evenly spaced sample of the test seasons'
  frames (deterministic).
- Milliseconds per S2G (timings, kept out of ``results.json``): building the graph
  from a label image, GCN inference at batch 1, and a kNN / NBNN query, each with
  and without merging, measured on the same frames in this process.
"""

from __future__ import annotations

import os

import numpy as np

from s3g.codec import bit_costs
from s3g.datasets import load_session
from s3g.label_io import read_label_png

__all__ = ["graph_stats", "bit_stats", "speed_figures", "sample_indices", "BITS_PARALLEL_GRAPHS"]

#: Graphs from which :func:`bit_stats` codes them on worker processes (about 10 ms a graph; a worker
#: starts in about a second).
BITS_PARALLEL_GRAPHS = 400


def sample_indices(n: int, k: int) -> np.ndarray:
    """Up to ``k`` evenly spaced indices in ``0..n-1`` (all when n <= k)."""
    if n <= k:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, k).round().astype(np.int64))


def graph_stats(exp) -> dict:
    """Mean nodes and edges per S2G by merge setting, over all sessions' frames."""
    out = {}
    for merge in (True, False):
        n = [it.graph.num_nodes for r in exp.seasons for it in exp.datasets[(r, merge)].items]
        e = [it.graph.num_edges for r in exp.seasons for it in exp.datasets[(r, merge)].items]
        out["merge" if merge else "no_merge"] = {
            "nodes_mean": round(float(np.mean(n)), 3),
            "nodes_std": round(float(np.std(n)), 3),
            "edges_mean": round(float(np.mean(e)), 3),
            "graphs": len(n),
        }
    return out


def _bits_job(graphs: list) -> list[dict]:
    """:func:`s3g.codec.bit_costs` of each graph, as dicts (a worker-process job)."""
    return [bit_costs(g).as_dict() for g in graphs]


def bit_stats(exp, per_session: int = 200) -> dict:
    """Mean bits per S2G by part and merge setting over a sample of the test seasons.

    From :data:`BITS_PARALLEL_GRAPHS` graphs on, they are coded on the config's ``workers`` processes, one job
    per season and merge setting (the arithmetic coder is pure Python: 16.5 s for the demo's 1600 graphs in
    one process); the sums run here in a fixed order, so the figures are the same bytes for any number of
    workers.
    """
    from experiments.run.jobs import parallel_map

    tests = sorted({t for _, t in exp.cfg.pairs})
    keys = [(merge, season) for merge in (True, False) for season in tests]
    jobs = []
    for merge, season in keys:
        items = exp.datasets[(season, merge)].items
        jobs.append([items[int(i)].graph for i in sample_indices(len(items), per_session)])
    graphs = sum(len(job) for job in jobs)
    workers = (exp.cfg.workers or os.cpu_count() or 1) if graphs >= BITS_PARALLEL_GRAPHS else 1
    costs = dict(zip(keys, parallel_map(_bits_job, jobs, workers), strict=True))
    out = {}
    for merge in (True, False):
        sums: dict[str, float] = {}
        count = 0
        for season in tests:
            for d in costs[(merge, season)]:
                for part in ("fixed", "entropy"):
                    for k, v in d[part].items():
                        sums[f"{part}_{k}"] = sums.get(f"{part}_{k}", 0.0) + v
                sums["container_bits"] = sums.get("container_bits", 0.0) + 8 * d["container_bytes"]
                count += 1
        out["merge" if merge else "no_merge"] = {k: round(v / max(count, 1), 2) for k, v in sorted(sums.items())}
        out["merge" if merge else "no_merge"]["graphs"] = count
    return out


def speed_figures(exp, n: int = 100) -> dict:
    """ms per S2G of graph building and of each classifier (batch 1), with and without merging.

    Uses up to ``n`` evenly spaced frames of the first pair's test season.
    """
    from experiments.run.scoring import fit_baseline, time_classifier, time_graph_build  # torch: not in bit_stats' jobs

    test = exp.cfg.pairs[0][1]
    mapr = exp.cfg.pairs[0][0]
    sess = load_session(exp.src.root, exp.src.sessions[test], labels_root=exp.src.labels_root)
    idx = sample_indices(len(sess), n)
    images = [read_label_png(sess.frames[int(i)].label_path) for i in idx]
    out: dict[str, dict] = {}
    for merge in (True, False):
        key = "merge" if merge else "no_merge"
        items = [exp.datasets[(test, merge)].items[int(i)] for i in idx if int(i) < len(exp.datasets[(test, merge)])]
        rec = {"graph_build_ms": round(time_graph_build(images, merge), 4)}
        for feature in ("brs", "s"):
            rec[f"gcn_{feature}_ms"] = round(time_classifier(exp.models[(feature, merge, True)], items), 4)
            for method in ("knn", "nbnn"):
                clf = fit_baseline(
                    method,
                    feature,
                    exp.datasets[(mapr, merge)].items,
                    exp.tables[mapr].place,
                    exp.grid.num_classes,
                    exp.cfg.knn_k,
                )
                rec[f"{method}_{feature}_ms"] = round(time_classifier(clf, items), 4)
        rec["frames"] = len(items)
        rec["image_size"] = [int(images[0].shape[1]), int(images[0].shape[0])] if images else None
        out[key] = rec
    return out
