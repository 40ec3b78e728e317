"""Probability models (priors and contexts) of the scene-graph codec.

The priors are hand-set from the structure of street scenes: sky sits in the top
row of the 3×3 grid, road in the bottom row, buildings and trees in the upper two
rows; poles, signs and most "others" are small ("long" range); regions whose grid
cells are far apart are rarely adjacent. The range and adjacency priors were then
sharpened after looking at statistics of synthetic street scenes
(``benchmarks/bench_graph.py``, seeds from ``SeedSequence(1000)``, not the
benchmark's own set) and of the bundled real frame, so bit figures on that frame
are not a clean held-out measurement. Fitting finer tables to the synthetic
corpus made the real frame *worse*, so they stay coarse. Each model adapts as it
codes (``increment``): a graph that breaks the priors costs extra bits, never
correctness. Changing any number here changes the byte format: bump
:data:`s3g.codec.VERSION`.
"""

from __future__ import annotations

import math

from s3g import arith
from s3g.arith import Model
from s3g.errors import CodecError

__all__ = ["MAX_NODES", "Models", "implied_edge_bits", "topo_context", "edge_bit_context", "walk"]

#: Largest node count the codec accepts (a 10-bit escape after 64).
MAX_NODES = 64 + 1023

_SCALE = 8  # prior counts are multiplied by this; one observation adds one prior unit
_CATEGORY = [3, 3, 4, 1, 2, 1, 4]  # sky tree building pole road sign others
_BEARING = [  # per category: grid cells 0..8, row-major (top-left .. bottom-right)
    [3, 8, 3, 2, 2, 2, 1, 1, 1],  # sky
    [2, 2, 2, 4, 4, 4, 1, 1, 1],  # tree
    [3, 3, 3, 4, 4, 4, 1, 1, 1],  # building
    [2, 2, 2, 4, 4, 4, 1, 1, 1],  # pole
    [1, 1, 1, 1, 2, 1, 2, 12, 2],  # road
    [4, 4, 4, 2, 2, 2, 1, 1, 1],  # traffic sign
    [1, 1, 1, 3, 2, 3, 3, 3, 3],  # others
]
_RANGE = [[1, 3, 3], [1, 1, 16], [1, 2, 16], [1, 1, 30], [4, 1, 2], [1, 1, 30], [1, 1, 20]]
#: Typical size order of categories, for the "larger" edge bit.
_SIZE_RANK = [3, 2, 3, 0, 3, 0, 1]


def _count_prior() -> list[int]:
    """Node counts 0..63 and an escape: a broad gamma-like bump around 5..15 nodes."""
    c = [max(1, round(400 * (n + 1) * math.exp(-n / 7))) for n in range(64)]
    return c + [2]


def implied_edge_bits(ci: int, cj: int) -> tuple[int | None, int | None, int | None]:
    """Edge-code bits (larger, above, left of) that BRS codes ``ci``, ``cj`` imply.

    Range is monotone decreasing in area, and grid row / column are monotone in
    cy / cx, so a difference in range, row or column fixes that bit; equal values
    leave it open (None).
    """
    ri, rj = ci % 3, cj % 3
    bi, bj = ci // 3 % 9, cj // 3 % 9

    def order(u: int, v: int) -> int | None:
        return None if u == v else int(u < v)

    return order(ri, rj), order(bi // 3, bj // 3), order(bi % 3, bj % 3)


def topo_context(ci: int, cj: int) -> int:
    """Adjacency-bit context 0..8: Chebyshev distance of grid cells × larger range."""
    bi, bj = ci // 3 % 9, cj // 3 % 9
    dist = max(abs(bi // 3 - bj // 3), abs(bi % 3 - bj % 3))
    return 3 * dist + min(ci % 3, cj % 3)


def edge_bit_context(k: int, ci: int, cj: int, implied: int | None) -> int:
    """Context of edge bit ``k`` (0 larger, 1 above, 2 left of) of edge (i, j)."""
    if implied is not None:  # only coded in non-strict mode
        return 5 + 2 * k + implied
    if k == 0:
        ri, rj = _SIZE_RANK[ci // 27], _SIZE_RANK[cj // 27]
        return 0 if ri > rj else (1 if ri == rj else 2)
    return 2 + k


# P(adjacent) per context (grid-cell distance 0/1/2 × larger range short/medium/long):
# neighbouring cells and large regions touch, small regions two cells apart never do.
_TOPO_P = [0.95, 0.95, 0.55, 0.8, 0.7, 0.15, 0.6, 0.05, 0.03]


def _topo_prior(ctx: int) -> list[int]:
    p = _TOPO_P[ctx]
    return [max(1, round(32 * (1 - p))), max(1, round(32 * p))]


class Models:
    """A fresh set of adaptive models; one per descriptor, identical on both sides."""

    def __init__(self) -> None:
        s = _SCALE
        self.count = Model(_count_prior(), increment=0)
        self.raw = Model([1, 1])
        self.category = Model([s * c for c in _CATEGORY], increment=s)
        self.bearing = [Model([s * c for c in row], increment=s) for row in _BEARING]
        self.range = [Model([s * c for c in row], increment=s) for row in _RANGE]
        self.topology = [Model(_topo_prior(k), increment=4) for k in range(9)]
        edge = [[1, 3], [1, 1], [3, 1], [1, 2], [1, 1]]  # P(bit = 0), P(bit = 1) priors
        edge += [[8, 1], [1, 8]] * 3  # implied bits (non-strict mode): almost always as implied
        self.edge = [Model([4 * a, 4 * b], increment=4) for a, b in edge]


def walk(coder, strict: bool, d, tally: dict | None) -> tuple[list, list, list]:
    """Version 1: code a descriptor ``d`` through ``coder`` (encoding when ``d`` is given, else decoding).

    Returns (codes, edges, attrs); ``tally`` collects ideal bits by part (nodes, topology, edges).
    """
    m = Models()

    def c(model: arith.Model, sym: int | None, part: str) -> int:
        if tally is not None:
            tally[part] += model.cost(sym)
        return coder.code(model, sym)

    n = d.num_nodes if d is not None else None
    esc = len(m.count.counts) - 1
    k = c(m.count, None if n is None else min(n, esc), "topology")
    if k == esc:
        extra = 0
        for bit in range(10):
            extra |= c(m.raw, None if n is None else ((n - esc) >> bit) & 1, "topology") << bit
        k = esc + extra
        if k > MAX_NODES:
            raise CodecError(f"corrupt descriptor: node count {k} exceeds {MAX_NODES}")
    n = k
    codes = []
    for v in range(n):
        code = None if d is None else int(d.code[v])
        s = c(m.category, None if code is None else code // 27, "nodes")
        b = c(m.bearing[s], None if code is None else code // 3 % 9, "nodes")
        r = c(m.range[s], None if code is None else code % 3, "nodes")
        codes.append(s * 27 + b * 3 + r)
    have = set() if d is None else set(map(tuple, d.edge_index.T.tolist()))
    edges = []
    for j in range(1, n):
        for i in range(j):
            if strict and codes[i] // 27 == codes[j] // 27:
                continue
            bit = c(m.topology[topo_context(codes[i], codes[j])], int((i, j) in have), "topology")
            if bit:
                edges.append((i, j))
    edges.sort()
    attr_of = {} if d is None else dict(zip(map(tuple, d.edge_index.T.tolist()), d.edge_attr.tolist(), strict=True))
    attrs = []
    for i, j in edges:
        implied = implied_edge_bits(codes[i], codes[j])
        a = 0
        for k in range(3):
            bit = None if d is None else (attr_of[(i, j)] >> k) & 1
            if strict and implied[k] is not None:
                bit = implied[k]
            else:
                bit = c(m.edge[edge_bit_context(k, codes[i], codes[j], implied[k])], bit, "edges")
            a |= bit << k
        attrs.append(a)
    return codes, edges, attrs
