"""Codec version 4: edge-bit deduction, non-strict fallback, old streams, priors tables, bits by part."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from s3g import codec_context_v4, codec_priors_v4
from s3g.codec import NODES_ONLY, VERSION, GraphDescriptor, bit_costs, decode, encode, part_bits
from s3g.codec_context_v4 import TABLES, Recorder, _Order, walk
from s3g.codec_tables import pack_counts, parse_counts, unpack_counts
from s3g.graph import build_scene_graph

#: encode(build_scene_graph(frame), 2) when version 4 was introduced: old streams must keep decoding.
FRAME_V2 = "b3058002800111645148b160189876a4fd75b8b2df5774b058413f3e"

# Three nodes in grid cell 0, range 2, categories 0, 1, 2: every edge bit is left open by the codes.
SAME_CELL = np.array([2, 29, 56])
TRIANGLE = np.array([[0, 0, 1], [1, 2, 2]])


def _triangle(attrs: list[int]) -> GraphDescriptor:
    return GraphDescriptor(100, 100, SAME_CELL, TRIANGLE, np.array(attrs))


def test_order_deduces_only_what_a_chain_fixes() -> None:
    o = _Order()
    assert o.deduce(0, 1) is None
    o.add(0, 1, 0)  # v_1 <= v_0
    o.add(0, 2, 1)  # v_0 < v_2
    assert o.deduce(1, 2) == 1  # v_1 <= v_0 < v_2
    assert o.deduce(2, 1) == 0
    p = _Order()
    p.add(0, 1, 0)  # v_1 <= v_0
    p.add(0, 2, 0)  # v_2 <= v_0: says nothing about v_1 against v_2
    assert p.deduce(1, 2) is None and p.deduce(2, 1) is None
    q = _Order()
    q.add(0, 1, 0)
    q.add(2, 0, 0)  # v_1 <= v_0 <= v_2: v_1 < v_2 not implied (ties), v_2 < v_1 is refuted
    assert q.deduce(1, 2) is None and q.deduce(2, 1) == 0


def test_deduced_bits_are_not_coded() -> None:
    # (0, 1) = 0 in all three bits (v_1 <= v_0), (0, 2) = 7 (v_0 < v_2): the bits of (1, 2) follow.
    d = _triangle([0, 7, 7])
    rec = Recorder()
    walk(rec, rec, True, d, None)
    assert sum(name == "edge" for name, _, _ in rec.events) == 6  # 9 open bits, 3 deduced
    data = encode(d)
    assert data[1] == (VERSION << 1) | 1 and decode(data) == d


def test_contradicting_bits_fall_back_to_non_strict() -> None:
    d = _triangle([0, 7, 0])  # v_1 <= v_0 < v_2, yet (1, 2) says v_2 <= v_1
    data = encode(d)
    assert data[1] == VERSION << 1  # strict flag off
    assert decode(data) == d
    with pytest.raises(codec_context_v4.NotStrict):
        walk(Recorder(), Recorder(), True, d, None)


def test_version_2_streams_still_decode(frame_train_ids) -> None:
    g = build_scene_graph(frame_train_ids)
    old = bytes.fromhex(FRAME_V2)
    assert decode(old) == GraphDescriptor.from_graph(g) == decode(encode(g))
    assert encode(g, 2) == old and encode(g, 4)[1] >> 1 == 4


def test_nodes_only_uses_version_4_node_models(frame_train_ids) -> None:
    g = build_scene_graph(frame_train_ids)
    bare = GraphDescriptor(g.width, g.height, g.code, np.zeros((2, 0), np.int64), np.zeros(0, np.int64))
    parts, full = part_bits(bare, NODES_ONLY), part_bits(g, 4)
    assert decode(encode(bare, NODES_ONLY)) == bare and encode(bare, NODES_ONLY)[1] >> 1 == NODES_ONLY
    for key in ("count", "category", "bearing", "range"):
        assert parts[key] == pytest.approx(full[key])  # same walk over the nodes
    assert "topology" not in parts and decode(encode(bare, 3)) == bare


def test_part_bits_sum_to_bit_costs(frame_train_ids) -> None:
    g = build_scene_graph(frame_train_ids)
    parts = part_bits(g)
    assert set(parts) == {"count", "category", "bearing", "range", "topology", "edges"}
    c = bit_costs(g)
    assert sum(parts.values()) == pytest.approx(c.entropy_total)
    assert c.entropy_nodes == pytest.approx(parts["category"] + parts["bearing"] + parts["range"])
    assert c.entropy_topology == pytest.approx(parts["count"] + parts["topology"])
    assert set(part_bits(g, 2)) == {"nodes", "topology", "edges"}


def test_priors_tables_match_their_shapes() -> None:
    for name, (shape, k, _) in TABLES.items():
        counts = codec_priors_v4.COUNTS[name]
        assert len(counts) == int(np.prod(shape)) * k, name
        prior = codec_context_v4.prior_counts(name)
        assert prior.shape == (*shape, k) and prior.min() >= 1
        assert np.all(prior.sum(axis=-1) <= 2 * 4096)  # well inside the coder's total limit
    assert parse_counts("a: 1 +3 2 b: +2") == {"a": [1, 0, 0, 0, 2], "b": [0, 0]}


@settings(max_examples=50, deadline=None)
@given(st.lists(st.one_of(st.just(0), st.integers(0, 1 << 40)), max_size=300))
def test_packed_counts_round_trip(values) -> None:
    assert unpack_counts(pack_counts(values)) == values


VALUES = st.sampled_from([10, 8, 2, 5, 0, 1, 7, 13, 255])


@settings(max_examples=40, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(2, 30), st.integers(2, 30)), elements=VALUES))
def test_built_graphs_are_strict_and_round_trip_in_every_version(img) -> None:
    g = build_scene_graph(img, merge=False)
    want = GraphDescriptor.from_graph(g)
    data = encode(g)
    assert data[1] & 1 and decode(data) == want  # consistent geometry: never needs the fallback
    for version in (1, 2):
        assert decode(encode(g, version)) == want


def test_more_edges_than_a_planar_graph_is_coded_non_strict() -> None:
    # 9 nodes in one grid cell, categories 0..6, 0, 1: every pair of different categories is an edge
    # (34 > 3 * 9), with bits consistent with one order (v = node index), so only the edge count rules
    # out strict mode.
    cats = [0, 1, 2, 3, 4, 5, 6, 0, 1]
    code = np.array([27 * c + 2 for c in cats])
    pairs = [(i, j) for i in range(9) for j in range(i + 1, 9) if cats[i] != cats[j]]
    d = GraphDescriptor(50, 50, code, np.array(pairs).T.copy(), np.full(len(pairs), 7))
    assert len(pairs) == 34
    data = encode(d)
    assert data[1] == VERSION << 1 and decode(data) == d
    with pytest.raises(codec_context_v4.NotStrict, match="34 edges among 9 nodes"):
        walk(Recorder(), Recorder(), True, d, None)
    assert encode(_triangle([7, 7, 7]))[1] & 1  # 3 edges among 3 nodes: within the bound
