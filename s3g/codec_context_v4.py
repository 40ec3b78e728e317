"""Context models of the version-4 scene-graph codec (see :mod:`s3g.codec`).

Version 4 keeps the layout of version 2 (:mod:`s3g.codec_context`: node count,
then per node category, bearing and range, then one adjacency bit per pair, then
the edge bits the codes leave open) and changes what the models see:

- node ``v`` of ``N``: category | (categories of nodes ``v-1`` and ``v-2``,
  ``8v // N``): nodes are in raster order of their first pixel, so the position
  in that order says roughly how far down the image a region starts (sky and
  buildings early, road and cars late); bearing | (category, bearing of node
  ``v-1``, ``4v // N``); range | (category, bearing, whether an earlier node has
  this category: the first sky or road region is the large one);
- adjacency: for each node j, its candidates i < j (in strict mode, nodes of
  another category) are visited farthest grid cell first, one bit each, with the
  context of :func:`pair_context` (categories, relative grid position, both
  ranges, whether j has an edge yet or this is its last candidate, triangles
  that would close, edges of i so far, grid row of j). Region adjacency is
  mostly between neighbouring grid cells, and a region whose first pixel is not
  in the top image row nearly always touches the region above that pixel, which
  comes earlier: hence the nearest candidates last and the "last candidate" state;
- an edge bit that the two codes leave open (equal range, row or column): in
  strict mode it is first *deduced* when the bits already coded fix it
  (:class:`_Order`: a chain ``v_i < v_a <= ... <= v_j`` of coded bits of other
  edges, ``v`` the negated area, cy or cx), else coded with :func:`edge_context`
  (bit, categories, the shared range / row / column, the sign of the other
  quantity's difference: row for "larger" and "left of", range for "above", and
  the difference of the two nodes' degrees: larger regions have more neighbours).

The initial counts are fitted tables (:mod:`s3g.codec_priors_v4`, written by
``benchmarks/fit_codec_priors.py``), smoothed towards a coarser context
(:func:`prior_counts`), so a context never seen in fitting still has a sane
distribution. :class:`Recorder` runs the same walk without coding, to collect
(table, context, symbol) events for fitting.
"""

from __future__ import annotations

import numpy as np

from s3g import codec_context as _v2
from s3g import codec_priors_v4 as codec_priors
from s3g.codec_context import smoothed_counts
from s3g.codec_models import MAX_NODES, implied_edge_bits
from s3g.errors import CodecError

__all__ = [
    "TABLES",
    "ContextModels",
    "Recorder",
    "prior_counts",
    "node_contexts",
    "pair_context",
    "edge_context",
    "walk",
    "NotStrict",
]

#: Table name -> (context shape, alphabet size, backoff axes summed for smoothing).
TABLES: dict[str, tuple[tuple[int, ...], int, tuple[int, ...]]] = {
    "count": ((1,), 65, ()),
    "category": ((8, 8, 8), 7, (1,)),
    "bearing": ((7, 10, 4), 9, (1, 2)),
    "range": ((7, 9, 2), 3, (1,)),
    "topology": ((7, 7, 15, 9, 3, 3, 3, 3), 2, (0, 1)),
    "edge": ((3, 7, 7, 3, 3, 5), 2, (1, 2)),
    "implied": ((3, 2), 2, ()),
    "raw": ((1,), 2, ()),
}


def prior_counts(name: str, counts: np.ndarray | None = None) -> np.ndarray:
    """(*context, K) int initial counts of table ``name``: the version-2 smoothing
    (:func:`s3g.codec_context.smoothed_counts`) of this version's fitted tables."""
    shape, k, backoff = TABLES[name]
    if counts is None:
        counts = codec_priors.COUNTS.get(name, np.zeros(int(np.prod(shape)) * k, dtype=np.int64))
    return smoothed_counts(counts, shape, k, backoff)


class _LazyPriors(dict):
    """Table name -> :func:`prior_counts`, computed on first use."""

    def __missing__(self, name: str) -> np.ndarray:
        self[name] = prior_counts(name)
        return self[name]


_PRIORS = _LazyPriors()


class ContextModels(_v2.ContextModels):
    """Fresh adaptive models for one descriptor, created lazily per context (version-4 priors)."""

    def __init__(self) -> None:
        super().__init__(_PRIORS)


class Recorder(_v2.Recorder):
    """A coder stand-in that records (table, context, symbol) of the version-4 tables and codes nothing."""

    def __init__(self) -> None:
        super().__init__(TABLES)


def node_contexts(prev: int | None) -> tuple[int, int]:
    """(category context, bearing context) of a node whose predecessor has code ``prev``."""
    if prev is None:
        return 7, 9
    return prev // 27, prev // 3 % 9


def _cell_distance(ci: int, cj: int) -> int:
    """Chebyshev distance of the grid cells of codes ``ci`` and ``cj``."""
    bi, bj = ci // 3 % 9, cj // 3 % 9
    return max(abs(bi // 3 - bj // 3), abs(bi % 3 - bj % 3))


def pair_context(ci: int, cj: int, state: int, common: int, degree: int) -> tuple[int, ...]:
    """Adjacency context of nodes with codes ``ci``, ``cj`` (i before j in raster order).

    ``state``: 1 if j is adjacent to a candidate visited before i, else 2 if i is
    j's last candidate, else 0; ``common``: how many nodes are known adjacent to
    both i and j (triangles; clipped at 2); ``degree``: edges of i known so far
    (clipped at 2). Context: (category of i, category of j, ``3 * (row_j - row_i + 2)
    + |col_j - col_i|``, ``3 * range_i + range_j``, state, common, degree, row of j).
    """
    bi, bj = ci // 3 % 9, cj // 3 % 9
    rel = 3 * (bj // 3 - bi // 3 + 2) + abs(bi % 3 - bj % 3)
    return ci // 27, cj // 27, rel, 3 * (ci % 3) + cj % 3, state, min(common, 2), min(degree, 2), bj // 3


def edge_context(k: int, ci: int, cj: int, di: int, dj: int) -> tuple[int, ...]:
    """Context of open edge bit ``k`` (0 larger, 1 above, 2 left of) of edge (i, j).

    ``di``, ``dj``: degrees of nodes i and j (the topology is coded before any edge bit).
    """
    shared = (ci % 3, ci // 9 % 3, ci // 3 % 3)[k]
    other = (ci // 9 % 3 - cj // 9 % 3) if k != 1 else (ci % 3 - cj % 3)
    return k, ci // 27, cj // 27, shared, int(np.sign(other)) + 1, min(max(di - dj, -2), 2) + 2


class NotStrict(ValueError):
    """An edge bit contradicts what the other edges imply (the encoder then codes it non-strict)."""


class _Order:
    """What coded edge bits say about one node quantity ``v`` (-area, cy or cx).

    Bit 1 of edge (i, j) means ``v_i < v_j``, bit 0 means ``v_j <= v_i``; both are
    arcs of a graph whose paths are chains of ``<=`` (strict if one arc is).
    """

    def __init__(self) -> None:
        self.arcs: dict[int, list[tuple[int, bool]]] = {}

    def add(self, i: int, j: int, bit: int) -> None:
        src, dst = (i, j) if bit else (j, i)
        self.arcs.setdefault(src, []).append((dst, bool(bit)))

    def _reach(self, src: int, dst: int, need_strict: bool) -> bool:
        seen, stack = set(), [(src, False)]
        while stack:
            node, strict = stack.pop()
            if node == dst and (strict or not need_strict):
                return True
            for nxt, s in self.arcs.get(node, ()):
                key = (nxt, strict or s)
                if key not in seen:
                    seen.add(key)
                    stack.append(key)
        return False

    def deduce(self, i: int, j: int) -> int | None:
        """Bit ``v_i < v_j`` if a chain of coded bits fixes it, else None."""
        if self._reach(j, i, False):
            return 0
        if self._reach(i, j, True):
            return 1
        return None


def walk(coder, models, strict: bool, d, tally: dict | None, topology: bool = True) -> tuple[list, list, list]:
    """Code a descriptor ``d`` through ``coder`` (or decode when ``d`` is None).

    ``models`` is a :class:`ContextModels` (or a :class:`Recorder`, also passed as
    ``coder``); ``tally`` (a ``defaultdict(float)``) collects ideal bits by part:
    count, category, bearing, range, topology, edges. Returns (codes, edges, attrs).

    In strict mode a descriptor has at most ``3N`` edges (region adjacency graphs
    are planar), which bounds the work of :class:`_Order` on a corrupt stream.

    Raises:
        NotStrict: encoding in strict mode a descriptor whose open edge bits
            contradict each other, or with more than ``3N`` edges (the encoder then
            codes it non-strict).
        CodecError: decoding a node count above ``MAX_NODES`` or, in strict mode,
            more than ``3N`` edges.
    ``topology=False`` codes node count and codes only (no adjacency, no edges).
    """

    def c(name: str, ctx: tuple[int, ...], sym: int | None, part: str) -> int:
        model = models.get(name, ctx)
        if tally is not None:
            tally[part] += model.cost(sym)
        return coder.code(model, sym)

    n = None if d is None else d.num_nodes
    k = c("count", (0,), None if n is None else min(n, 64), "count")
    if k == 64:
        extra = 0
        for bit in range(10):
            extra |= c("raw", (0,), None if n is None else ((n - 64) >> bit) & 1, "count") << bit
        k = 64 + extra
        if k > MAX_NODES:
            raise CodecError(f"corrupt descriptor: node count {k} exceeds {MAX_NODES}")
    codes: list[int] = []
    for v in range(k):
        code = None if d is None else int(d.code[v])
        cctx, rctx = node_contexts(codes[-1] if codes else None)
        s = c(
            "category",
            (cctx, codes[-2] // 27 if v > 1 else 7, 8 * v // max(k, 1)),
            None if code is None else code // 27,
            "category",
        )
        b = c("bearing", (s, rctx, 4 * v // max(k, 1)), None if code is None else code // 3 % 9, "bearing")
        r = c("range", (s, b, int(any(x // 27 == s for x in codes))), None if code is None else code % 3, "range")
        codes.append(s * 27 + b * 3 + r)
    have = set() if d is None else set(map(tuple, d.edge_index.T.tolist()))
    edges = []
    nbrs: list[set[int]] = [set() for _ in range(k)]
    for j in range(1 if topology else k, k):
        cands = [i for i in range(j) if not (strict and codes[i] // 27 == codes[j] // 27)]
        cands.sort(key=lambda i: -_cell_distance(codes[i], codes[j]))  # nearest cells last: see ``state``
        for t, i in enumerate(cands):
            state = 1 if nbrs[j] else (2 if t == len(cands) - 1 else 0)
            ctx = pair_context(codes[i], codes[j], state, len(nbrs[i] & nbrs[j]), len(nbrs[i]))
            if c("topology", ctx, int((i, j) in have), "topology"):
                edges.append((i, j))
                nbrs[i].add(j)
                nbrs[j].add(i)
                if strict and len(edges) > 3 * k:  # region adjacency graphs are planar: E <= 3N - 6
                    if d is None:
                        raise CodecError(f"corrupt descriptor: more than {3 * k} edges among {k} regions")
                    raise NotStrict(f"{d.num_edges} edges among {k} nodes: not a region adjacency graph")
    edges.sort()
    attr_of = {} if d is None else dict(zip(map(tuple, d.edge_index.T.tolist()), d.edge_attr.tolist(), strict=True))
    attrs = []
    orders = [_Order(), _Order(), _Order()]
    for i, j in edges:
        implied = implied_edge_bits(codes[i], codes[j])
        a = 0
        for b in range(3):
            bit = None if d is None else (attr_of[(i, j)] >> b) & 1
            if implied[b] is None:
                known = orders[b].deduce(i, j) if strict else None
                if known is None:
                    bit = c("edge", edge_context(b, codes[i], codes[j], len(nbrs[i]), len(nbrs[j])), bit, "edges")
                elif bit is not None and bit != known:
                    raise NotStrict(f"edge ({i}, {j}) bit {b} contradicts the order of the other edges")
                else:
                    bit = known
                orders[b].add(i, j, bit)
            elif strict:
                bit = implied[b]
            else:
                bit = c("implied", (b, implied[b]), bit, "edges")
            a |= bit << b
        attrs.append(a)
    return codes, edges, attrs
