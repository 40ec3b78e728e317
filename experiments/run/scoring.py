"""Per-frame classifier outputs: every (method, feature, merge, database, query) score table.

The particle filter and the planner only ever look rows up in these tables, so each
classifier runs once per frame. Also the speed figures (ms per S2G) of the graph
builder and of each classifier, measured on the same frames.

kNN with S features: :class:`s3g.baselines.KNNClassifier` votes over 189-bin BRS
code histograms. For the S (semantics-only) column we keep its neighbour search and
voting but feed 7-bin category-count histograms, embedded in the 189 columns at
``category * 27`` so that L2 distances equal those of the 7-bin vectors.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Sequence

import numpy as np
import torch

from s3g.baselines import KNNClassifier, NBNNClassifier, code_histograms
from s3g.classifier import as_observations
from s3g.graph import build_scene_graph

__all__ = ["s_histograms", "fit_baseline", "predict_all", "digest_arrays", "time_graph_build", "time_classifier"]


def s_histograms(batch: Sequence) -> np.ndarray:
    """(B, 189) float64: each image's category counts at columns ``category * 27``, zeros elsewhere."""
    obs = as_observations(batch)
    out = np.zeros((len(obs), 189), dtype=np.float64)
    for i, o in enumerate(obs):
        counts = np.bincount(o.graph.category, minlength=7)
        out[i, np.arange(7) * 27] = counts
    return out


class _KNNOverS:
    """kNN on 7-bin category histograms (see the module docstring)."""

    def __init__(self, items: Sequence, labels: np.ndarray, num_classes: int, k: int) -> None:
        self.knn = KNNClassifier(s_histograms(items), labels, num_classes, k)
        self.num_classes = num_classes

    def predict_scores(self, batch: Sequence) -> np.ndarray:
        nb = self.knn.neighbours(s_histograms(batch))
        k = self.knn.k
        scores = np.zeros((nb.shape[0], self.num_classes), dtype=np.float32)
        np.add.at(scores, (np.repeat(np.arange(nb.shape[0]), k), self.knn.labels[nb].ravel()), 1.0 / k)
        return scores


def fit_baseline(method: str, feature: str, items: Sequence, labels: np.ndarray, num_classes: int, k: int):
    """A fitted kNN or NBNN classifier over a map (database) session.

    Args:
        method: ``"knn"`` or ``"nbnn"``.
        feature: ``"s"`` or ``"brs"`` (NBNN also takes ``"3hot"``).
        items: the map session's graph items.
        labels: (M,) int64 their place classes.
        num_classes: C.
        k: kNN neighbours.
    """
    if method == "knn":
        if feature == "brs":
            return KNNClassifier(code_histograms(items), labels, num_classes, k)
        if feature == "s":
            return _KNNOverS(items, labels, num_classes, k)
        raise ValueError(f"kNN: unsupported feature {feature!r}; expected 's' or 'brs'")
    if method == "nbnn":
        return NBNNClassifier.fit(items, labels, num_classes, features=feature)
    raise ValueError(f"unknown baseline method {method!r}; expected 'knn' or 'nbnn'")


def predict_all(classifier, items: Sequence, batch: int = 512) -> np.ndarray:
    """(N, C) float32 scores of all items, in batches."""
    parts = [classifier.predict_scores(list(items[a : a + batch])) for a in range(0, len(items), batch)]
    if not parts:
        return np.zeros((0, classifier.num_classes), dtype=np.float32)
    return np.concatenate(parts).astype(np.float32)


def digest_arrays(*arrays: np.ndarray, extra: str = "") -> str:
    """Hex SHA-256 (16 chars) over arrays' dtype, shape and bytes plus a string: a content cache key."""
    h = hashlib.sha256(extra.encode())
    for a in arrays:
        a = np.ascontiguousarray(a)
        h.update(f"{a.dtype}|{a.shape}|".encode())
        h.update(a.tobytes())
    return h.hexdigest()[:16]


def time_graph_build(label_images: Sequence[np.ndarray], merge: bool, repeats: int = 1) -> float:
    """Mean ms per image of :func:`s3g.build_scene_graph` over ``label_images``."""
    if not label_images:
        return float("nan")
    t = time.perf_counter()
    for _ in range(repeats):
        for ids in label_images:
            build_scene_graph(ids, merge=merge)
    return 1e3 * (time.perf_counter() - t) / (repeats * len(label_images))


def time_classifier(classifier, items: Sequence, n: int = 200) -> float:
    """Median ms per S2G of one-at-a-time ``predict_scores`` (batch 1, one thread) over up to ``n`` items.

    The median, not the mean, so that a scheduler hiccup on a shared machine does
    not dominate the figure.
    """
    items = list(items[:n])
    if not items:
        return float("nan")
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # single-threaded, as the benchmarks: no thread spin-up on a loaded machine
    try:
        classifier.predict_scores(items[:1])  # warm-up
        times = []
        for it in items:
            t = time.perf_counter()
            classifier.predict_scores([it])
            times.append(time.perf_counter() - t)
    finally:
        torch.set_num_threads(threads)
    return 1e3 * float(np.median(times))
