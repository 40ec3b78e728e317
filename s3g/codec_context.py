"""Context models of the version-2 scene-graph codec (see :mod:`s3g.codec`).

Every symbol is coded with an adaptive model chosen by a *context* that both
sides know from what was coded before:

- node count: one fitted histogram (0..63 and an escape);
- node ``v``: category | category of node ``v-1`` (nodes are in raster order of
  their first pixel, so the previous node is the raster-order predecessor),
  bearing | (category, grid row of node ``v-1``), range | (category, grid row);
- adjacency bit of the pair (i, j), i < j, in raster order: context (category of
  i, category of j, Chebyshev distance of their grid cells, whether both are
  "long" range);
- an edge bit that the two node codes leave open (equal range, row or column,
  see :func:`s3g.codec_models.implied_edge_bits`): context (bit, category of i,
  category of j, the shared range / row / column).

Frozen: version 2 is no longer written (see :mod:`s3g.codec_context_v4`), but its
streams still decode, so nothing here may change. The initial counts are fitted
tables (:mod:`s3g.codec_priors`, written by an earlier ``benchmarks/fit_codec_priors.py``),
smoothed towards a coarser context (:func:`prior_counts`), so a context never seen in fitting still has a sane
distribution. :class:`Recorder` runs the same walk without coding, to collect
(table, context, symbol) events for fitting.
"""

from __future__ import annotations

import numpy as np

from s3g import codec_priors
from s3g.arith import Model
from s3g.codec_models import MAX_NODES, implied_edge_bits
from s3g.errors import CodecError

__all__ = [
    "TABLES",
    "ContextModels",
    "Recorder",
    "prior_counts",
    "smoothed_counts",
    "node_contexts",
    "pair_context",
    "edge_context",
    "walk",
]

#: Table name -> (context shape, alphabet size, backoff axes summed for smoothing).
TABLES: dict[str, tuple[tuple[int, ...], int, tuple[int, ...]]] = {
    "count": ((1,), 65, ()),
    "category": ((8,), 7, (0,)),
    "bearing": ((7, 4), 9, (1,)),
    "range": ((7, 3), 3, (1,)),
    "topology": ((7, 7, 3, 2, 2, 2), 2, (0, 1)),
    "edge": ((3, 7, 7, 3), 2, (1, 2)),
    "implied": ((3, 2), 2, ()),
    "raw": ((1,), 2, ()),
}
_TOTAL = 4096  # initial total of a fitted model
_CAP = 64.0  # a context's fitted counts weigh at most this many observations
_BACKOFF = 8.0  # pseudo-observations of the coarser context's distribution
_FLOOR = 0.03  # share of a uniform distribution mixed in: no symbol costs more than log2(K / _FLOOR)
_INCREMENT = 256  # adaptation per coded symbol, in prior units (_TOTAL / _CAP * 4)


def smoothed_counts(counts, shape: tuple[int, ...], k: int, backoff: tuple[int, ...]) -> np.ndarray:
    """(*shape, K) int initial counts from raw fitted counts (any codec version's tables).

    A context's fitted counts ``n`` (``N`` in all) are scaled down to at most
    ``_CAP`` observations, smoothed with ``_BACKOFF`` pseudo-observations of ``q``,
    the add-one-smoothed distribution of the coarser context (``counts`` summed
    over the ``backoff`` axes), mixed with ``_FLOOR`` of a uniform distribution and
    scaled to a total of about ``_TOTAL`` (each count at least 1).
    """
    c = np.asarray(counts, dtype=np.float64).reshape(*shape, k)
    coarse = c.sum(axis=backoff, keepdims=True) if backoff else c
    q = (coarse + 1.0) / (coarse + 1.0).sum(axis=-1, keepdims=True)
    total = c.sum(axis=-1, keepdims=True)
    c = c * np.minimum(1.0, _CAP / np.maximum(total, 1.0))
    p = (c + _BACKOFF * q) / (c.sum(axis=-1, keepdims=True) + _BACKOFF)
    p = (1.0 - _FLOOR) * p + _FLOOR / k
    return np.maximum(1, np.rint(p * _TOTAL)).astype(np.int64)


def prior_counts(name: str, counts: np.ndarray | None = None) -> np.ndarray:
    """(*context, K) int initial counts of table ``name`` (:func:`smoothed_counts` of the fitted tables)."""
    shape, k, backoff = TABLES[name]
    if counts is None:
        counts = codec_priors.COUNTS.get(name, np.zeros(int(np.prod(shape)) * k, dtype=np.int64))
    return smoothed_counts(counts, shape, k, backoff)


_PRIORS = {name: prior_counts(name) for name in TABLES}


class ContextModels:
    """Fresh adaptive models for one descriptor, created lazily per context.

    ``priors``: table name -> initial counts (*context, K); this version's by default.
    """

    def __init__(self, priors=None) -> None:
        self._models: dict[tuple, Model] = {}
        self._priors = _PRIORS if priors is None else priors

    def get(self, name: str, ctx: tuple[int, ...]) -> Model:
        key = (name, *ctx)
        m = self._models.get(key)
        if m is None:
            inc = 0 if name in ("count", "raw") else _INCREMENT
            m = self._models[key] = Model(self._priors[name][ctx].tolist(), increment=inc)
        return m


class Recorder:
    """A coder stand-in that records (table, context, symbol) and codes nothing.

    ``tables``: the table set whose shapes :meth:`counts` fills; this version's by default.
    """

    def __init__(self, tables=None) -> None:
        self.events: list[tuple[str, tuple[int, ...], int]] = []
        self._tables = TABLES if tables is None else tables

    def get(self, name: str, ctx: tuple[int, ...]) -> tuple:
        return (name, ctx)

    def code(self, model: tuple, sym: int) -> int:
        self.events.append((model[0], model[1], int(sym)))
        return sym

    def counts(self) -> dict[str, np.ndarray]:
        """Raw count tables (*context, K) int64 of the recorded events."""
        out = {name: np.zeros((*shape, k), dtype=np.int64) for name, (shape, k, _) in self._tables.items()}
        for name, ctx, sym in self.events:
            out[name][(*ctx, sym)] += 1
        return out


def node_contexts(prev: int | None) -> tuple[int, int]:
    """(category context, row context) of a node whose predecessor has code ``prev``."""
    if prev is None:
        return 7, 3
    return prev // 27, prev // 9 % 3


def pair_context(ci: int, cj: int, j_has_edge: bool, common: bool) -> tuple[int, ...]:
    """Adjacency context of nodes with codes ``ci``, ``cj`` (i before j in raster order).

    ``j_has_edge``: j is adjacent to a node before i; ``common``: some node before i
    is adjacent to both i and j (a triangle would close).
    """
    bi, bj = ci // 3 % 9, cj // 3 % 9
    dist = max(abs(bi // 3 - bj // 3), abs(bi % 3 - bj % 3))
    return ci // 27, cj // 27, dist, int(ci % 3 == 2 and cj % 3 == 2), int(j_has_edge), int(common)


def edge_context(k: int, ci: int, cj: int) -> tuple[int, int, int, int]:
    """Context of open edge bit ``k`` (0 larger, 1 above, 2 left of) of edge (i, j)."""
    shared = (ci % 3, ci // 9 % 3, ci // 3 % 3)[k]
    return k, ci // 27, cj // 27, shared


def walk(coder, models, strict: bool, d, tally: dict | None, topology: bool = True) -> tuple[list, list, list]:
    """Code a descriptor ``d`` through ``coder`` (or decode when ``d`` is None).

    ``models`` is a :class:`ContextModels` (or a :class:`Recorder`, also passed as
    ``coder``); ``tally`` collects ideal bits by part. Returns (codes, edges, attrs).
    ``topology=False`` codes node count and codes only (no adjacency, no edges).
    """

    def c(name: str, ctx: tuple[int, ...], sym: int | None, part: str) -> int:
        model = models.get(name, ctx)
        if tally is not None:
            tally[part] += model.cost(sym)
        return coder.code(model, sym)

    n = None if d is None else d.num_nodes
    k = c("count", (0,), None if n is None else min(n, 64), "topology")
    if k == 64:
        extra = 0
        for bit in range(10):
            extra |= c("raw", (0,), None if n is None else ((n - 64) >> bit) & 1, "topology") << bit
        k = 64 + extra
        if k > MAX_NODES:
            raise CodecError(f"corrupt descriptor: node count {k} exceeds {MAX_NODES}")
    codes: list[int] = []
    for v in range(k):
        code = None if d is None else int(d.code[v])
        cctx, rctx = node_contexts(codes[-1] if codes else None)
        s = c("category", (cctx,), None if code is None else code // 27, "nodes")
        b = c("bearing", (s, rctx), None if code is None else code // 3 % 9, "nodes")
        r = c("range", (s, b // 3), None if code is None else code % 3, "nodes")
        codes.append(s * 27 + b * 3 + r)
    have = set() if d is None else set(map(tuple, d.edge_index.T.tolist()))
    edges = []
    nbrs: list[set[int]] = [set() for _ in range(k)]
    for j in range(1 if topology else k, k):
        for i in range(j):
            if strict and codes[i] // 27 == codes[j] // 27:
                continue
            ctx = pair_context(codes[i], codes[j], bool(nbrs[j]), not nbrs[i].isdisjoint(nbrs[j]))
            if c("topology", ctx, int((i, j) in have), "topology"):
                edges.append((i, j))
                nbrs[i].add(j)
                nbrs[j].add(i)
    edges.sort()
    attr_of = {} if d is None else dict(zip(map(tuple, d.edge_index.T.tolist()), d.edge_attr.tolist(), strict=True))
    attrs = []
    for i, j in edges:
        implied = implied_edge_bits(codes[i], codes[j])
        a = 0
        for b in range(3):
            bit = None if d is None else (attr_of[(i, j)] >> b) & 1
            if implied[b] is None:
                bit = c("edge", edge_context(b, codes[i], codes[j]), bit, "edges")
            elif strict:
                bit = implied[b]
            else:
                bit = c("implied", (b, implied[b]), bit, "edges")
            a |= bit << b
        attrs.append(a)
    return codes, edges, attrs
