"""Compact, lossless byte codec for scene-graph descriptors, with bit accounting.

What is stored is the *descriptor* the place classifier consumes: image size,
the BRS code of every node (in node order), the topology and the 3-bit edge
codes. Areas and centroids are not stored, so :func:`decode` returns a
:class:`GraphDescriptor` rather than a :class:`~s3g.graph.SceneGraph` with
made-up geometry: a SceneGraph whose ``area``/``centroid`` were placeholders would
silently mislead any code that reads them, while a GraphDescriptor has no such
fields and derives ``category``/``bearing``/``range`` from the codes exactly.

Container (all integers unsigned)::

    0xB3 | version<<1 | strict | varint W | varint H | varint L | payload (L bytes) | CRC-32

The CRC-32 covers everything before it and the length L is checked, so corrupt
or truncated bytes raise :class:`~s3g.errors.CodecError` before decoding starts;
the decoder's loops are bounded by the decoded node count (<= ``MAX_NODES``).

Payload: one arithmetic-coded stream (:mod:`s3g.arith`) with adaptive models:
node count, then per node category, bearing and range, then one adjacency bit
per candidate node pair, then the edge bits. Versions (the version byte says
which; all of them decode):

- 6 (written by default): version 4's walk with one of several fitted prior sets
  (:mod:`s3g.codec_context_v6`), its index first in the payload; the encoder
  keeps the set that codes the descriptor in the fewest bits;
- 4: context models with fitted priors,
  :mod:`s3g.codec_context_v4` (what each symbol is conditioned on) and
  :mod:`s3g.codec_priors_v4` (the tables; ``benchmarks/fit_codec_priors.py``
  names the fitting data, ``benchmarks/bench_graph.py`` measures bits per node on
  data outside it); :data:`NODES_ONLY` (5) is its node models alone;
- 2: the first fitted context models, :mod:`s3g.codec_context`; 3 its node models alone;
- 1: hand-set priors, :mod:`s3g.codec_models`.

In *strict* mode, which the encoder picks whenever the graph allows it (always,
for graphs from :func:`~s3g.graph.build_scene_graph`), information the codes
already imply is not coded at all: two regions of one category are never
4-adjacent (they would be one region), and an edge bit is implied whenever the
two nodes differ in grid row (``above``), grid column (``left of``) or range
(``larger``), because bearing and range are monotone in cy, cx and area. Version
4 also deduces an open edge bit that a chain of other edges' bits fixes
(``cy_i < cy_a < cy_j``); a descriptor whose bits contradict such a chain is
coded non-strict. Node order is part of the descriptor and is kept.

Example:
    >>> import numpy as np
    >>> from s3g.graph import build_scene_graph
    >>> img = np.full((60, 80), 10, dtype=np.uint8); img[30:] = 0
    >>> g = build_scene_graph(img)
    >>> decode(encode(g)) == GraphDescriptor.from_graph(g)
    True
"""

from __future__ import annotations

import struct
import zlib
from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from s3g import arith, codec_context, codec_context_v4, codec_context_v6, codec_models
from s3g.codec_models import MAX_NODES, implied_edge_bits
from s3g.errors import CodecError
from s3g.graph import SceneGraph

__all__ = ["GraphDescriptor", "BitCosts", "encode", "decode", "bit_costs", "part_bits", "MAX_NODES", "NODES_ONLY"]

MAGIC = 0xB3
#: Container version written by :func:`encode`; 1 (hand-set) and 2 (first fitted coder) stay decodable.
VERSION = 6
VERSIONS = (1, 2, 4, 6)
#: Container version of a nodes-only descriptor (version 4's node models, no topology or edges coded).
NODES_ONLY = 5
#: The nodes-only version of version 2's node models: still decoded (older maps), no longer written.
NODES_ONLY_V2 = 3
_ALL = (*VERSIONS, NODES_ONLY_V2, NODES_ONLY)


@dataclass(frozen=True, eq=False)
class GraphDescriptor:
    """What the codec stores of a scene graph.

    Shapes:
        - code: (N,) int64, BRS codes 0..188 in node order
        - edge_index: (2, E) int64, columns (i, j), i < j, sorted, unique
        - edge_attr: (E,) int64, 3-bit relative codes 0..7
    """

    width: int
    height: int
    code: np.ndarray
    edge_index: np.ndarray
    edge_attr: np.ndarray

    @classmethod
    def from_graph(cls, graph: SceneGraph | GraphDescriptor) -> GraphDescriptor:
        """The descriptor of a SceneGraph (copies the arrays, as int64)."""
        return cls(
            width=int(graph.width),
            height=int(graph.height),
            code=np.asarray(graph.code, dtype=np.int64).copy(),
            edge_index=np.asarray(graph.edge_index, dtype=np.int64).reshape(2, -1).copy(),
            edge_attr=np.asarray(graph.edge_attr, dtype=np.int64).copy(),
        )

    @property
    def category(self) -> np.ndarray:
        """(N,) int64 categories, ``code // 27``."""
        return self.code // 27

    @property
    def bearing(self) -> np.ndarray:
        """(N,) int64 bearings, ``code // 3 % 9``."""
        return self.code // 3 % 9

    @property
    def range(self) -> np.ndarray:
        """(N,) int64 ranges, ``code % 3``."""
        return self.code % 3

    @property
    def num_nodes(self) -> int:
        return int(self.code.shape[0])

    @property
    def num_edges(self) -> int:
        return int(self.edge_index.shape[1])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GraphDescriptor):
            return NotImplemented
        return (
            (self.width, self.height) == (other.width, other.height)
            and np.array_equal(self.code, other.code)
            and np.array_equal(self.edge_index, other.edge_index)
            and np.array_equal(self.edge_attr, other.edge_attr)
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class BitCosts:
    """Bits per descriptor, by part, two ways.

    ``fixed_*`` is the paper's uncompressed style: 8 bits per node code, an
    N(N-1)/2-bit upper-triangular adjacency bitmap, 3 bits per edge code.
    ``entropy_*`` are the ideal code lengths (-log2 p) under the codec's models,
    part by part; ``payload_bits`` is the actual arithmetic-coded payload (the sum
    rounded up to whole bytes, plus at most 2 bits) and ``container_bytes`` the
    whole :func:`encode` output including size fields and CRC.
    """

    fixed_nodes: int
    fixed_topology: int
    fixed_edges: int
    entropy_nodes: float
    entropy_topology: float
    entropy_edges: float
    payload_bits: int
    container_bytes: int

    @property
    def fixed_total(self) -> int:
        return self.fixed_nodes + self.fixed_topology + self.fixed_edges

    @property
    def entropy_total(self) -> float:
        return self.entropy_nodes + self.entropy_topology + self.entropy_edges

    def as_dict(self) -> dict:
        """JSON-ready dict: fixed and entropy parts with totals, payload and container size."""
        return {
            "fixed": {
                "nodes": self.fixed_nodes,
                "topology": self.fixed_topology,
                "edges": self.fixed_edges,
                "total": self.fixed_total,
            },
            "entropy": {
                "nodes": round(self.entropy_nodes, 2),
                "topology": round(self.entropy_topology, 2),
                "edges": round(self.entropy_edges, 2),
                "total": round(self.entropy_total, 2),
            },
            "payload_bits": self.payload_bits,
            "container_bytes": self.container_bytes,
        }


def _validate(d: GraphDescriptor) -> None:
    n = d.num_nodes
    if d.width < 1 or d.height < 1:
        raise CodecError(f"encode: image size must be positive, got {d.width}x{d.height}")
    if n > MAX_NODES:
        raise CodecError(f"encode: {n} nodes exceed the codec limit of {MAX_NODES}")
    if d.code.ndim != 1 or (n and (d.code.min() < 0 or d.code.max() > 188)):
        raise CodecError("encode: node codes must be a 1-D array of values 0..188")
    i, j = d.edge_index
    if d.edge_attr.shape != (d.num_edges,) or (d.num_edges and (d.edge_attr.min() < 0 or d.edge_attr.max() > 7)):
        raise CodecError("encode: edge_attr must hold one 3-bit code (0..7) per edge")
    if d.num_edges and (np.any(i >= j) or i.min() < 0 or j.max() >= n):
        raise CodecError("encode: edges must be (i, j) with 0 <= i < j < N")
    packed = i * max(n, 1) + j
    if np.any(np.diff(packed) <= 0):
        raise CodecError("encode: edges must be sorted and unique")


def _is_strict(d: GraphDescriptor) -> bool:
    cat = d.category
    for (i, j), attr in zip(d.edge_index.T.tolist(), d.edge_attr.tolist(), strict=True):
        if cat[i] == cat[j]:
            return False
        for k, implied in enumerate(implied_edge_bits(int(d.code[i]), int(d.code[j]))):
            if implied is not None and implied != (attr >> k) & 1:
                return False
    return True


def _varint(x: int) -> bytes:
    out = bytearray()
    while True:
        out.append((x & 0x7F) | (0x80 if x > 0x7F else 0))
        x >>= 7
        if not x:
            return bytes(out)


def _read_varint(data: bytes, pos: int) -> tuple[int, int]:
    x = shift = 0
    for _ in range(5):
        if pos >= len(data):
            raise CodecError("truncated descriptor: header ends inside a size field")
        byte = data[pos]
        pos += 1
        x |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return x, pos
    raise CodecError("corrupt descriptor: size field longer than 5 bytes")


def _check_version(version: int) -> int:
    if version not in _ALL:
        raise CodecError(f"codec_version must be one of {VERSIONS} or NODES_ONLY ({NODES_ONLY}), got {version!r}")
    return int(version)


def _run_walk(version: int, coder, strict: bool, d: GraphDescriptor | None, tally: dict | None, prior_set=0) -> tuple:
    if version == 1:
        return codec_models.walk(coder, strict, d, tally)
    if version in (2, NODES_ONLY_V2):
        ctx = codec_context
        return ctx.walk(coder, ctx.ContextModels(), strict, d, tally, topology=version != NODES_ONLY_V2)
    if version == 6:
        return codec_context_v6.walk(coder, strict, d, tally, prior_set)
    ctx = codec_context_v4
    return ctx.walk(coder, ctx.ContextModels(), strict, d, tally, topology=version != NODES_ONLY)


def _payload(version: int, d: GraphDescriptor, prior_set: int) -> tuple[bool, dict, bytes]:
    """(strict, ideal bits by part, payload) of ``d``; non-strict when its open edge bits contradict each other."""
    strict = _is_strict(d)
    parts = defaultdict(float)
    try:
        enc = arith.Encoder()
        _run_walk(version, enc, strict, d, parts, prior_set)
    except codec_context_v4.NotStrict:  # open edge bits contradict each other: code them all
        strict, parts = False, defaultdict(float)
        enc = arith.Encoder()
        _run_walk(version, enc, strict, d, parts, prior_set)
    return strict, parts, enc.finish()


def _encode(graph: SceneGraph | GraphDescriptor, tally: dict | None, version: int = VERSION) -> bytes:
    version = _check_version(version)
    d = GraphDescriptor.from_graph(graph)
    _validate(d)
    if version in (NODES_ONLY, NODES_ONLY_V2) and d.num_edges:
        raise CodecError(f"codec_version {version} (nodes only) stores no edges; the graph has {d.num_edges}")
    sets = range(len(codec_context_v6.SETS)) if version == 6 else (0,)
    # the cheapest prior set by ideal bits (ties: the lower index)
    strict, parts, payload = min((_payload(version, d, s) for s in sets), key=lambda r: sum(r[1].values()))
    if tally is not None:
        tally.update(parts)
    body = (
        bytes([MAGIC, (version << 1) | int(strict)])
        + _varint(d.width)
        + _varint(d.height)
        + _varint(len(payload))
        + payload
    )
    return body + struct.pack(">I", zlib.crc32(body))


def encode(graph: SceneGraph | GraphDescriptor, codec_version: int = VERSION) -> bytes:
    """Encode the descriptor of ``graph`` to bytes; :func:`decode` inverts it exactly.

    ``codec_version`` 6 (default) is the current context-model coder (version 4's
    models with a choice of prior sets), 4 its single-set predecessor, 2 the first
    one, 1 the hand-set one; :data:`NODES_ONLY` codes node count and codes only
    (version 4's node models), for a graph without edges (0 bits of topology).

    Raises:
        CodecError: an invalid descriptor (codes out of range, unsorted edges,
            more than ``MAX_NODES`` nodes).
    """
    return _encode(graph, None, codec_version)


def decode(data: bytes) -> GraphDescriptor:
    """Decode bytes from :func:`encode`.

    Raises:
        CodecError: not a descriptor, wrong version, truncated, or corrupt (CRC or
            length mismatch, impossible values).
    """
    data = bytes(data)
    if len(data) < 2 + 3 + 4:
        raise CodecError(f"truncated descriptor: {len(data)} bytes")
    if data[0] != MAGIC:
        raise CodecError(f"not a scene-graph descriptor (first byte 0x{data[0]:02x})")
    if data[1] >> 1 not in _ALL or data[1] > 2 * max(_ALL) + 1:
        raise CodecError(f"unsupported descriptor version byte 0x{data[1]:02x}")
    strict = bool(data[1] & 1)
    width, pos = _read_varint(data, 2)
    height, pos = _read_varint(data, pos)
    length, pos = _read_varint(data, pos)
    if pos + length + 4 != len(data):
        raise CodecError(f"truncated or padded descriptor: {len(data)} bytes, header says {pos + length + 4}")
    if zlib.crc32(data[:-4]) != struct.unpack(">I", data[-4:])[0]:
        raise CodecError("corrupt descriptor: CRC-32 mismatch")
    if width < 1 or height < 1:
        raise CodecError(f"corrupt descriptor: image size {width}x{height}")
    codes, edges, attrs = _run_walk(data[1] >> 1, arith.Decoder(data[pos : pos + length]), strict, None, None)
    return GraphDescriptor(
        width=width,
        height=height,
        code=np.asarray(codes, dtype=np.int64),
        edge_index=np.asarray(edges, dtype=np.int64).reshape(-1, 2).T.copy(),
        edge_attr=np.asarray(attrs, dtype=np.int64),
    )


def bit_costs(graph: SceneGraph | GraphDescriptor, codec_version: int = VERSION) -> BitCosts:
    """Fixed-width and entropy-coded bits of ``graph``'s descriptor, by part, under ``codec_version``."""
    tally: dict[str, float] = {}
    data = _encode(graph, tally, codec_version)
    nodes = sum(tally.get(k, 0.0) for k in ("nodes", "category", "bearing", "range"))
    topology = tally.get("topology", 0.0) + tally.get("count", 0.0)
    _, pos = _read_varint(data, 2)
    _, pos = _read_varint(data, pos)
    length, _ = _read_varint(data, pos)
    n, e = int(graph.code.shape[0]), int(np.asarray(graph.edge_index).reshape(2, -1).shape[1])
    return BitCosts(
        fixed_nodes=8 * n,
        fixed_topology=n * (n - 1) // 2,
        fixed_edges=3 * e,
        entropy_nodes=nodes,
        entropy_topology=topology,
        entropy_edges=tally.get("edges", 0.0),
        payload_bits=8 * length,
        container_bytes=len(data),
    )


def part_bits(graph: SceneGraph | GraphDescriptor, codec_version: int = VERSION) -> dict[str, float]:
    """Ideal bits of ``graph``'s descriptor by part under ``codec_version``.

    Versions 4 and 6 (and the nodes-only form) report count, category, bearing, range,
    topology and edges; versions 1 and 2 report nodes, topology (node count
    included) and edges. The values sum to :attr:`BitCosts.entropy_total`.
    """
    tally: dict[str, float] = {}
    _encode(graph, tally, codec_version)
    return dict(tally)
