"""Codec: lossless round trips, corrupt input, bit accounting."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from s3g import arith
from s3g.codec import MAX_NODES, GraphDescriptor, bit_costs, decode, encode
from s3g.errors import CodecError
from s3g.graph import build_scene_graph

VALUES = st.sampled_from([10, 8, 2, 5, 0, 1, 7, 13, 255])


def roundtrip(g) -> bytes:
    data = encode(g)
    assert decode(data) == GraphDescriptor.from_graph(g)
    return data


@pytest.mark.parametrize("merge", [True, False, "absorb"])
def test_real_frame_roundtrip(frame_train_ids, merge) -> None:
    g = build_scene_graph(frame_train_ids, merge=merge)
    data = roundtrip(g)
    assert data[1] & 1  # strict mode: graphs from build_scene_graph always allow it
    d = decode(data)
    np.testing.assert_array_equal(d.category, g.category)
    np.testing.assert_array_equal(d.bearing, g.bearing)
    np.testing.assert_array_equal(d.range, g.range)
    assert (d.width, d.height) == (256, 128)


def test_empty_graph_roundtrip() -> None:
    g = build_scene_graph(np.full((3, 5), 255, dtype=np.uint8))
    d = decode(roundtrip(g))
    assert d.num_nodes == 0 and d.edge_index.shape == (2, 0)


@settings(max_examples=40, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(1, 24), st.integers(1, 24)), elements=VALUES))
def test_roundtrip_of_built_graphs(img) -> None:
    for merge in (True, False):
        roundtrip(build_scene_graph(img, merge=merge))


@st.composite
def descriptors(draw) -> GraphDescriptor:
    """Arbitrary valid descriptors: same-category edges and contradicting edge bits allowed."""
    n = draw(st.integers(0, 14))
    codes = draw(st.lists(st.integers(0, 188), min_size=n, max_size=n))
    pairs = [(i, j) for j in range(n) for i in range(j)]
    edges = sorted(draw(st.sets(st.sampled_from(pairs), max_size=len(pairs)))) if pairs else []
    attrs = draw(st.lists(st.integers(0, 7), min_size=len(edges), max_size=len(edges)))
    return GraphDescriptor(
        width=draw(st.integers(1, 5000)),
        height=draw(st.integers(1, 5000)),
        code=np.asarray(codes, dtype=np.int64),
        edge_index=np.asarray(edges, dtype=np.int64).reshape(-1, 2).T.copy(),
        edge_attr=np.asarray(attrs, dtype=np.int64),
    )


@settings(max_examples=80, deadline=None)
@given(descriptors())
def test_roundtrip_of_arbitrary_descriptors(d) -> None:
    assert decode(encode(d)) == d


def test_large_node_count_uses_escape() -> None:
    n = 200
    rng = np.random.default_rng(0)
    d = GraphDescriptor(640, 480, rng.integers(0, 189, n), np.array([[0, 5, 7], [1, 9, 199]]), np.array([1, 2, 3]))
    assert decode(encode(d)) == d


def test_truncations_and_bit_flips_raise(frame_train_ids) -> None:
    data = encode(build_scene_graph(frame_train_ids))
    for cut in range(len(data)):
        with pytest.raises(CodecError):
            decode(data[:cut])
    with pytest.raises(CodecError):
        decode(data + b"\x00")
    for pos in range(len(data)):
        for bit in range(8):
            bad = bytearray(data)
            bad[pos] ^= 1 << bit
            with pytest.raises(CodecError):
                decode(bytes(bad))


@settings(max_examples=200, deadline=1000)
@given(st.binary(max_size=64))
def test_random_bytes_never_crash(blob) -> None:
    try:
        d = decode(blob)
    except CodecError:
        return
    assert isinstance(d, GraphDescriptor)  # only if the CRC happened to match


@settings(max_examples=100, deadline=None)  # a garbage node count may take ~1 s to refute
@given(st.data())
def test_corrupted_payload_with_fixed_crc_is_caught_or_valid(data) -> None:
    # Even with a recomputed CRC, a damaged payload must decode to a valid
    # descriptor or raise CodecError; never another exception or a hang.
    import struct
    import zlib

    g = build_scene_graph(np.array([[10, 10, 2], [0, 0, 13]], dtype=np.uint8), merge=False)
    raw = bytearray(encode(g)[:-4])
    for _ in range(data.draw(st.integers(1, 4))):
        pos = data.draw(st.integers(5, len(raw) - 1))
        raw[pos] = data.draw(st.integers(0, 255))
    blob = bytes(raw) + struct.pack(">I", zlib.crc32(bytes(raw)))
    try:
        d = decode(blob)
    except CodecError:
        return
    assert ((0 <= d.code) & (d.code <= 188)).all() and d.num_nodes <= MAX_NODES
    assert decode(encode(d)) == d


@pytest.mark.parametrize(
    "desc, match",
    [
        (GraphDescriptor(0, 5, np.zeros(1, np.int64), np.zeros((2, 0), np.int64), np.zeros(0, np.int64)), "size"),
        (GraphDescriptor(5, 5, np.array([189]), np.zeros((2, 0), np.int64), np.zeros(0, np.int64)), "0..188"),
        (GraphDescriptor(5, 5, np.array([1, 2]), np.array([[1], [0]]), np.array([0])), "i < j"),
        (GraphDescriptor(5, 5, np.array([1, 2]), np.array([[0], [1]]), np.array([8])), "3-bit"),
        (GraphDescriptor(5, 5, np.array([1, 2, 3]), np.array([[0, 0], [2, 1]]), np.array([0, 0])), "sorted"),
        (
            GraphDescriptor(5, 5, np.zeros(MAX_NODES + 1, np.int64), np.zeros((2, 0), np.int64), np.zeros(0, np.int64)),
            "limit",
        ),
    ],
)
def test_invalid_descriptor_rejected(desc, match) -> None:
    with pytest.raises(CodecError, match=match):
        encode(desc)


def test_bit_costs_hand_checked(frame_train_ids) -> None:
    img = np.full((64, 80), 10, dtype=np.uint8)
    img[10:] = 0
    g = build_scene_graph(img)  # sky (medium range) above road (short): same grid column
    assert g.code.tolist() == [4, 120]  # rows 0 and 1 (road cy = 36.5), column 1
    c = bit_costs(g, codec_version=1)
    assert (c.fixed_nodes, c.fixed_topology, c.fixed_edges) == (16, 1, 3)
    # "larger" and "above" are implied by range and row; "left of" costs 1 bit (v1's 1:1 prior).
    assert c.entropy_edges == pytest.approx(1.0)
    g = build_scene_graph(frame_train_ids)
    c = bit_costs(g)
    assert c.fixed_nodes == 8 * g.num_nodes and c.fixed_edges == 3 * g.num_edges
    assert c.fixed_topology == g.num_nodes * (g.num_nodes - 1) // 2
    assert c.entropy_total < c.fixed_total
    # The arithmetic coder is within a few bits of the ideal code length.
    assert c.entropy_total <= c.payload_bits <= c.entropy_total + 2 + 8
    assert c.container_bytes == len(encode(g))


def test_arith_coder_matches_ideal_length() -> None:
    rng = np.random.default_rng(1)
    syms = rng.choice(4, size=2000, p=[0.7, 0.2, 0.05, 0.05]).tolist()
    enc = arith.Encoder()
    model, ideal = arith.Model([1, 1, 1, 1], increment=1), 0.0
    for s in syms:
        ideal += model.cost(s)
        enc.code(model, s)
    data = enc.finish()
    assert 8 * len(data) <= ideal + 10
    dec, model = arith.Decoder(data), arith.Model([1, 1, 1, 1], increment=1)
    assert [dec.code(model) for _ in syms] == syms
