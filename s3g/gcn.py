"""The GCN place classifier of the paper, in plain torch.

Architecture (defaults: ``num_layers=2``, ``hidden_channels=64``):

- Input: an embedding lookup of the node's feature indices (``nn.EmbeddingBag``
  with ``mode="sum"``, which equals a bias-free Linear on the dense one-hot or
  3-hot row, at a fraction of the cost), or a Linear on the dense rows for the
  ``"grid"`` (predefined-regions) mode. This lookup *is* the first layer's FC.
- Each of the L layers sums messages over the neighbourhood, applies one FC and
  a ReLU: ``h_i' = ReLU(W (h_i + sum_{j in N(i)} h_j) + b)``. The node itself is
  included (a self-loop): the paper sums neighbours, and without the node's own
  feature a leaf node would forget what it is. Sums are not degree-normalized,
  as in the paper. Because W is linear we project first and aggregate second,
  which is exact and cheaper when it shrinks the width.
- Edge-aware variant (R-GCN style): the message from j to i is ``W_r h_j``
  with ``r`` the 3-bit edge code of the *source relative to the target*, plus a
  separate self weight ``W_0 h_i``. Edges are stored once (i < j) with the code
  of i relative to j (``edge_attr``), which gives the relation of the message
  i -> j; the message j -> i uses the code of j relative to i, computed from
  the areas and centroids with the same formula. The relation of a message
  thus depends on geometry only, never on node numbering, which keeps the
  output invariant to node order (a "reverse-edge" relation ``8 + code``
  would not be). ``num_bases`` shares weights through a basis decomposition
  ``W_r = sum_b a_rb V_b`` (``None`` = full relation-specific weights).
- Readout: mean over nodes, one FC, softmax. A graph with 0 nodes gets the
  class prior (training-label frequencies, a buffer saved with the weights).

Aggregation and readout are sparse CSR products built by :func:`collate`
(``adj @ z`` per layer, ``pool @ h`` for the mean), in plain torch: PyTorch
Geometric is not a dependency here, its ``MessagePassing`` adds Python overhead
per call that matters at batch 1, and this model needs nothing else from it.
On one CPU thread the CSR product is faster than gather + ``index_add_`` at
training batch sizes; ``benchmarks/bench_vpr.py`` times GCN inference and training.

The output is invariant to node order (sums and means only).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn
from torch.nn.utils import skip_init

from s3g.classifier import as_observations
from s3g.encodings import FEATURE_DIMS

__all__ = [
    "GCNConfig",
    "GraphBatch",
    "collate",
    "GCN",
    "GCNClassifier",
    "FEATURE_MODES",
    "NUM_RELATIONS",
    "MAX_HIDDEN_CHANNELS",
    "MAX_LAYERS",
]

FEATURE_MODES = ("brs", "s", "3hot", "grid")
NUM_RELATIONS = 8  # 3-bit edge codes
_GRID_EDGES = np.array([[0, 1], [1, 2]], dtype=np.int64)

#: Upper limits of the model size (a width or depth beyond these is a typo, not a model).
MAX_HIDDEN_CHANNELS = 4096
MAX_LAYERS = 64


@dataclass(frozen=True)
class GCNConfig:
    """Model hyperparameters.

    Attributes:
        features: node-feature mode, one of ``brs``, ``s``, ``3hot``, ``grid``.
        edges: True for the edge-aware (relation-specific) variant.
        num_classes: C, the number of place classes.
        num_layers: L message-passing layers (>= 1).
        hidden_channels: width of every layer.
        num_bases: basis count of the edge-aware weights; None = full weights.
    """

    features: str = "brs"
    edges: bool = False
    num_classes: int = 100
    num_layers: int = 2
    hidden_channels: int = 64
    num_bases: int | None = None

    def __post_init__(self) -> None:
        if self.features not in FEATURE_MODES:
            raise ValueError(f"GCNConfig.features: unknown mode {self.features!r}; expected one of {FEATURE_MODES}")
        if self.edges and self.features == "grid":
            raise ValueError("GCNConfig: the 'grid' (predefined-regions) graph has no edge codes; use edges=False")
        if self.num_classes < 1 or self.num_layers < 1 or self.hidden_channels < 1:
            raise ValueError(f"GCNConfig: num_classes, num_layers, hidden_channels must be >= 1, got {self}")
        for name, top in (("num_layers", MAX_LAYERS), ("hidden_channels", MAX_HIDDEN_CHANNELS)):
            if getattr(self, name) > top:
                raise ValueError(f"GCNConfig.{name}: {getattr(self, name)} exceeds the limit {top}")
        if self.num_bases is not None and not 1 <= self.num_bases <= NUM_RELATIONS:
            raise ValueError(f"GCNConfig.num_bases: expected None or 1..{NUM_RELATIONS}, got {self.num_bases}")

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class GraphBatch:
    """B graphs as one disjoint union, ready for :class:`GCN`.

    Message passing is one sparse CSR product per layer (faster than gather +
    ``index_add_`` on CPU, see the module docstring). ``adj`` is ``(N, N*S)``:
    nodes-only (S = 1) it is ``A + I``; edge-aware (S = 1 + 8) row i holds a 1
    at column ``S*i`` (self) and at ``S*j + 1 + r`` for each neighbour j, r the
    code of j relative to i, so ``adj @ z.view(N*S, H)`` sums ``W_0 h_i + sum W_r h_j``
    when slot s of ``z`` holds ``W_s h``.

    Shapes (N = total nodes, E = total directed edges = 2 x undirected):
        - idx: (N, K) int64 feature indices (``grid`` mode: None)
        - x: (N, 7) float32 dense features (``grid`` mode only, else None)
        - edge_index: (2, E) int64 (source, target), both directions
        - edge_type: (E,) int64 relation 0..7: edge code of source relative to target
        - batch: (N,) int64 graph of each node
        - num_nodes: (B,) int64 nodes per graph
        - adj: sparse CSR (N, N*S) float32, see above
        - pool: sparse CSR (B, N) float32, row b holds 1/n_b on graph b's nodes
    """

    idx: torch.Tensor | None
    x: torch.Tensor | None
    edge_index: torch.Tensor
    edge_type: torch.Tensor
    batch: torch.Tensor
    num_nodes: torch.Tensor
    adj: torch.Tensor
    pool: torch.Tensor
    edges: bool

    @property
    def num_graphs(self) -> int:
        return int(self.num_nodes.shape[0])


def _csr(rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, shape: tuple[int, int]) -> torch.Tensor:
    order = np.lexsort((cols, rows))
    crow = np.zeros(shape[0] + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=shape[0]), out=crow[1:])
    with warnings.catch_warnings():  # "sparse CSR support is in beta": the product we use is stable
        warnings.simplefilter("ignore", UserWarning)
        return torch.sparse_csr_tensor(
            torch.from_numpy(crow),
            torch.from_numpy(cols[order]),
            torch.from_numpy(vals[order].astype(np.float32)),
            size=shape,
        )


def _cat(arrays: list, shape: tuple, dtype) -> np.ndarray:
    return np.concatenate([np.asarray(a, dtype) for a in arrays] + [np.zeros(shape, dtype)])


def collate(batch: Sequence, features: str, edges: bool = False) -> GraphBatch:
    """Collate a batch of observations (see :mod:`s3g.classifier`).

    Args:
        batch: B observations or SceneGraphs.
        features: node-feature mode; indices as :func:`s3g.encodings.node_indices`,
            computed for the whole batch at once.
        edges: build the edge-aware adjacency (``GraphBatch.adj`` with S = 9).
    """
    obs = as_observations(batch)
    b = len(obs)
    if features == "grid":
        missing = [i for i, o in enumerate(obs) if o.regions is None]
        if missing:
            raise ValueError(f"collate: 'grid' features need regions; item {missing[0]} has none")
        x = np.asarray([o.regions for o in obs], dtype=np.float32).reshape(-1, FEATURE_DIMS["grid"])
        counts = np.full(b, 3, dtype=np.int64)
        und = np.tile(_GRID_EDGES, (b, 1)) if b else np.zeros((0, 2), np.int64)
        n_edges = np.full(b, 2, dtype=np.int64)
        fwd = rev = np.zeros(2 * b, dtype=np.int64)
        idx = None
    elif features in FEATURE_MODES:
        graphs = [o.graph for o in obs]
        counts = np.array([g.code.shape[0] for g in graphs], dtype=np.int64)
        n_edges = np.array([g.edge_index.shape[1] for g in graphs], dtype=np.int64)
        und = _cat([g.edge_index.T for g in graphs], (0, 2), np.int64)
        fwd = _cat([g.edge_attr for g in graphs], (0,), np.int64)
        if features == "brs":
            idx = _cat([g.code for g in graphs], (0,), np.int64)[:, None]
        elif features == "s":
            idx = _cat([g.category for g in graphs], (0,), np.int64)[:, None]
        else:
            cols = [_cat([getattr(g, f) for g in graphs], (0,), np.int64) for f in ("category", "bearing", "range")]
            idx = np.stack([cols[0], 7 + cols[1], 16 + cols[2]], axis=1)
        x = None
    else:
        raise ValueError(f"collate: unknown features {features!r}; expected one of {FEATURE_MODES}")
    offsets = np.zeros(b, dtype=np.int64)
    np.cumsum(counts[:-1], out=offsets[1:])
    und = und + np.repeat(offsets, n_edges)[:, None]
    i, j = und[:, 0], und[:, 1]
    if features != "grid":
        if edges:  # code of j relative to i, from the same formula as edge_attr
            area = _cat([g.area for g in graphs], (0,), np.float64)
            cen = _cat([g.centroid for g in graphs], (0, 2), np.float64)
            rev = ((area[j] > area[i]) + 2 * (cen[j, 1] < cen[i, 1]) + 4 * (cen[j, 0] < cen[i, 0])).astype(np.int64)
        else:
            rev = np.zeros_like(fwd)
    n = int(counts.sum())
    src, dst = np.concatenate([i, j]), np.concatenate([j, i])
    rel = np.concatenate([fwd, rev])
    node = np.arange(n, dtype=np.int64)
    slots = 1 + NUM_RELATIONS if edges else 1
    cols = np.concatenate([node * slots, src * slots + (1 + rel if edges else 0)])
    adj = _csr(np.concatenate([node, dst]), cols, np.ones(cols.shape[0]), (n, n * slots))
    gid = np.repeat(np.arange(b, dtype=np.int64), counts)
    pool = _csr(gid, node, 1.0 / counts[gid], (b, n))
    return GraphBatch(
        idx=None if idx is None else torch.from_numpy(idx),
        x=None if x is None else torch.from_numpy(x),
        edge_index=torch.from_numpy(np.stack([src, dst])),
        edge_type=torch.from_numpy(rel),
        batch=torch.from_numpy(gid),
        num_nodes=torch.from_numpy(counts),
        adj=adj,
        pool=pool,
        edges=edges,
    )


class GCN(nn.Module):
    """Scene-graph place classifier; ``forward`` returns (B, C) logits.

    Graphs with 0 nodes get ``log(prior)`` as logits, so their softmax is the
    class prior.
    """

    def __init__(self, config: GCNConfig, generator: torch.Generator | None = None) -> None:
        super().__init__()
        self.config = config
        h, c = config.hidden_channels, config.num_classes
        nb = (config.num_bases or NUM_RELATIONS) if config.edges else 0
        self._nb = nb
        width = h * (1 + nb)  # self (or shared) projection + one per relation or basis
        # skip_init: no draws from the global RNG here; reset_parameters(generator) initializes.
        if config.features == "grid":
            self.embed: nn.Module = skip_init(nn.Linear, FEATURE_DIMS["grid"], width, bias=False)
        else:
            self.embed = skip_init(nn.EmbeddingBag, FEATURE_DIMS[config.features], width, mode="sum")
        self.lins = nn.ModuleList(skip_init(nn.Linear, h, width, bias=False) for _ in range(config.num_layers - 1))
        self.biases = nn.ParameterList(nn.Parameter(torch.zeros(h)) for _ in range(config.num_layers))
        if config.edges and config.num_bases is not None:
            self.coeff = nn.ParameterList(
                nn.Parameter(torch.zeros(NUM_RELATIONS, nb)) for _ in range(config.num_layers)
            )
        self.out = skip_init(nn.Linear, h, c)
        self.register_buffer("prior", torch.full((c,), 1.0 / c))
        self.reset_parameters(generator)

    def reset_parameters(self, generator: torch.Generator | None = None) -> None:
        """Initialize all weights from ``generator`` (the global torch RNG when None).

        Linear-style uniform bounds 1/sqrt(fan_in); biases of the message layers start at 0.
        """
        h = self.config.hidden_channels
        with torch.no_grad():
            # Linear-style U(-1/sqrt(fan_in), +) bounds; an embedding row stands for one
            # active input, so it gets a fixed bound instead of 1/sqrt(189).
            if isinstance(self.embed, nn.EmbeddingBag):
                self.embed.weight.uniform_(-0.5, 0.5, generator=generator)
            else:
                bound = 1.0 / self.embed.weight.shape[1] ** 0.5
                self.embed.weight.uniform_(-bound, bound, generator=generator)
            for lin in self.lins:
                lin.weight.uniform_(-(h**-0.5), h**-0.5, generator=generator)
            for b in self.biases:
                b.zero_()
            if self.config.edges and self.config.num_bases is not None:
                for a in self.coeff:
                    a.uniform_(-1.0, 1.0, generator=generator)
            bound = 1.0 / h**0.5
            self.out.weight.uniform_(-bound, bound, generator=generator)
            self.out.bias.uniform_(-bound, bound, generator=generator)

    def set_prior(self, labels: np.ndarray) -> None:
        """Set the 0-node prior to the label frequencies of (N,) int training labels."""
        counts = np.bincount(np.asarray(labels, dtype=np.int64), minlength=self.config.num_classes)
        self.prior.copy_(torch.from_numpy(counts / max(counts.sum(), 1)).float())

    def _layer(self, z: torch.Tensor, layer: int, gb: GraphBatch) -> torch.Tensor:
        """ReLU(aggregate(z) + b) for z = the layer's FC projections, (N, (1 + nb) * H)."""
        if gb.edges != self.config.edges:
            raise ValueError(f"GraphBatch collated with edges={gb.edges} for a model with edges={self.config.edges}")
        h = self.config.hidden_channels
        if self.config.edges and self.config.num_bases is not None:
            zb = z.view(-1, 1 + self._nb, h)
            rel = torch.einsum("rb,nbh->nrh", self.coeff[layer], zb[:, 1:])  # W_r h = sum_b a_rb V_b h
            z = torch.cat([zb[:, :1], rel], dim=1)
        out = torch.sparse.mm(gb.adj, z.reshape(-1, h))
        return out.add_(self.biases[layer]).relu_()  # in place: this layer is memory-bound

    def forward(self, gb: GraphBatch) -> torch.Tensor:
        """(B, C) float32 logits of a collated batch."""
        z = self.embed(gb.x) if self.config.features == "grid" else self.embed(gb.idx)
        hdn = self._layer(z, 0, gb)
        for layer, lin in enumerate(self.lins, start=1):
            hdn = self._layer(lin(hdn), layer, gb)
        logits = self.out(torch.sparse.mm(gb.pool, hdn))  # mean readout (0-node graphs pool to 0, replaced below)
        empty = gb.num_nodes == 0
        if bool(empty.any()):
            logits = torch.where(empty.unsqueeze(1), torch.log(self.prior.clamp_min(1e-12)), logits)
        return logits


class GCNClassifier:
    """A trained :class:`GCN` behind the :class:`~s3g.classifier.PlaceClassifier` interface."""

    def __init__(self, model: GCN) -> None:
        self.model = model.eval()
        self.num_classes = model.config.num_classes

    @property
    def features(self) -> str:
        return self.model.config.features

    def predict_scores(self, batch: Sequence | GraphBatch) -> np.ndarray:
        """(B, C) float32 class probabilities of a batch (observations or a :class:`GraphBatch`)."""
        gb = batch if isinstance(batch, GraphBatch) else collate(batch, self.features, self.model.config.edges)
        with torch.inference_mode():
            return torch.softmax(self.model(gb), dim=1).numpy().astype(np.float32, copy=False)
