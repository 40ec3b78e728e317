import numpy as np
import pytest

from s3g.baselines import KNNClassifier, NBNNClassifier, code_histograms
from s3g.classifier import Observation, PlaceClassifier, predict_rr
from s3g.encodings import brs_onehot, s_onehot, three_hot
from s3g.errors import ModelError
from s3g.graph import SceneGraph


def graph(codes):
    codes = np.asarray(codes, np.int64)
    n = codes.size
    return SceneGraph(
        80,
        64,
        codes // 27,
        np.ones(n, np.int64),
        np.zeros((n, 2)),
        (codes % 27) // 3,
        codes % 3,
        codes,
        np.zeros((2, 0), np.int64),
        np.zeros(0, np.int64),
    )


def random_map(rng, m, c, code_range=20):
    # A small code range makes exact distance ties frequent, which the references must agree on.
    items = [graph(rng.integers(0, code_range, rng.integers(0, 6))) for _ in range(m)]
    return items, rng.integers(0, c, m)


def knn_reference(map_items, labels, q, k, c):
    """Brute force: full stable sort of exact distances (ties -> lower map index)."""
    h = np.array([np.bincount(g.code, minlength=189) for g in map_items], float)
    d = ((h - np.bincount(q.code, minlength=189)) ** 2).sum(1)
    nn = np.argsort(d, kind="stable")[:k]
    votes = np.zeros(c)
    for i in nn:
        votes[labels[i]] += 1.0 / k
    return votes


def nbnn_reference(map_items, labels, q, enc, c):
    """Brute force: loop over every class, query node and map node."""
    out = np.full(c, np.inf)
    if q.num_nodes == 0:
        return None
    for cls in range(c):
        feats = [f for g, lab in zip(map_items, labels, strict=True) if lab == cls for f in enc(g)]
        if not feats:
            continue
        out[cls] = np.mean([min(np.linalg.norm(x - f) for f in feats) for x in enc(q)])
    return out


@pytest.mark.parametrize("k", [1, 3, 7])
def test_knn_matches_brute_force(k):
    rng = np.random.default_rng(k)
    c = 5
    map_items, labels = random_map(rng, 60, c)
    queries = [graph(rng.integers(0, 20, rng.integers(0, 6))) for _ in range(25)]
    knn = KNNClassifier.fit(map_items, labels, c, k=k)
    got = knn.predict_scores(queries)
    ref = np.array([knn_reference(map_items, labels, q, k, c) for q in queries])
    np.testing.assert_allclose(got, ref, atol=1e-6)
    assert got.dtype == np.float32 and isinstance(knn, PlaceClassifier)


def test_knn_hand_case_and_k_clipped():
    map_items = [graph([1]), graph([1, 1]), graph([2]), graph([1, 2])]
    knn = KNNClassifier.fit(map_items, np.array([0, 1, 2, 2]), 3, k=2)
    # query {1}: distances 0, 1, 2, 1 -> neighbours 0 and 1 (index breaks the tie with 3)
    assert knn.neighbours(code_histograms([graph([1])])).tolist() == [[0, 1]]
    np.testing.assert_allclose(knn.predict_scores([graph([1])]), [[0.5, 0.5, 0.0]])
    assert KNNClassifier.fit(map_items, np.array([0, 1, 2, 2]), 3, k=50).k == 4


@pytest.mark.parametrize("features,enc", [("brs", brs_onehot), ("s", s_onehot), ("3hot", three_hot)])
def test_nbnn_matches_brute_force(features, enc):
    rng = np.random.default_rng(11)
    c = 6  # class 5 is never in the map
    map_items, labels = random_map(rng, 40, 5, code_range=189)
    queries = [graph(rng.integers(0, 189, rng.integers(1, 6))) for _ in range(15)]
    nb = NBNNClassifier.fit(map_items, labels, c, features=features)
    got = nb.distances(queries)
    ref = np.array([nbnn_reference(map_items, labels, q, enc, c) for q in queries])
    np.testing.assert_allclose(got, ref, rtol=1e-6)  # reference uses float32 encodings
    s = nb.predict_scores(queries)
    np.testing.assert_allclose(s.sum(1), 1.0, rtol=1e-5)
    assert np.all(s[:, 5] == 0.0)
    # scores rank classes as the negative distances do; exact ties go to the larger prior
    key = np.lexsort((-nb.prior[None, :].repeat(len(ref), 0), ref), axis=1)[:, 0]
    np.testing.assert_array_equal(key, np.argmax(s, 1))


def test_nbnn_grid_mode_matches_brute_force():
    rng = np.random.default_rng(12)
    map_obs = [Observation(graph([1]), rng.random((3, 7)).astype(np.float32)) for _ in range(30)]
    labels = rng.integers(0, 4, 30)
    queries = [Observation(graph([]), rng.random((3, 7)).astype(np.float32)) for _ in range(8)]
    nb = NBNNClassifier.fit(map_obs, labels, 4, features="grid")
    got = nb.distances(queries)
    for q, row in zip(queries, got, strict=True):
        for cls in range(4):
            feats = np.concatenate([o.regions for o, lab in zip(map_obs, labels, strict=True) if lab == cls])
            ref = np.mean([np.linalg.norm(feats - x, axis=1).min() for x in q.regions])
            assert row[cls] == pytest.approx(ref, rel=1e-6)


def test_nbnn_hand_case_and_empty_query():
    map_items = [graph([0, 27]), graph([54])]  # class 0: codes 0, 27; class 1: code 54
    nb = NBNNClassifier.fit(map_items + [graph([54])], np.array([0, 1, 1]), 2, features="brs")
    d = nb.distances([graph([0, 54])])
    np.testing.assert_allclose(d, [[np.sqrt(2) / 2, np.sqrt(2) / 2]])
    # tied distances: class 1 holds 2 of the 3 map frames, so it ranks first
    assert np.argmax(nb.predict_scores([graph([0, 54])])[0]) == 1
    np.testing.assert_allclose(nb.predict_scores([graph([])]), [[1 / 3, 2 / 3]], rtol=1e-6)


def test_rr_of_baselines():
    rng = np.random.default_rng(13)
    map_items, labels = random_map(rng, 30, 4)
    q = [graph([1, 2, 3]), graph([])]
    for clf in (KNNClassifier.fit(map_items, labels, 4, k=5), NBNNClassifier.fit(map_items, labels, 4)):
        rr = predict_rr(clf, q)
        assert rr.shape == (2, 4)
        for row in rr:
            assert sorted(np.rint(1 / row).astype(int).tolist()) == [1, 2, 3, 4]


def test_bad_input():
    with pytest.raises(ValueError, match="labels"):
        KNNClassifier.fit([graph([1])], np.array([7]), 3)
    with pytest.raises(ValueError, match="k must"):
        KNNClassifier.fit([graph([1])], np.array([0]), 3, k=0)
    with pytest.raises(ValueError, match="features"):
        NBNNClassifier("rgb", 3)


@pytest.mark.parametrize("features", ["brs", "grid"])
def test_baselines_save_load_roundtrip(tmp_path, features):
    from s3g.places import PlaceGrid
    from s3g.training import load_model, save_model

    rng = np.random.default_rng(14)
    obs = [
        Observation(graph(rng.integers(0, 189, rng.integers(0, 6))), rng.random((3, 7)).astype(np.float32))
        for _ in range(30)
    ]
    labels = rng.integers(0, 4, 30)
    grid = PlaceGrid(0.0, 1.0, 0.0, 1.0, 2, 2)
    for clf in (KNNClassifier.fit(obs, labels, 4, k=3), NBNNClassifier.fit(obs, labels, 4, features=features)):
        d = save_model(tmp_path / clf.method, clf, grid, {"merge": True})
        back, grid2, cfg = load_model(d)
        assert type(back) is type(clf) and grid2 == grid and cfg["method"] == clf.method
        np.testing.assert_array_equal(back.predict_scores(obs[:7]), clf.predict_scores(obs[:7]))
        (d / "map.npz").write_bytes(b"junk")
        with pytest.raises(ModelError, match="checksum"):
            load_model(d)
