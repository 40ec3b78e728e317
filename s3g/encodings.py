"""Node-feature encodings of a :class:`~s3g.graph.SceneGraph`.

Dense one-hot forms are for inspection and for baselines that need vectors;
models should prefer the integer index forms (:func:`node_indices`) and an
embedding lookup, which is far cheaper than a Linear layer on one-hot rows.

Example:
    >>> import numpy as np
    >>> from s3g.encodings import FEATURE_DIMS
    >>> FEATURE_DIMS["brs"], FEATURE_DIMS["s"], FEATURE_DIMS["3hot"]
    (189, 7, 19)
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from s3g.graph import LONG_AREA, SHORT_AREA, SceneGraph
from s3g.intrinsics import CameraIntrinsics
from s3g.labels import NUM_CATEGORIES, to_categories

__all__ = [
    "NUM_CODES",
    "FEATURE_DIMS",
    "node_indices",
    "brs_onehot",
    "s_onehot",
    "three_hot",
    "code_histogram",
    "predefined_regions",
    "ENCODINGS",
    "REFERENCE_CAMERA",
    "rig_aware_graph",
    "encode_graph",
]

NUM_CODES = 189  # 7 categories × 9 bearings × 3 ranges
#: Width of each dense node-feature mode. "grid" is the predefined-regions graph.
FEATURE_DIMS = {"brs": NUM_CODES, "s": NUM_CATEGORIES, "3hot": 7 + 9 + 3, "grid": NUM_CATEGORIES}


def node_indices(graph: SceneGraph, mode: str) -> np.ndarray:
    """Integer feature indices per node, for an embedding-bag style lookup.

    Args:
        graph: the scene graph.
        mode: ``"brs"`` (one index in 0..188), ``"s"`` (one index in 0..6) or
            ``"3hot"`` (three indices into 19 slots: s, 7+bearing, 16+range).

    Returns:
        (N, K) int64 with K = 1 for brs and s, K = 3 for 3hot. The dense
        encoding of mode m is the sum of one-hot rows of these indices.
    """
    if mode == "brs":
        return graph.code.reshape(-1, 1).astype(np.int64)
    if mode == "s":
        return graph.category.reshape(-1, 1).astype(np.int64)
    if mode == "3hot":
        return np.stack([graph.category, 7 + graph.bearing, 16 + graph.range], axis=1).astype(np.int64)
    raise ValueError(f"node_indices: unknown mode {mode!r}; expected 'brs', 's' or '3hot'")


def _dense(idx: np.ndarray, dim: int) -> np.ndarray:
    out = np.zeros((idx.shape[0], dim), dtype=np.float32)
    rows = np.repeat(np.arange(idx.shape[0]), idx.shape[1])
    out[rows, idx.ravel()] = 1.0
    return out


def brs_onehot(graph: SceneGraph) -> np.ndarray:
    """(N, 189) float32 one-hot of the BRS code."""
    return _dense(node_indices(graph, "brs"), NUM_CODES)


def s_onehot(graph: SceneGraph) -> np.ndarray:
    """(N, 7) float32 one-hot of the category (semantics only)."""
    return _dense(node_indices(graph, "s"), NUM_CATEGORIES)


def three_hot(graph: SceneGraph) -> np.ndarray:
    """(N, 19) float32: category (7) | bearing (9) | range (3), one hot each."""
    return _dense(node_indices(graph, "3hot"), 19)


def code_histogram(graph: SceneGraph) -> np.ndarray:
    """(189,) float32 count of each BRS code over the nodes; the kNN descriptor."""
    return np.bincount(graph.code, minlength=NUM_CODES).astype(np.float32)


def predefined_regions(train_ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The paper's older baseline graph: left, centre and right vertical thirds.

    Args:
        train_ids: (H, W) uint8 trainIds.

    Returns:
        ``(x, edge_index)``: x is (3, 7) float32, each row the category histogram
        (pixel fractions over non-void pixels; all zeros for an all-void third);
        edge_index is (2, 2) int64, left–centre and centre–right.
    """
    cats = to_categories(train_ids)
    w = cats.shape[1]
    bounds = [0, w // 3, (2 * w) // 3, w]
    x = np.zeros((3, NUM_CATEGORIES), dtype=np.float32)
    for k in range(3):
        part = cats[:, bounds[k] : bounds[k + 1]]
        counts = np.bincount(part.ravel(), minlength=256)[:NUM_CATEGORIES].astype(np.float32)
        total = counts.sum()
        if total > 0:
            x[k] = counts / total
    return x, np.array([[0, 1], [1, 2]], dtype=np.int64)


#: Node encodings of a graph: the paper's BRS (image thirds, area in pixels) and the rig-aware one.
ENCODINGS = ("brs", "brs-rig")
#: The camera that defines the rig-aware bins: NCLT Cam5 at the paper's 616x808 (f = 199.7 px, level).
REFERENCE_CAMERA = CameraIntrinsics(width=616, height=808, fx=199.7, fy=199.7, cx=307.5, cy=403.5)
# Bin edges as tangents of the angle from the optical axis: the image thirds of the reference camera.
_TAN_AZ = REFERENCE_CAMERA.width / (6.0 * REFERENCE_CAMERA.fx)
_TAN_EL = REFERENCE_CAMERA.height / (6.0 * REFERENCE_CAMERA.fy)
# Range edges in steradians (area / f^2): the BRS pixel thresholds of the reference camera.
_SHORT_SR = SHORT_AREA / (REFERENCE_CAMERA.fx * REFERENCE_CAMERA.fy)
_LONG_SR = LONG_AREA / (REFERENCE_CAMERA.fx * REFERENCE_CAMERA.fy)


def rig_aware_graph(graph: SceneGraph, camera: CameraIntrinsics) -> SceneGraph:
    """The graph with its bearing, range and node code in the rig-aware encoding (``"brs-rig"``).

    BRS bins a node by the image third of its centroid and by its area in pixels, so the
    same object seen through two rigs (other focal length, size or field of view) gets
    two codes. The rig-aware code bins the *direction* of the centroid's ray and the
    region's *solid angle* instead:

    - azimuth ``az = atan2(u, f)`` and elevation ``el = atan2(v, hypot(u, f))`` of the ray
      ``(u, v, f) = ((cx_n - cx) / fx, pitch-rotated (cy - cy_n) / fy, 1)`` (elevation above
      the horizon, the camera's ``pitch`` added); ``col`` 0 when ``tan(az) < -t_az``, 2 when
      ``tan(az) >= t_az``, else 1; ``row`` 0 (up) when ``tan(el) > t_el``, 2 when
      ``tan(el) <= -t_el``, else 1; ``bearing = 3 * row + col``;
    - ``range`` 0 when ``area / (fx * fy) > 150000 / 199.7^2`` sr, 2 when ``< 50000 / 199.7^2``,
      else 1;
    - ``code = category * 27 + bearing * 3 + range``, in the same 189 values as BRS.

    The edges ``t_az = 616 / (6 * 199.7)`` and ``t_el = 808 / (6 * 199.7)`` are the image thirds
    of :data:`REFERENCE_CAMERA`, so on that camera (at any scale) the two encodings agree up
    to half a pixel at the bin edges. Edges and edge codes are unchanged: they are relations
    (larger, above, left of) that a rig does not reorder.

    Args:
        graph: a scene graph built from a frame of ``camera``.
        camera: that frame's intrinsics; its size must be the graph's.

    Returns:
        A new :class:`SceneGraph` (``graph`` is not modified).

    Raises:
        ValueError: the camera's size is not the graph's.
    """
    if (camera.width, camera.height) != (graph.width, graph.height):
        raise ValueError(
            f"rig_aware_graph: camera is {camera.width}x{camera.height} but the graph's image is "
            f"{graph.width}x{graph.height}"
        )
    u = (graph.centroid[:, 0] - camera.cx) / camera.fx
    v = (camera.cy - graph.centroid[:, 1]) / camera.fy
    cp, sp = math.cos(camera.pitch), math.sin(camera.pitch)
    fwd, up = cp - v * sp, v * cp + sp  # the ray (u, v, 1) pitched up by `pitch`
    tan_az = u / np.maximum(fwd, 1e-12)
    tan_el = up / np.hypot(u, fwd)
    col = np.where(tan_az < -_TAN_AZ, 0, np.where(tan_az >= _TAN_AZ, 2, 1)).astype(np.int64)
    row = np.where(tan_el > _TAN_EL, 0, np.where(tan_el <= -_TAN_EL, 2, 1)).astype(np.int64)
    bearing = 3 * row + col
    solid = graph.area / (camera.fx * camera.fy)
    rng_ = np.ones(graph.num_nodes, dtype=np.int64)
    rng_[solid > _SHORT_SR] = 0
    rng_[solid < _LONG_SR] = 2
    code = graph.category * 27 + bearing * 3 + rng_
    return dataclasses.replace(graph, bearing=bearing, range=rng_, code=code.astype(np.int64))


def encode_graph(graph: SceneGraph, encoding: str, camera: CameraIntrinsics | None = None) -> SceneGraph:
    """``graph`` in the node encoding ``encoding`` (one of :data:`ENCODINGS`).

    ``"brs"`` returns the graph itself; ``"brs-rig"`` needs the frame's ``camera``
    (:func:`rig_aware_graph`). Every consumer of node codes (feature mode ``"brs"`` of the
    GCN, kNN and NBNN) then reads the chosen encoding.

    Raises:
        ValueError: an unknown encoding, or ``"brs-rig"`` without a camera.
    """
    if encoding == "brs":
        return graph
    if encoding == "brs-rig":
        if camera is None:
            raise ValueError("encode_graph: encoding 'brs-rig' needs the camera intrinsics")
        return rig_aware_graph(graph, camera)
    raise ValueError(f"encode_graph: unknown encoding {encoding!r}; expected one of {ENCODINGS}")
