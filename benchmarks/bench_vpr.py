"""Speed of the place classifiers on CPU: GCN inference and training, kNN and NBNN queries.

Run: ``.venv/bin/python benchmarks/bench_vpr.py [--threads 1] [--nodes 5 25]``

Graphs are random but shaped like real S2Gs (5-25 nodes, about 2 edges per node,
consistent BRS codes); the figures do not depend on what the graphs mean.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.gcn import GCN, GCNClassifier, GCNConfig, collate
from s3g.graph import SceneGraph
from s3g.training import TrainConfig, train_gcn


def random_graph(rng: np.random.Generator, lo: int, hi: int) -> SceneGraph:
    n = int(rng.integers(lo, hi + 1))
    cat, bearing, rng_ = rng.integers(0, 7, n), rng.integers(0, 9, n), rng.integers(0, 3, n)
    pairs = {(min(a, b), max(a, b)) for a, b in rng.integers(0, n, (2 * n, 2)) if a != b}
    ei = np.array(sorted(pairs), dtype=np.int64).reshape(-1, 2).T.copy()
    return SceneGraph(
        808,
        616,
        cat,
        rng.integers(100, 10**5, n),
        rng.random((n, 2)) * 600,
        bearing,
        rng_,
        cat * 27 + bearing * 3 + rng_,
        ei,
        rng.integers(0, 8, ei.shape[1]),
    )


def best_of(fn, repeats: int) -> float:
    """Best wall time of ``repeats`` calls, seconds (the least disturbed by other load)."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--nodes", type=int, nargs=2, default=(5, 25))
    ap.add_argument("--map", type=int, default=10_000)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    graphs = [random_graph(rng, *args.nodes) for _ in range(args.map)]
    nodes = np.mean([g.num_nodes for g in graphs])
    edges = np.mean([g.num_edges for g in graphs])
    print(f"graphs: {nodes:.1f} nodes, {edges:.1f} edges on average; torch threads {args.threads}")

    print("GCN inference, µs per S2G (model only = pre-collated batch; + collate = from SceneGraphs)")
    for feats, edges_on in [("brs", False), ("3hot", False), ("brs", True)]:
        clf = GCNClassifier(GCN(GCNConfig(features=feats, edges=edges_on, num_classes=100)))
        for bs in (1, 1024):
            batch = graphs[:bs]
            gb = collate(batch, feats, edges_on)
            reps = 300 if bs == 1 else 30
            t_model = best_of(lambda gb=gb, clf=clf: clf.predict_scores(gb), reps) / bs * 1e6
            t_all = best_of(lambda batch=batch, clf=clf: clf.predict_scores(batch), reps) / bs * 1e6
            print(
                f"  {feats:4s} edges={edges_on!s:5s} batch {bs:4d}: model {t_model:7.1f} µs, + collate {t_all:7.1f} µs"
            )

    labels = rng.integers(0, 100, args.map)
    queries = [random_graph(rng, *args.nodes) for _ in range(256)]
    print(f"baselines, ms per query against a map of {args.map} images")
    knn = KNNClassifier.fit(graphs, labels, 100, k=5)
    t0 = time.perf_counter()
    nbnn = NBNNClassifier.fit(graphs, labels, 100, features="brs")
    t_fit = time.perf_counter() - t0
    for name, clf in (("kNN k=5", knn), ("NBNN brs", nbnn)):
        for bs in (1, 256):
            t = best_of(lambda clf=clf, bs=bs: clf.predict_scores(queries[:bs]), 20 if bs == 1 else 3) / bs * 1e3
            print(f"  {name:9s} batch {bs:3d}: {t:.3f} ms")
    print(f"  NBNN fit (table of nearest distances): {t_fit * 1e3:.1f} ms")
    for feats in ("3hot", "s"):
        nb = NBNNClassifier.fit(graphs, labels, 100, features=feats)
        t = best_of(lambda nb=nb: nb.predict_scores(queries[:1]), 20) * 1e3
        print(f"  NBNN {feats:4s} batch   1: {t:.3f} ms")

    n_train = 2048
    tc = TrainConfig(epochs=3, batch_size=64, patience=10)
    for feats, edges_on in [("brs", False), ("brs", False), ("brs", True)]:  # first run warms up
        cfg = GCNConfig(features=feats, edges=edges_on, num_classes=100)
        t0 = time.perf_counter()
        res = train_gcn(
            graphs[:n_train],
            labels[:n_train],
            cfg,
            tc,
            seed=0,
            val_items=graphs[n_train : n_train + 256],
            val_labels=labels[n_train : n_train + 256],
            progress=False,
        )
        dt = time.perf_counter() - t0
        seen = n_train * len(res.history)
        print(f"training {feats} edges={edges_on}: {seen / dt:.0f} graphs/s (batch 64, incl. collate and validation)")


if __name__ == "__main__":
    main()
