"""The kNN and NBNN place-recognition baselines of the paper.

Both are fitted on a *map*: the observations of a training session with their
place labels, and both implement :class:`~s3g.classifier.PlaceClassifier`.

- :class:`KNNClassifier`: each image is its 189-bin BRS code histogram
  (:func:`s3g.encodings.code_histogram`); the k map images nearest in L2 vote,
  and the scores are the vote fractions. Distance ties are broken by map index
  (earlier map image first), vote ties by class index (as in
  :func:`s3g.ranking.reciprocal_rank`), so the result is deterministic.
- :class:`NBNNClassifier`: for each class, the L2 distance from each query node
  feature to the nearest map node feature of that class, averaged over the
  query's nodes; the smallest average wins. Scores are
  ``softmax(-distance / temperature)`` (rank-equivalent to ``-distance``).
  For the one-hot modes (``brs``, ``s``, ``3hot``) a node's feature takes at
  most 189 values, so the nearest-neighbour distances are precomputed into a
  (values × C) table once and a query costs one gather and one mean: exact and
  independent of the map size. The ``grid`` mode (continuous region
  histograms) uses one ``scipy.spatial.cKDTree`` per class.

Both are vectorized over the map (no Python loop per map item).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial import cKDTree

from s3g.classifier import as_observations
from s3g.encodings import FEATURE_DIMS, NUM_CODES, node_indices

__all__ = ["KNNClassifier", "NBNNClassifier", "code_histograms"]


def code_histograms(batch: Sequence) -> np.ndarray:
    """(B, 189) float64 BRS code histograms of a batch of observations."""
    obs = as_observations(batch)
    counts = np.array([o.graph.num_nodes for o in obs], dtype=np.int64)
    codes = np.concatenate([o.graph.code for o in obs] + [np.zeros(0, np.int64)]).astype(np.int64)
    rows = np.repeat(np.arange(len(obs)), counts)
    out = np.zeros((len(obs), NUM_CODES), dtype=np.float64)
    np.add.at(out, (rows, codes), 1.0)
    return out


def _check_labels(labels: np.ndarray, n: int, num_classes: int) -> np.ndarray:
    labels = np.asarray(labels, dtype=np.int64)
    if labels.shape != (n,):
        raise ValueError(f"map labels: expected shape ({n},), got {labels.shape}")
    if n and (labels.min() < 0 or labels.max() >= num_classes):
        raise ValueError(f"map labels: values outside 0..{num_classes - 1}")
    return labels


class KNNClassifier:
    """k nearest map images by L2 over code histograms; scores = vote fractions.

    Args:
        histograms: (M, 189) map descriptors.
        labels: (M,) int64 map classes.
        num_classes: C.
        k: neighbours that vote (clipped to M).
    """

    def __init__(self, histograms: np.ndarray, labels: np.ndarray, num_classes: int, k: int = 5) -> None:
        h = np.asarray(histograms, dtype=np.float64)
        if h.ndim != 2 or h.shape[1] != NUM_CODES or h.shape[0] == 0:
            raise ValueError(f"KNNClassifier: expected (M>=1, {NUM_CODES}) histograms, got {h.shape}")
        if k < 1:
            raise ValueError(f"KNNClassifier: k must be >= 1, got {k}")
        self.histograms = h
        self.labels = _check_labels(labels, h.shape[0], num_classes)
        self.num_classes = int(num_classes)
        self.k = int(min(k, h.shape[0]))
        self._sq = (h * h).sum(axis=1)

    method = "knn"

    @classmethod
    def fit(cls, items: Sequence, labels: np.ndarray, num_classes: int, k: int = 5) -> KNNClassifier:
        """Build from map observations and their labels."""
        return cls(code_histograms(items), labels, num_classes, k)

    def params(self) -> dict:
        """JSON-ready constructor parameters (with :meth:`state_arrays`, the whole classifier)."""
        return {"num_classes": self.num_classes, "k": self.k}

    def state_arrays(self) -> dict[str, np.ndarray]:
        return {"histograms": self.histograms, "labels": self.labels}

    @classmethod
    def from_state(cls, params: dict, arrays: dict[str, np.ndarray]) -> KNNClassifier:
        """Inverse of :meth:`params` + :meth:`state_arrays`."""
        return cls(arrays["histograms"], arrays["labels"], int(params["num_classes"]), int(params["k"]))

    def neighbours(self, queries: np.ndarray) -> np.ndarray:
        """(B, k) int64 map indices of the k nearest images, by (distance, index).

        Args:
            queries: (B, 189) histograms.
        """
        q = np.asarray(queries, dtype=np.float64)
        d = self._sq[None, :] - 2.0 * (q @ self.histograms.T) + (q * q).sum(axis=1, keepdims=True)
        k, m = self.k, d.shape[1]
        if k == m:
            return np.argsort(d, axis=1, kind="stable")
        part = np.argpartition(d, k - 1, axis=1)[:, :k]
        thr = np.take_along_axis(d, part, axis=1).max(axis=1)
        out = np.empty((q.shape[0], k), dtype=np.int64)
        for r in range(q.shape[0]):  # per query: candidates at or below the k-th distance
            cand = np.flatnonzero(d[r] <= thr[r])
            out[r] = cand[np.argsort(d[r, cand], kind="stable")[:k]]
        return out

    def predict_scores(self, batch: Sequence) -> np.ndarray:
        """(B, C) float32 vote fractions of the k nearest map images."""
        nb = self.neighbours(code_histograms(batch))
        scores = np.zeros((nb.shape[0], self.num_classes), dtype=np.float32)
        np.add.at(scores, (np.repeat(np.arange(nb.shape[0]), self.k), self.labels[nb].ravel()), 1.0 / self.k)
        return scores


def _value_keys(idx: np.ndarray, features: str) -> np.ndarray:
    """Map (N, K) node indices of a one-hot mode to a value key in 0..V-1."""
    if features == "3hot":
        return idx[:, 0] * 27 + (idx[:, 1] - 7) * 3 + (idx[:, 2] - 16)
    return idx[:, 0]


def _value_features(features: str) -> np.ndarray:
    """(V, D) float64 dense feature of every value key of a one-hot mode."""
    if features == "s":
        return np.eye(FEATURE_DIMS["s"])
    if features == "brs":
        return np.eye(NUM_CODES)
    key = np.arange(NUM_CODES)
    out = np.zeros((NUM_CODES, 19))
    out[key, key // 27] = 1.0
    out[key, 7 + (key % 27) // 3] = 1.0
    out[key, 16 + key % 3] = 1.0
    return out


class NBNNClassifier:
    """Naive-Bayes nearest neighbour over node features (paper's NBNN).

    Args:
        features: node-feature mode (``brs``, ``s``, ``3hot`` or ``grid``).
        num_classes: C.
        temperature: softmax temperature of the scores (> 0).
    """

    def __init__(self, features: str, num_classes: int, temperature: float = 0.1) -> None:
        if features not in ("brs", "s", "3hot", "grid"):
            raise ValueError(f"NBNNClassifier: unknown features {features!r}")
        if temperature <= 0:
            raise ValueError(f"NBNNClassifier: temperature must be > 0, got {temperature}")
        self.features = features
        self.num_classes = int(num_classes)
        self.temperature = float(temperature)
        self.prior = np.full(self.num_classes, 1.0 / self.num_classes)
        self.table: np.ndarray | None = None  # (V, C) nearest distances, one-hot modes
        self.trees: list[cKDTree | None] = []  # per class, grid mode
        self._grid_nodes = (np.zeros((0, 7)), np.zeros(0, np.int64))  # grid mode: map nodes, their class

    method = "nbnn"
    TIE_BREAK = 1e-3

    def params(self) -> dict:
        """JSON-ready constructor parameters (with :meth:`state_arrays`, the whole classifier)."""
        return {"features": self.features, "num_classes": self.num_classes, "temperature": self.temperature}

    def state_arrays(self) -> dict[str, np.ndarray]:
        if self.features == "grid":
            return {"prior": self.prior, "nodes": self._grid_nodes[0], "node_class": self._grid_nodes[1]}
        return {"prior": self.prior, "table": self.table}

    @classmethod
    def from_state(cls, params: dict, arrays: dict[str, np.ndarray]) -> NBNNClassifier:
        """Inverse of :meth:`params` + :meth:`state_arrays`."""
        self = cls(str(params["features"]), int(params["num_classes"]), float(params["temperature"]))
        self.prior = np.asarray(arrays["prior"], np.float64)
        if self.features == "grid":
            self._set_grid_nodes(np.asarray(arrays["nodes"], np.float64), np.asarray(arrays["node_class"], np.int64))
        else:
            self.table = np.asarray(arrays["table"], np.float64)
        if self.prior.shape != (self.num_classes,) or (
            self.table is not None and self.table.shape[1] != self.num_classes
        ):
            raise ValueError(f"NBNNClassifier.from_state: arrays do not fit num_classes={self.num_classes}")
        return self

    def _set_grid_nodes(self, nodes: np.ndarray, node_cls: np.ndarray) -> None:
        self._grid_nodes = (nodes, node_cls)
        self.trees = [cKDTree(nodes[node_cls == c]) if np.any(node_cls == c) else None for c in range(self.num_classes)]

    def _nodes(self, obs: list) -> tuple[np.ndarray, np.ndarray]:
        """(N_total, ·) node features or keys, and (B,) nodes per observation."""
        if self.features == "grid":
            if any(o.regions is None for o in obs):
                raise ValueError("NBNNClassifier: 'grid' features need observations with regions")
            return np.asarray([o.regions for o in obs], np.float64).reshape(-1, 7), np.full(len(obs), 3, np.int64)
        k = 3 if self.features == "3hot" else 1
        idx = np.concatenate([node_indices(o.graph, self.features) for o in obs] + [np.zeros((0, k), np.int64)])
        return _value_keys(idx, self.features), np.array([o.graph.num_nodes for o in obs], np.int64)

    @classmethod
    def fit(
        cls, items: Sequence, labels: np.ndarray, num_classes: int, features: str = "brs", temperature: float = 0.1
    ) -> NBNNClassifier:
        """Build from map observations and their labels."""
        self = cls(features, num_classes, temperature)
        obs = as_observations(items)
        labels = _check_labels(labels, len(obs), num_classes)
        self.prior = np.bincount(labels, minlength=num_classes) / max(len(labels), 1)
        nodes, counts = self._nodes(obs)
        node_cls = np.repeat(labels, counts)
        if features == "grid":
            self._set_grid_nodes(nodes, node_cls)
            return self
        vf = _value_features(features)
        present = np.zeros((num_classes, vf.shape[0]), dtype=bool)
        present[node_cls, nodes] = True
        dv = np.sqrt(((vf[:, None, :] - vf[None, :, :]) ** 2).sum(-1))  # (V, V)
        self.table = np.where(present[None, :, :], dv[:, None, :], np.inf).min(axis=2)  # (V, C)
        return self

    def distances(self, batch: Sequence) -> np.ndarray:
        """(B, C) float64 mean nearest-neighbour distance per class (inf: class not in map).

        Rows of 0-node queries are NaN.
        """
        obs = as_observations(batch)
        nodes, counts = self._nodes(obs)
        if self.features == "grid":
            per_node = np.full((nodes.shape[0], self.num_classes), np.inf)
            for c, tree in enumerate(self.trees):  # one KD-tree query per class, all nodes at once
                if tree is not None and nodes.shape[0]:
                    per_node[:, c] = tree.query(nodes, k=1)[0]
        else:
            per_node = self.table[nodes]
        sums = np.zeros((len(obs), self.num_classes))
        np.add.at(sums, np.repeat(np.arange(len(obs)), counts), per_node)
        with np.errstate(invalid="ignore", divide="ignore"):
            return sums / counts[:, None].astype(np.float64)

    def predict_scores(self, batch: Sequence) -> np.ndarray:
        """(B, C) float32 ``softmax(-distance / temperature + TIE_BREAK * log prior)``.

        With one-hot node features the mean distances tie exactly and often (with S
        features, nearly every class holds every category). The tiny prior term breaks
        those ties towards the class with more map frames, the maximum-a-posteriori
        choice, instead of towards the lowest class index; it never reorders classes
        whose mean distances differ by more than about ``TIE_BREAK * 10 * temperature``.
        0-node queries get the map prior.
        """
        d = self.distances(batch)
        empty = ~np.isfinite(d).any(axis=1)
        with np.errstate(divide="ignore"):
            tie = self.TIE_BREAK * np.log(np.maximum(self.prior, 1e-300))
        z = -np.where(np.isfinite(d), d, np.inf) / self.temperature + tie
        z[empty] = 0.0
        z -= z.max(axis=1, keepdims=True)
        p = np.exp(z)
        p /= p.sum(axis=1, keepdims=True)
        p[empty] = self.prior
        return p.astype(np.float32)
