"""Codec version 6: prior sets, the cheapest one kept, version 4 streams unchanged."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from s3g import arith, codec_context_v4, codec_context_v6, codec_priors_v4
from s3g.codec import VERSION, GraphDescriptor, _is_strict, decode, encode, part_bits
from s3g.graph import build_scene_graph

#: encode(build_scene_graph(frame), 4) when version 6 was introduced: version 4 streams must keep decoding.
FRAME_V4 = "b309800280011067abffc1734f6ab959833048d1145fea4886acf7"

VALUES = st.sampled_from([10, 8, 2, 5, 0, 1, 7, 13, 255])


def _set_bits(d: GraphDescriptor, prior_set: int) -> tuple[float, dict]:
    """Ideal bits of ``d`` coded (strict) with prior set ``prior_set``, and the parts."""
    tally = defaultdict(float)
    codec_context_v6.walk(arith.Encoder(), _is_strict(d), d, tally, prior_set)
    return sum(tally.values()), dict(tally)


def test_version_4_streams_still_decode_and_encode_identically(frame_train_ids) -> None:
    g = build_scene_graph(frame_train_ids)
    old = bytes.fromhex(FRAME_V4)
    assert decode(old) == GraphDescriptor.from_graph(g)
    assert encode(g, 4) == old
    assert VERSION == 6 and encode(g)[1] >> 1 == 6


def test_set_0_is_version_4_plus_one_bit(frame_train_ids) -> None:
    d = GraphDescriptor.from_graph(build_scene_graph(frame_train_ids))
    bits, parts = _set_bits(d, 0)
    v4 = part_bits(d, 4)
    assert bits == pytest.approx(sum(v4.values()) + 1.0)  # set 0 has half the index mass: exactly 1 bit
    assert parts["count"] == pytest.approx(v4["count"] + 1.0)
    assert codec_context_v6.prior_counts(0, "range").tolist() == codec_context_v4.prior_counts("range").tolist()
    assert codec_context_v6._COUNTS[0] is codec_priors_v4.COUNTS


def test_encoder_keeps_the_cheapest_set(frame_train_ids) -> None:
    imgs = [frame_train_ids, np.repeat(np.array([[10] * 8, [2] * 8, [0] * 8], np.uint8), 20, axis=0)]
    for img in imgs:
        d = GraphDescriptor.from_graph(build_scene_graph(img))
        costs = [_set_bits(d, s)[0] for s in range(len(codec_context_v6.SETS))]
        assert len(set(costs)) == 3  # the sets are different tables
        assert sum(part_bits(d).values()) == pytest.approx(min(costs))
        assert decode(encode(d)) == d


@pytest.mark.parametrize("prior_set", [0, 1, 2])
def test_every_set_decodes_to_its_descriptor(frame_train_ids, prior_set) -> None:
    d = GraphDescriptor.from_graph(build_scene_graph(frame_train_ids, merge=False))
    enc = arith.Encoder()
    codes, edges, attrs = codec_context_v6.walk(enc, True, d, None, prior_set)
    dec = arith.Decoder(enc.finish())
    assert codec_context_v6.walk(dec, True, None, None) == (codes, edges, attrs)
    assert codes == d.code.tolist() and attrs == d.edge_attr.tolist()


def test_priors_tables_match_their_shapes() -> None:
    for s in range(len(codec_context_v6.SETS)):
        for name, (shape, k, _) in codec_context_v6.TABLES.items():
            prior = codec_context_v6.prior_counts(s, name)
            assert prior.shape == (*shape, k) and prior.min() >= 1, (s, name)
            assert np.all(prior.sum(axis=-1) <= 2 * 4096)


@settings(max_examples=30, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(2, 30), st.integers(2, 30)), elements=VALUES))
def test_built_graphs_round_trip_in_version_6(img) -> None:
    g = build_scene_graph(img, merge=False)
    data = encode(g, 6)
    assert data[1] & 1 and decode(data) == GraphDescriptor.from_graph(g)


def test_street_sets_pay_two_bits_for_their_index() -> None:
    d = GraphDescriptor(64, 32, np.zeros(0, np.int64), np.zeros((2, 0), np.int64), np.zeros(0, np.int64))
    for s, index_bits in ((0, 1.0), (1, 2.0), (2, 2.0)):
        parts = _set_bits(d, s)[1]
        count = codec_context_v6.prior_counts(s, "count")[0]  # 0 nodes: the index, then one count symbol
        assert parts["count"] == pytest.approx(index_bits - np.log2(count[0] / count.sum()))
