import json

import numpy as np
import pytest
import torch

from s3g.errors import ModelError
from s3g.gcn import GCNClassifier, GCNConfig
from s3g.graph import SceneGraph
from s3g.places import PlaceGrid
from s3g.training import TrainConfig, load_model, save_model, split_holdout, train_gcn


def graph_from_codes(codes, edges=(), attr=()):
    codes = np.asarray(codes, np.int64)
    n = codes.size
    ei = np.asarray(edges, np.int64).reshape(-1, 2).T.copy()
    return SceneGraph(
        80,
        64,
        codes // 27,
        np.arange(n, dtype=np.int64) * 10 + 10,
        np.stack([np.arange(n) * 7.0 + 1, np.arange(n) * 3.0 + 2], 1).reshape(-1, 2),
        (codes % 27) // 3,
        codes % 3,
        codes,
        ei,
        np.asarray(attr, np.int64),
    )


def toy_problem(rng, n_per_class=40, classes=4):
    """Class c draws 2-5 nodes mostly from its own 3 codes plus shared noise codes."""
    pools = np.random.default_rng(99).permutation(180)[: 3 * classes].reshape(classes, 3)  # same in every split
    shared = np.arange(180, 189)
    items, labels = [], []
    for _ in range(n_per_class):
        for c in range(classes):
            n = int(rng.integers(2, 6))
            codes = np.where(rng.random(n) < 0.7, rng.choice(pools[c], n), rng.choice(shared, n))
            edges = [(i, i + 1) for i in range(n - 1)]
            items.append(graph_from_codes(codes, edges, rng.integers(0, 8, len(edges))))
            labels.append(c)
    return items, np.array(labels)


@pytest.fixture(autouse=True, scope="module")
def one_torch_thread():
    """Tiny models: a second intra-op thread only adds sync stalls on a loaded machine."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


FAST = TrainConfig(epochs=30, batch_size=32, lr=1e-2, patience=30)


@pytest.fixture(scope="module")
def trained():
    rng = np.random.default_rng(0)
    items, labels = toy_problem(rng)
    val_items, val_labels = toy_problem(np.random.default_rng(1), n_per_class=10)
    cfg = GCNConfig(features="brs", num_classes=4, hidden_channels=16)
    res = train_gcn(items, labels, cfg, FAST, seed=3, val_items=val_items, val_labels=val_labels, progress=False)
    return res, val_items, val_labels


def test_learns_toy_separable_problem(trained):
    res, val_items, val_labels = trained
    acc = float(np.mean(res.classifier.predict_scores(val_items).argmax(1) == val_labels))
    assert acc >= 0.9
    assert res.history[0]["train_loss"] > res.history[-1]["train_loss"]
    assert 1 <= res.best_epoch <= len(res.history)


def test_edge_aware_learns_edge_only_problem():
    """Two classes with identical nodes, told apart only by the edge code."""
    items, labels = [], []
    for _ in range(40):
        for c in range(2):
            a = 4 if c == 0 else 2  # edge code of node 0 relative to node 1
            items.append(graph_from_codes([5, 5], [(0, 1)], [a]))
            labels.append(c)
    labels = np.array(labels)
    cfg = dict(features="brs", num_classes=2, hidden_channels=8)
    kw = dict(val_items=items[:8], val_labels=labels[:8], progress=False, seed=0)
    aware = train_gcn(items, labels, GCNConfig(edges=True, **cfg), FAST, **kw).classifier
    plain = train_gcn(items, labels, GCNConfig(edges=False, **cfg), FAST, **kw).classifier
    assert np.mean(aware.predict_scores(items).argmax(1) == labels) == 1.0
    assert np.mean(plain.predict_scores(items).argmax(1) == labels) == 0.5


def test_same_seed_same_model():
    items, labels = toy_problem(np.random.default_rng(5), n_per_class=6)
    cfg = GCNConfig(features="3hot", num_classes=4, hidden_channels=8)
    tc = TrainConfig(epochs=3, batch_size=8, patience=5, val_gap=1)
    a, b, c = (train_gcn(items, labels, cfg, tc, seed=s, progress=False).classifier for s in (1, 1, 2))
    sa, sb, sc = (m.model.state_dict() for m in (a, b, c))
    assert all(torch.equal(sa[k], sb[k]) for k in sa)
    assert not all(torch.equal(sa[k], sc[k]) for k in sa)


def test_split_holdout_per_class_contiguous_with_gap():
    labels = np.repeat([0, 1, 2, 3], [50, 20, 4, 30])  # a route through four cells
    tr, va = split_holdout(labels, fraction=0.2, gap=2, min_frames=5)
    assert set(tr).isdisjoint(va)
    assert va.tolist() == list(range(20, 30)) + list(range(58, 62)) + list(range(86, 92))  # middles, 20 %
    assert all(abs(t - v) > 2 for t in tr for v in va)
    assert set(labels[tr]) == {0, 1, 2, 3}  # every class still trains; class 2 (4 frames) is not held out
    # a revisited class: its frames in time order, the middle run held out
    labels = np.array([0] * 10 + [1] * 10 + [0] * 10)
    _, va = split_holdout(labels, fraction=0.2, gap=0)
    assert va.tolist() == [8, 9, 14, 15, 20, 21]
    tr, va = split_holdout(np.zeros(3, np.int64))  # too short: everything trains
    assert tr.tolist() == [0, 1, 2] and va.size == 0


def test_save_load_roundtrip(trained, tmp_path):
    res, val_items, _ = trained
    grid = PlaceGrid(0.0, 4.0, 0.0, 1.0, 4, 1)
    save_model(tmp_path / "m", res.classifier, grid, {"merge": "absorb", "seed": 3})
    rng_state = torch.get_rng_state()
    clf, grid2, cfg = load_model(tmp_path / "m")
    assert torch.equal(torch.get_rng_state(), rng_state)  # loading draws nothing from the global RNG
    assert grid2 == grid and cfg["merge"] == "absorb" and cfg["model"]["features"] == "brs"
    np.testing.assert_array_equal(clf.predict_scores(val_items), res.classifier.predict_scores(val_items))
    assert sorted(p.name for p in (tmp_path / "m").iterdir()) == ["config.json", "model.pt"]


def test_corrupt_and_mismatched_model_files(trained, tmp_path):
    res, _, _ = trained
    grid = PlaceGrid(0.0, 4.0, 0.0, 1.0, 4, 1)
    d = save_model(tmp_path / "m", res.classifier, grid)
    w = d / "model.pt"
    good = w.read_bytes()
    w.write_bytes(good[: len(good) // 2])
    with pytest.raises(ModelError, match="checksum"):
        load_model(d)
    cfg = json.loads((d / "config.json").read_text())
    del cfg["weights_sha256"]
    (d / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ModelError, match="unreadable weights"):
        load_model(d)
    w.write_bytes(good)
    cfg["model"]["hidden_channels"] = 32
    (d / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ModelError, match="do not match"):
        load_model(d)
    (d / "config.json").write_text("{not json")
    with pytest.raises(ModelError, match="invalid model config"):
        load_model(d)
    with pytest.raises(ModelError, match="not found"):
        load_model(tmp_path / "nowhere")


def test_tiny_session_trains_without_validation():
    items, labels = toy_problem(np.random.default_rng(0), n_per_class=1)
    res = train_gcn(
        items, labels, GCNConfig(num_classes=4, hidden_channels=4), TrainConfig(epochs=2), seed=0, progress=False
    )
    assert res.best_epoch == 2 and np.isnan(res.history[-1]["val_acc"])


def test_bad_training_input():
    items, labels = toy_problem(np.random.default_rng(0), n_per_class=2)
    with pytest.raises(ValueError, match="labels outside"):
        train_gcn(items, labels + 10, GCNConfig(num_classes=4), FAST, seed=0, progress=False)
    with pytest.raises(ValueError, match="no training items"):
        train_gcn([], np.zeros(0), GCNConfig(num_classes=4), FAST, seed=0, progress=False)


def test_classifier_wraps_model(trained):
    assert isinstance(trained[0].classifier, GCNClassifier) and trained[0].classifier.num_classes == 4
