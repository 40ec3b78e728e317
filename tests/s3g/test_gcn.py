import numpy as np
import pytest
import torch

from s3g.classifier import Observation, predict_rr
from s3g.encodings import brs_onehot, s_onehot, three_hot
from s3g.gcn import GCN, GCNClassifier, GCNConfig, collate
from s3g.graph import SceneGraph


def make_graph(rng, n, p_edge=0.5):
    """A hand-built SceneGraph with distinct areas/centroids and consistent codes."""
    cat = rng.integers(0, 7, n)
    bearing = rng.integers(0, 9, n)
    rng_ = rng.integers(0, 3, n)
    area = rng.permutation(np.arange(10, 10 + 7 * n, 7))[:n].astype(np.int64)
    cen = rng.permutation(n * 2 * 3)[: 2 * n].reshape(n, 2).astype(np.float64) + 0.5
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n) if rng.random() < p_edge]
    ei = np.array(pairs, dtype=np.int64).reshape(-1, 2).T.copy()
    return with_edges(
        SceneGraph(
            80, 64, cat, area, cen, bearing, rng_, cat * 27 + bearing * 3 + rng_, ei, np.zeros(ei.shape[1], np.int64)
        ),
        ei,
    )


def with_edges(g, ei):
    i, j = ei
    attr = (
        (g.area[i] > g.area[j]) + 2 * (g.centroid[i, 1] < g.centroid[j, 1]) + 4 * (g.centroid[i, 0] < g.centroid[j, 0])
    )
    return SceneGraph(
        g.width, g.height, g.category, g.area, g.centroid, g.bearing, g.range, g.code, ei, attr.astype(np.int64)
    )


def permute(g, perm):
    """Relabel node k as perm[k], keeping i < j and recomputing the relative codes."""
    inv = np.argsort(perm)
    ng = SceneGraph(
        g.width,
        g.height,
        g.category[inv],
        g.area[inv],
        g.centroid[inv],
        g.bearing[inv],
        g.range[inv],
        g.code[inv],
        g.edge_index,
        g.edge_attr,
    )
    e = perm[g.edge_index]
    e = np.sort(e, axis=0)
    e = e[:, np.lexsort((e[1], e[0]))] if e.size else e
    return with_edges(ng, e)


def model(features="brs", edges=False, seed=0, **kw):
    cfg = GCNConfig(features=features, edges=edges, num_classes=6, hidden_channels=16, **kw)
    return GCN(cfg, generator=torch.Generator().manual_seed(seed)).eval()


def reference_forward(m, g, dense):
    """Independent dense-matrix implementation of the documented formulas."""
    p = {k: v.detach().double().numpy() for k, v in m.state_dict().items()}
    h_ch, n = m.config.hidden_channels, g.num_nodes
    w_in = p["embed.weight"]  # (F, width): dense one-hot rows times this = the lookup
    x = dense @ w_in
    h = None
    src = np.concatenate([g.edge_index[0], g.edge_index[1]])
    dst = np.concatenate([g.edge_index[1], g.edge_index[0]])
    i, j = g.edge_index
    rev = (
        (g.area[j] > g.area[i]) + 2 * (g.centroid[j, 1] < g.centroid[i, 1]) + 4 * (g.centroid[j, 0] < g.centroid[i, 0])
    )
    rel = np.concatenate([g.edge_attr, rev])
    for layer in range(m.config.num_layers):
        if layer > 0:
            x = h @ p[f"lins.{layer - 1}.weight"].T
        if not m.config.edges:
            a = np.eye(n)
            a[dst, src] += 1.0
            out = a @ x
        else:
            z = x.reshape(n, 9, h_ch)
            out = z[:, 0].copy()
            for s, d, r in zip(src, dst, rel, strict=True):
                out[d] += z[s, 1 + r]
        h = np.maximum(out + p[f"biases.{layer}"], 0.0)
    logits = h.mean(axis=0) @ p["out.weight"].T + p["out.bias"]
    e = np.exp(logits - logits.max())
    return e / e.sum()


@pytest.mark.parametrize("features,edges", [("brs", False), ("3hot", False), ("s", True), ("brs", True)])
def test_matches_dense_reference(features, edges):
    rng = np.random.default_rng(1)
    m = model(features, edges)
    enc = {"brs": brs_onehot, "s": s_onehot, "3hot": three_hot}[features]
    for n in (1, 2, 5, 9):
        g = make_graph(rng, n)
        got = GCNClassifier(m).predict_scores([g])[0]
        np.testing.assert_allclose(got, reference_forward(m, g, enc(g)), rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("features,edges", [("brs", False), ("3hot", True), ("s", False)])
def test_node_order_invariance(features, edges):
    rng = np.random.default_rng(2)
    clf = GCNClassifier(model(features, edges))
    for n in (2, 4, 8):
        g = make_graph(rng, n, 0.6)
        gp = permute(g, rng.permutation(n))
        np.testing.assert_allclose(clf.predict_scores([g]), clf.predict_scores([gp]), rtol=1e-5, atol=1e-6)


def test_edge_codes_matter_only_for_edge_aware():
    rng = np.random.default_rng(3)
    g = make_graph(rng, 6, 0.8)
    g2 = SceneGraph(
        g.width,
        g.height,
        g.category,
        g.area,
        g.centroid,
        g.bearing,
        g.range,
        g.code,
        g.edge_index,
        (g.edge_attr + 3) % 8,
    )
    plain, aware = GCNClassifier(model("brs", False)), GCNClassifier(model("brs", True))
    np.testing.assert_array_equal(plain.predict_scores([g]), plain.predict_scores([g2]))
    assert np.abs(aware.predict_scores([g]) - aware.predict_scores([g2])).max() > 1e-4
    basis = GCNClassifier(model("brs", True, num_bases=3))
    assert np.abs(basis.predict_scores([g]) - basis.predict_scores([g2])).max() > 1e-4


def test_batching_equals_one_by_one_and_empty_gets_prior():
    rng = np.random.default_rng(4)
    m = model("3hot", True)
    m.set_prior(np.array([0, 0, 1, 5, 5, 5, 5, 5]))
    clf = GCNClassifier(m)
    empty = SceneGraph(
        80,
        64,
        *[np.zeros(0, np.int64)] * 2,
        np.zeros((0, 2)),
        *[np.zeros(0, np.int64)] * 3,
        np.zeros((2, 0), np.int64),
        np.zeros(0, np.int64),
    )
    graphs = [make_graph(rng, n) for n in (3, 1, 7)] + [empty] + [make_graph(rng, 4)]
    batched = clf.predict_scores(graphs)
    single = np.concatenate([clf.predict_scores([g]) for g in graphs])
    np.testing.assert_allclose(batched, single, rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(batched[3], [0.25, 0.125, 0, 0, 0, 0.625], atol=1e-7)
    np.testing.assert_allclose(batched.sum(axis=1), 1.0, rtol=1e-5)
    assert clf.predict_scores([empty, empty]).shape == (2, 6)
    assert clf.predict_scores([]).shape == (0, 6)


def test_grid_mode_uses_regions():
    rng = np.random.default_rng(5)
    clf = GCNClassifier(model("grid"))
    regs = rng.random((2, 3, 7)).astype(np.float32)
    g = make_graph(rng, 3)
    s = clf.predict_scores([Observation(g, regs[0]), Observation(g, regs[1])])
    assert s.shape == (2, 6) and np.abs(s[0] - s[1]).max() > 1e-5
    with pytest.raises(ValueError, match="regions"):
        clf.predict_scores([g])
    with pytest.raises(ValueError, match="edge codes"):
        GCNConfig(features="grid", edges=True)


def test_rr_vector_properties():
    rng = np.random.default_rng(6)
    clf = GCNClassifier(model("brs"))
    graphs = [make_graph(rng, n) for n in (2, 5, 3)]
    scores, rr = clf.predict_scores(graphs), predict_rr(clf, graphs)
    for s, r in zip(scores, rr, strict=True):
        assert sorted(np.rint(1 / r).astype(int).tolist()) == list(range(1, 7))  # a permutation of ranks
        assert r[np.argmax(s)] == 1.0
        assert np.all(np.diff(r[np.argsort(-s, kind="stable")]) < 0)  # RR falls with score


def test_same_seed_same_weights():
    a, b, c = model(seed=7), model(seed=7), model(seed=8)
    for (k, va), vb in zip(a.state_dict().items(), b.state_dict().values(), strict=True):
        assert torch.equal(va, vb), k
    assert not torch.equal(a.embed.weight, c.embed.weight)


def test_collate_shapes():
    rng = np.random.default_rng(7)
    gs = [make_graph(rng, 3, 1.0), make_graph(rng, 2, 1.0)]
    gb = collate(gs, "3hot")
    assert gb.idx.shape == (5, 3) and gb.edge_index.shape == (2, 2 * (3 + 1))
    assert gb.batch.tolist() == [0, 0, 0, 1, 1] and gb.num_nodes.tolist() == [3, 2]
    assert gb.edge_index[:, 3].tolist() == [3, 4] and gb.edge_type.max() < 8
