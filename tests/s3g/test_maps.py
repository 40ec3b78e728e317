"""Shareable maps: exact round trips, bad files, classifiers and the filter on an imported map."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest
from bench_modules import load_benchmark

from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.codec import GraphDescriptor
from s3g.errors import CodecError
from s3g.graph import build_scene_graph
from s3g.graph_dataset import GraphItem
from s3g.maps import MAP_MAGIC, decode_map, encode_map, load_map, route_map, save_map
from s3g.places import PlaceGrid


def _items(n: int = 30, seed: int = 0) -> list[GraphItem]:
    rng = np.random.default_rng(seed)
    values = np.array([10, 8, 2, 5, 0, 1, 7, 13], dtype=np.uint8)
    out = []
    for k in range(n):
        img = rng.choice(values, size=(6, 8)).astype(np.uint8).repeat(4, 0).repeat(4, 1)
        pose = np.array([k * 1.37 + 0.1, np.sin(k) * 5.0, 0.3, 0.01, 0.02, rng.uniform(-3, 3)])
        out.append(GraphItem(1_000_000 + 250_000 * k, pose, build_scene_graph(img), np.zeros((3, 7), np.float32)))
    return out


def test_roundtrip_float64_is_exact(tmp_path) -> None:
    items = _items()
    nbytes = save_map(tmp_path / "m.s3gm", items)
    m = load_map(tmp_path / "m.s3gm")
    assert nbytes == (tmp_path / "m.s3gm").stat().st_size and len(m) == len(items)
    assert m.utimes.tolist() == [it.utime for it in items]
    poses = np.array([it.pose for it in items])
    np.testing.assert_array_equal(m.poses[:, [0, 1, 5]], poses[:, [0, 1, 5]])  # bit-exact
    assert not m.poses[:, 2:5].any()  # z, roll, pitch are not stored
    for g, it in zip(m.graphs, items, strict=True):
        assert g == GraphDescriptor.from_graph(it.graph)


def test_float32_and_every_and_no_edges() -> None:
    items = _items()
    poses = np.array([it.pose for it in items])
    data = encode_map([it.graph for it in items], [it.utime for it in items], poses, pose_precision="float32")
    m = decode_map(data)
    np.testing.assert_array_equal(m.poses[:, [0, 1, 5]], poses[:, [0, 1, 5]].astype(np.float32).astype(np.float64))
    assert (
        decode_map(encode_map(m.graphs, m.utimes, m.poses, pose_precision="float32")).poses.tolist() == m.poses.tolist()
    )
    full = encode_map([it.graph for it in items], [it.utime for it in items], poses)
    bare = decode_map(encode_map([it.graph for it in items], [it.utime for it in items], poses, edges=False))
    assert not bare.edges and all(g.num_edges == 0 for g in bare.graphs)
    assert [g.code.tolist() for g in bare.graphs] == [it.graph.code.tolist() for it in items]
    assert len(encode_map([it.graph for it in items], [it.utime for it in items], poses, edges=False)) < len(full)
    # float32 poses: 12 bytes per frame less than float64.
    assert len(full) - len(data) == 12 * len(items)


def test_bad_files_raise_codec_error(tmp_path) -> None:
    items = _items(5)
    data = encode_map([it.graph for it in items], [it.utime for it in items], np.array([it.pose for it in items]))
    with pytest.raises(CodecError, match="not an s3g map"):
        decode_map(b"XXXX" + data[4:])
    for cut in range(len(data)):
        with pytest.raises(CodecError):
            decode_map(data[:cut])
    for pos in range(len(MAP_MAGIC), len(data)):
        bad = bytearray(data)
        bad[pos] ^= 0x10
        with pytest.raises(CodecError):
            decode_map(bytes(bad))
    (tmp_path / "bad.s3gm").write_bytes(data[:-1])
    with pytest.raises(CodecError, match="bad.s3gm"):
        load_map(tmp_path / "bad.s3gm")
    with pytest.raises(ValueError, match="do not match"):
        encode_map([items[0].graph], [1, 2], np.zeros((1, 6)))


def test_classifiers_and_filter_on_imported_map(tmp_path) -> None:
    items, queries = _items(40, seed=1), _items(15, seed=2)
    save_map(tmp_path / "m.s3gm", items)
    m = load_map(tmp_path / "m.s3gm")
    grid = PlaceGrid(0.0, 60.0, -6.0, 6.0, 4, 1)
    labels = grid.classify(np.array([it.pose[:2] for it in items]))
    np.testing.assert_array_equal(grid.classify(m.poses[:, :2]), labels)
    for make in (lambda obs: KNNClassifier.fit(obs, labels, 4, k=3), lambda obs: NBNNClassifier.fit(obs, labels, 4)):
        np.testing.assert_array_equal(make(list(m)).predict_scores(queries), make(items).predict_scores(queries))
    route = route_map(m, labels, 4)
    steps = np.hypot(*np.diff(np.array([it.pose[:2] for it in items]), axis=0).T)
    assert route.length == pytest.approx(steps.sum())
    np.testing.assert_array_equal(route.place_at(route.along_m), labels)


def test_bench_map_curve_spacing_and_full_map_knn() -> None:
    bench = load_benchmark("bench_map")
    items, queries = _items(40, seed=1), _items(15, seed=2)
    grid = PlaceGrid(0.0, 60.0, -6.0, 6.0, 4, 1)
    rows = bench.curve(items, queries, grid, every=(1, 2))
    assert [(r["every"], r["edges"], r["frames"]) for r in rows] == [
        (1, True, 40),
        (1, False, 40),
        (2, True, 20),
        (2, False, 20),
    ]
    full, half = rows[0], rows[2]
    assert 0.4 < half["bytes"] / full["bytes"] < 0.6  # half the frames, about half the bytes
    assert rows[1]["bytes"] < full["bytes"] and rows[3]["bytes"] < half["bytes"]  # dropping edges saves bytes
    km = bench.route_km(np.array([it.pose for it in items]))
    assert full["bytes_per_km"] == pytest.approx(full["bytes"] / km)
    # A map with every frame scores exactly as kNN / NBNN fitted on the dataset's own graphs.
    labels = grid.classify(np.array([it.pose[:2] for it in items]))
    truth = grid.classify(np.array([it.pose[:2] for it in queries]))
    knn = KNNClassifier.fit(items, labels, 4, k=5).predict_scores(queries).argmax(axis=1)
    nbnn = NBNNClassifier.fit(items, labels, 4).predict_scores(queries).argmax(axis=1)
    assert full["knn_top1"] == pytest.approx(np.mean(knn == truth))
    assert full["nbnn_top1"] == pytest.approx(np.mean(nbnn == truth))
    assert "| 2 | dropped | 20 |" in bench.format_table(rows)


def test_bench_map_gcn_trained_on_the_decoded_map() -> None:
    from s3g.gcn import GCNConfig
    from s3g.training import TrainConfig, train_gcn

    bench = load_benchmark("bench_map")
    items, queries = _items(40, seed=1), _items(15, seed=2)
    grid = PlaceGrid(0.0, 60.0, -6.0, 6.0, 4, 1)
    tc = TrainConfig(epochs=5, patience=5)
    rows = bench.curve(items, queries, grid, every=(1, 4), gcn=tc, seed=3)
    assert all(0.0 <= r["gcn_top1"] <= 1.0 for r in rows)
    assert rows[0]["gcn_top1"] == rows[1]["gcn_top1"] and rows[2]["gcn_top1"] == rows[3]["gcn_top1"]  # nodes-only
    # the full map is lossless: its GCN is the one trained on the dataset's own graphs, with the same seed
    labels = grid.classify(np.array([it.pose[:2] for it in items]))
    truth = grid.classify(np.array([it.pose[:2] for it in queries]))
    clf = train_gcn(
        items, labels, GCNConfig(features="brs", edges=False, num_classes=4), tc, seed=3, progress=False
    ).classifier
    assert rows[0]["gcn_top1"] == pytest.approx(np.mean(clf.predict_scores(queries).argmax(axis=1) == truth))
    assert "GCN (nodes) top-1 |" in bench.format_table(rows) and "GCN" not in bench.format_table(
        bench.curve(items, queries, grid, every=(1,))
    )


def test_no_edges_codes_no_topology_and_old_maps_decode() -> None:
    from s3g.codec import NODES_ONLY, decode, encode
    from s3g.maps import _drop_edges

    items = _items()
    poses = np.array([it.pose for it in items])
    graphs, utimes = [it.graph for it in items], [it.utime for it in items]
    bare = [_drop_edges(g) for g in graphs]
    for d in bare:  # lossless round trip; never larger than the default coding of "no edge" pairs
        blob = encode(d, NODES_ONLY)
        assert decode(blob) == d and blob[1] >> 1 == NODES_ONLY and len(blob) <= len(encode(d))
    with pytest.raises(CodecError, match="no edges"):
        encode(max(graphs, key=lambda g: g.num_edges), NODES_ONLY)
    # An older no-edges map (version-2 descriptors) still decodes to the same frames.
    new = encode_map(graphs, utimes, poses, edges=False)
    body = bytearray(MAP_MAGIC + bytes([1, 2]) + bytes([len(items)]))
    for d in bare:
        blob = encode(d, 2)
        body += bytes([len(blob)]) + blob
    body += new[len(new) - 4 - 32 * len(items) : -4]

    old = decode_map(bytes(body) + struct.pack("<I", zlib.crc32(body)))
    assert [g == d for g, d in zip(old.graphs, decode_map(new).graphs, strict=True)] == [True] * len(items)
    assert len(new) < len(bytes(body))
