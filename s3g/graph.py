"""Semantic scene graphs (S2G): the data type and the image -> graph builder.

:func:`build_scene_graph` follows the [core] spec literally (issue 2, section 5).
It works on horizontal *runs* (maximal row segments of equal trainId) rather than
on pixels: one vectorised pass over the image finds the runs, and every later step
(4-connected components of equal category, areas, centroids, first pixels and
adjacency) is computed on the runs instead of the pixels, which are far more. This is
what makes it cheaper than a single ``cv2.connectedComponents`` pass
(``benchmarks/bench_graph.py`` measures both).

Example:
    >>> import numpy as np
    >>> img = np.full((4, 6), 10, dtype=np.uint8)   # sky
    >>> img[2:, :] = 0                                # road below
    >>> g = build_scene_graph(img, merge=False)
    >>> g.category.tolist(), g.area.tolist(), g.edge_index.tolist(), g.edge_attr.tolist()
    ([0, 4], [12, 12], [[0], [1]], [2])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from s3g import runs as _runs
from s3g.labels import VOID, check_label_array

__all__ = ["SceneGraph", "REFERENCE_PIXELS", "scaled_threshold", "build_scene_graph"]

#: Pixel count of the paper's 616×808 frames; thresholds are defined at this size.
REFERENCE_PIXELS = 616 * 808  # 497,728

NOISE_AREA = 100  #: step 2: components smaller than t(100) become void
MERGE_AREA = 1000  #: step 3: components smaller than t(1000) are eliminated or absorbed
SHORT_AREA = 150000  #: range 0 "short" when area > t(150000)
LONG_AREA = 50000  #: range 2 "long" when area < t(50000)


def scaled_threshold(x: float, height: int, width: int) -> float:
    """Scale a threshold defined at 616×808 to an H×W image: ``x * H * W / 497728``."""
    return x * height * width / REFERENCE_PIXELS


@dataclass(frozen=True, eq=False)
class SceneGraph:
    """A semantic scene graph built from one label image.

    Nodes are regions (connected components of one category). Node ``i`` has
    category ``category[i]``, bearing ``bearing[i] = 3*row + col`` (3×3 image grid),
    range ``range[i]`` (0 short, 1 medium, 2 long, from area) and BRS code
    ``code[i] = category*27 + bearing*3 + range`` in 0..188.

    Shapes:
        - category: (N,) int64, 0..6
        - area: (N,) int64, pixels
        - centroid: (N, 2) float64, pixels (cx, cy)
        - bearing: (N,) int64, 0..8
        - range: (N,) int64, 0..2
        - code: (N,) int64, 0..188
        - edge_index: (2, E) int64, columns (i, j) with i < j, sorted lexicographically
        - edge_attr: (E,) int64, 3-bit relative code
          ``(area_i > area_j) + 2*(cy_i < cy_j) + 4*(cx_i < cx_j)``

    Attributes:
        width: image width W in pixels.
        height: image height H in pixels.
    """

    width: int
    height: int
    category: np.ndarray
    area: np.ndarray
    centroid: np.ndarray
    bearing: np.ndarray
    range: np.ndarray
    code: np.ndarray
    edge_index: np.ndarray
    edge_attr: np.ndarray

    @property
    def num_nodes(self) -> int:
        """Number of nodes N."""
        return int(self.code.shape[0])

    @property
    def num_edges(self) -> int:
        """Number of undirected edges E."""
        return int(self.edge_index.shape[1])

    def directed_edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Both directions of every edge, with the edge code of each direction.

        Directed edge code convention: the edge ``(s, t)`` (source ``s``, target
        ``t``, either order) has code ``(area_s > area_t) + 2*(cy_s < cy_t) + 4*(cx_s < cx_t)``,
        the formula of :attr:`edge_attr` with ``i = s`` and ``j = t``. The first E
        columns are :attr:`edge_index` itself (``s < t``, codes = :attr:`edge_attr`);
        the next E are the same edges reversed ``(j, i)``, with codes computed from
        the nodes' areas and centroids. A reversed code is ``7 - code`` except where
        the two areas (bit 0) or centroid coordinates (bits 1, 2) tie: ties give 0 in
        both directions.

        Returns:
            ``(edge_index, edge_attr)``: (2, 2E) int64 and (2E,) int64.
        """
        i, j = self.edge_index
        rev = (
            (self.area[j] > self.area[i]).astype(np.int64)
            + 2 * (self.centroid[j, 1] < self.centroid[i, 1])
            + 4 * (self.centroid[j, 0] < self.centroid[i, 0])
        )
        edge_index = np.concatenate([self.edge_index, self.edge_index[::-1]], axis=1).astype(np.int64)
        return edge_index.reshape(2, -1), np.concatenate([self.edge_attr, rev]).astype(np.int64)

    def to_pyg(self):
        """This graph as a ``torch_geometric.data.Data`` (needs the ``[pyg]`` extra).

        ``x`` (N,) int64 node codes, ``category`` (N,) int64, ``pos`` (N, 2) float32
        centroids (pixels), ``edge_index`` (2, 2E) int64 and ``edge_attr`` (2E,) int64
        in both directions, as :meth:`directed_edges` defines them.

        Raises:
            ImportError: torch_geometric is not installed (``pip install s3g-testbed[pyg]``).
        """
        try:
            import torch
            from torch_geometric.data import Data
        except ImportError as exc:
            raise ImportError(
                f"SceneGraph.to_pyg needs torch_geometric: pip install 's3g-testbed[pyg]' ({exc})"
            ) from exc
        edge_index, edge_attr = self.directed_edges()
        return Data(
            x=torch.from_numpy(self.code.copy()),
            category=torch.from_numpy(self.category.copy()),
            pos=torch.from_numpy(self.centroid.astype(np.float32)),
            edge_index=torch.from_numpy(edge_index),
            edge_attr=torch.from_numpy(edge_attr),
            num_nodes=self.num_nodes,
        )


def _check_merge(merge: bool | str) -> str:
    if isinstance(merge, (bool, np.bool_)):
        return "eliminate" if merge else "none"
    if isinstance(merge, str) and merge == "absorb":
        return "absorb"
    raise ValueError(f"build_scene_graph: merge must be True, False or 'absorb', got {merge!r}")


def build_scene_graph(train_ids: np.ndarray, *, merge: bool | str = True) -> SceneGraph:
    """Build the S2G of a Cityscapes trainId label image.

    Steps (thresholds ``t(x) = x*H*W/497728``):

    1. Map trainIds to the 7 categories; find 4-connected components of equal
       category. Void (255) pixels belong to none.
    2. Components with area < t(100) become void (noise).
    3. ``merge=True``: components with area < t(1000) become void too (the paper's
       elimination). ``merge="absorb"``: instead, each such component is merged into
       the 4-adjacent component sharing the longest boundary with it, see
       :func:`s3g.runs.absorb_small`. ``merge=False``: only step 2.
    4. Each remaining component is a node, ordered by the row-major index of its
       first pixel, with category, area, centroid (mean pixel x, y), bearing
       ``3*row + col`` (``col = min(2, floor(3*cx/W))``, ``row = min(2, floor(3*cy/H))``),
       range (0 if area > t(150000), 2 if area < t(50000), else 1) and
       ``code = s*27 + b*3 + r``.
    5. Nodes whose components are 4-adjacent are joined by an edge (i, j), i < j,
       sorted, with code ``(area_i > area_j) + 2*(cy_i < cy_j) + 4*(cx_i < cx_j)``.

    Args:
        train_ids: (H, W) uint8 trainIds (0..18, 255 void), H, W > 0. Not modified.
        merge: True (eliminate small regions), False (noise removal only) or
            ``"absorb"``.

    Returns:
        The :class:`SceneGraph`. An all-void image gives 0 nodes and 0 edges.

    Raises:
        LabelError: not a 2-D uint8 array, empty, or holding non-trainId values.
        ValueError: a bad ``merge`` argument.
    """
    mode = _check_merge(merge)
    check_label_array(train_ids)
    h, w = train_ids.shape
    regions = _runs.label_regions(train_ids)
    keep = regions.category != VOID
    keep &= regions.area >= scaled_threshold(NOISE_AREA, h, w)
    merge_t = scaled_threshold(MERGE_AREA, h, w)
    if mode == "absorb":
        regions = _runs.absorb_small(regions, keep, merge_t)
        keep = np.ones(regions.area.shape[0], dtype=bool)
    elif mode == "eliminate":
        keep &= regions.area >= merge_t
    return _assemble(regions, keep, h, w)


def _assemble(regions: _runs.Regions, keep: np.ndarray, h: int, w: int) -> SceneGraph:
    """Steps 4-5 on the kept regions: order nodes, compute codes and edges."""
    kept = np.flatnonzero(keep)
    kept = kept[np.argsort(regions.first[kept], kind="stable")]
    node_of = np.full(regions.area.shape[0], -1, dtype=np.int64)
    node_of[kept] = np.arange(kept.size)

    category = regions.category[kept].astype(np.int64)
    area = regions.area[kept].astype(np.int64)
    centroid = np.empty((kept.size, 2), dtype=np.float64)
    if kept.size:
        centroid[:, 0] = regions.sum_x[kept] / area
        centroid[:, 1] = regions.sum_y[kept] / area
    col = np.minimum(2, np.floor(3.0 * centroid[:, 0] / w)).astype(np.int64)
    row = np.minimum(2, np.floor(3.0 * centroid[:, 1] / h)).astype(np.int64)
    bearing = 3 * row + col
    rng_ = np.ones(kept.size, dtype=np.int64)
    rng_[area > scaled_threshold(SHORT_AREA, h, w)] = 0
    rng_[area < scaled_threshold(LONG_AREA, h, w)] = 2
    code = category * 27 + bearing * 3 + rng_

    a = node_of[regions.pairs[0]]
    b = node_of[regions.pairs[1]]
    ok = (a >= 0) & (b >= 0) & (a != b)
    i = np.minimum(a[ok], b[ok])
    j = np.maximum(a[ok], b[ok])
    packed = np.unique(i * max(kept.size, 1) + j)
    i, j = packed // max(kept.size, 1), packed % max(kept.size, 1)
    edge_index = np.stack([i, j]).astype(np.int64).reshape(2, -1)
    edge_attr = (
        (area[i] > area[j]).astype(np.int64)
        + 2 * (centroid[i, 1] < centroid[j, 1])
        + 4 * (centroid[i, 0] < centroid[j, 0])
    )
    return SceneGraph(
        width=int(w),
        height=int(h),
        category=category,
        area=area,
        centroid=centroid,
        bearing=bearing,
        range=rng_,
        code=code,
        edge_index=edge_index,
        edge_attr=edge_attr.astype(np.int64),
    )
