"""build_scene_graph: hand-computed graphs, an independent reference, properties."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from s3g.errors import LabelError
from s3g.graph import build_scene_graph, scaled_threshold
from s3g.labels import TRAIN_ID_TO_CATEGORY, to_categories

SKY, TREE_ID, BUILDING, POLE, ROAD, SIGN, CAR = 10, 8, 2, 5, 0, 7, 13


def reference_graph(train_ids: np.ndarray, merge: bool) -> dict:
    """Independent, slow implementation: per-category cv2 labelling + shifted arrays."""
    h, w = train_ids.shape
    cats = to_categories(train_ids)
    comp = np.full((h, w), -1, dtype=np.int64)
    n = 0
    for c in range(7):
        k, lab = cv2.connectedComponents((cats == c).astype(np.uint8), connectivity=4, ltype=cv2.CV_32S)
        comp[lab > 0] = lab[lab > 0] - 1 + n
        n += k - 1
    limit = scaled_threshold(1000 if merge else 100, h, w)
    nodes = []
    for r in range(n):
        ys, xs = np.nonzero(comp == r)
        if ys.size >= limit and ys.size >= scaled_threshold(100, h, w):
            nodes.append((int(np.flatnonzero((comp == r).ravel())[0]), r, ys.size, xs.mean(), ys.mean()))
    nodes.sort()
    index = {r: i for i, (_, r, *_rest) in enumerate(nodes)}
    pairs = set()
    for a, b in ((comp[:, :-1], comp[:, 1:]), (comp[:-1, :], comp[1:, :])):
        for p, q in zip(a.ravel().tolist(), b.ravel().tolist(), strict=True):
            if p != q and p in index and q in index:
                pairs.add((min(index[p], index[q]), max(index[p], index[q])))
    codes = []
    for _, r, area, cx, cy in nodes:
        s = int(cats[comp == r][0])
        b = 3 * min(2, int(3 * cy / h)) + min(2, int(3 * cx / w))
        rr = 0 if area > scaled_threshold(150000, h, w) else (2 if area < scaled_threshold(50000, h, w) else 1)
        codes.append(s * 27 + b * 3 + rr)
    edges = sorted(pairs)
    attrs = [
        int(nodes[i][2] > nodes[j][2]) + 2 * int(nodes[i][4] < nodes[j][4]) + 4 * int(nodes[i][3] < nodes[j][3])
        for i, j in edges
    ]
    return {
        "code": codes,
        "area": [x[2] for x in nodes],
        "centroid": [(x[3], x[4]) for x in nodes],
        "edges": edges,
        "attr": attrs,
    }


def assert_matches_reference(g, ref) -> None:
    assert g.code.tolist() == ref["code"]
    assert g.area.tolist() == ref["area"]
    np.testing.assert_allclose(g.centroid, np.array(ref["centroid"]).reshape(-1, 2), rtol=0, atol=1e-9)
    assert list(map(tuple, g.edge_index.T.tolist())) == ref["edges"]
    assert g.edge_attr.tolist() == ref["attr"]


def scene_64x80() -> np.ndarray:
    """Sky / building | tree / road, a 6-px sign inside the building, a 1-px pole in the tree."""
    img = np.zeros((64, 80), dtype=np.uint8)
    img[:20] = SKY
    img[20:40, :40] = BUILDING
    img[20:40, 40:] = TREE_ID
    img[40:] = ROAD
    img[25:27, 10:13] = SIGN
    img[30, 60] = POLE
    return img


# At 64×80: t(100) = 1.03, t(1000) = 10.29, t(50000) = 514.3, t(150000) = 1543.0.
def test_hand_made_merge() -> None:
    g = build_scene_graph(scene_64x80(), merge=True)
    assert g.category.tolist() == [0, 2, 1, 4]  # sky, building, tree, road by first pixel
    assert g.area.tolist() == [1600, 794, 799, 1920]  # sign eliminated, pole was noise
    np.testing.assert_allclose(g.centroid[1], [(800 * 19.5 - 6 * 11) / 794, (800 * 29.5 - 153) / 794])
    np.testing.assert_allclose(g.centroid[2], [(800 * 59.5 - 60) / 799, (800 * 29.5 - 30) / 799])
    assert g.bearing.tolist() == [1, 3, 5, 7]
    assert g.range.tolist() == [0, 1, 1, 0]
    assert g.code.tolist() == [3, 64, 43, 129]
    assert g.edge_index.T.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]
    assert g.edge_attr.tolist() == [3, 7, 4, 6, 2]


def test_hand_made_no_merge() -> None:
    g = build_scene_graph(scene_64x80(), merge=False)
    assert g.category.tolist() == [0, 2, 1, 5, 4]  # the sign (first pixel 25*80+10) after the tree
    assert g.area.tolist() == [1600, 794, 799, 6, 1920]
    assert g.code.tolist() == [3, 64, 43, 146, 129]
    assert g.edge_index.T.tolist() == [[0, 1], [0, 2], [1, 2], [1, 3], [1, 4], [2, 4]]
    assert g.edge_attr.tolist() == [3, 7, 4, 1, 6, 2]


def test_hand_made_absorb() -> None:
    g = build_scene_graph(scene_64x80(), merge="absorb")
    assert g.area.tolist() == [1600, 800, 799, 1920]  # the sign went into the building
    np.testing.assert_allclose(g.centroid[1], [19.5, 29.5])
    assert g.code.tolist() == [3, 64, 43, 129]
    assert g.edge_attr.tolist() == [3, 7, 5, 6, 2]  # building now larger than tree


def test_absorb_tie_break_and_fusion() -> None:
    # 128×160: t(100) = 4.11, t(1000) = 41.1. A 2×16 "others" strip at the bottom
    # touches left and right 16 px each and the sky above by 2 px.
    img = np.full((128, 160), SKY, dtype=np.uint8)
    img[112:, :60] = TREE_ID
    img[112:, 62:] = BUILDING
    img[112:, 60:62] = CAR
    g = build_scene_graph(img, merge="absorb")  # tie 16/16: the larger neighbour (building) wins
    assert g.category.tolist() == [0, 1, 2]
    assert g.area.tolist() == [112 * 160, 960, 1568 + 32]
    img[112:, :60] = BUILDING  # now both sides are building: they fuse through the strip
    g = build_scene_graph(img, merge="absorb")
    assert g.category.tolist() == [0, 2] and g.area.tolist() == [112 * 160, 16 * 160]
    assert g.edge_index.T.tolist() == [[0, 1]]
    assert build_scene_graph(img, merge=True).area.tolist() == [112 * 160, 960, 1568]
    assert build_scene_graph(img, merge=False).num_nodes == 4


def test_four_connectivity_and_grouping() -> None:
    g = build_scene_graph(np.array([[SKY, ROAD], [ROAD, SKY]], dtype=np.uint8), merge=False)
    assert g.num_nodes == 4  # diagonal contact does not connect
    assert g.edge_index.T.tolist() == [[0, 1], [0, 2], [1, 3], [2, 3]]
    g = build_scene_graph(np.array([[0, 1, 1], [0, 0, 255]], dtype=np.uint8), merge=False)
    assert g.category.tolist() == [4] and g.area.tolist() == [5]  # road + sidewalk = one road
    g = build_scene_graph(np.array([[SKY, 255, ROAD]], dtype=np.uint8), merge=False)
    assert g.num_edges == 0  # void in between: not adjacent


def test_all_void_and_no_mutation() -> None:
    g = build_scene_graph(np.full((10, 12), 255, dtype=np.uint8))
    assert g.num_nodes == 0 and g.edge_index.shape == (2, 0) and g.edge_attr.shape == (0,)
    assert g.centroid.shape == (0, 2)
    img = scene_64x80()
    before = img.copy()
    build_scene_graph(img, merge="absorb")
    np.testing.assert_array_equal(img, before)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((2, 3, 3), dtype=np.uint8), "2-D"),
        (np.zeros((4,), dtype=np.uint8), "2-D"),
        (np.zeros((4, 4), dtype=np.int32), "uint8"),
        (np.zeros((4, 4), dtype=np.float32), "uint8"),
        (np.zeros((0, 5), dtype=np.uint8), "empty"),
        (np.array([[0, 19], [200, 255]], dtype=np.uint8), "19, 200"),
        ([[0, 1]], "numpy array"),
    ],
)
def test_bad_input(bad, match) -> None:
    with pytest.raises(LabelError, match=match):
        build_scene_graph(bad)


def test_non_contiguous_input(frame_train_ids) -> None:
    view = frame_train_ids.T  # a strided view
    g1, g2 = build_scene_graph(view), build_scene_graph(view.copy())
    np.testing.assert_array_equal(g1.code, g2.code)
    np.testing.assert_array_equal(g1.edge_index, g2.edge_index)
    assert build_scene_graph(view, merge=np.True_).num_nodes == g1.num_nodes


def test_bad_merge_argument() -> None:
    with pytest.raises(ValueError, match="merge"):
        build_scene_graph(np.zeros((2, 2), dtype=np.uint8), merge="yes")


def test_real_frame_matches_reference(frame_train_ids) -> None:
    for merge in (True, False):
        g = build_scene_graph(frame_train_ids, merge=merge)
        assert_matches_reference(g, reference_graph(frame_train_ids, merge))
    assert build_scene_graph(frame_train_ids).num_nodes < build_scene_graph(frame_train_ids, merge=False).num_nodes


def test_upscaling_is_invariant(frame_train_ids) -> None:
    g1 = build_scene_graph(frame_train_ids, merge=False)
    big = np.repeat(np.repeat(frame_train_ids, 2, axis=0), 2, axis=1)
    g2 = build_scene_graph(big, merge=False)
    assert g2.code.tolist() == g1.code.tolist()
    assert g2.area.tolist() == (4 * g1.area).tolist()
    np.testing.assert_allclose(g2.centroid, 2 * g1.centroid + 0.5)
    np.testing.assert_array_equal(g2.edge_index, g1.edge_index)
    np.testing.assert_array_equal(g2.edge_attr, g1.edge_attr)


VALUES = st.sampled_from([SKY, TREE_ID, BUILDING, POLE, ROAD, 1, SIGN, CAR, 255])


@settings(max_examples=60, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(1, 12), st.integers(1, 12)), elements=VALUES))
def test_properties_small(img) -> None:
    # At <= 144 px every threshold is < 1 px: nothing is removed.
    g = build_scene_graph(img, merge=True)
    assert_matches_reference(g, reference_graph(img, True))
    assert g.area.sum() == int((img != 255).sum())
    assert ((0 <= g.code) & (g.code <= 188)).all()
    assert ((0 <= g.edge_attr) & (g.edge_attr <= 7)).all()
    np.testing.assert_array_equal(g.code, g.category * 27 + g.bearing * 3 + g.range)
    cats = np.array([TRAIN_ID_TO_CATEGORY.get(int(v), 255) for v in img.ravel()]).reshape(img.shape)
    assert set(g.category.tolist()) == set(np.unique(cats[cats != 255]).tolist())


@st.composite
def blocky(draw, block: int = 4) -> np.ndarray:
    """64×80 images of blocks plus speckles of 1 px (noise) and 2×2 (below t(1000))."""
    grid = draw(arrays(np.uint8, (64 // block, 80 // block), elements=VALUES))
    img = np.repeat(np.repeat(grid, block, axis=0), block, axis=1)
    spots = draw(st.lists(st.tuples(st.integers(0, 62), st.integers(0, 78), VALUES, st.booleans()), max_size=12))
    for y, x, v, big in spots:
        img[y : y + 1 + big, x : x + 1 + big] = v
    return img


@settings(max_examples=25, deadline=None)
@given(blocky())
def test_properties_thresholds(img) -> None:
    for merge in (True, False):
        g = build_scene_graph(img, merge=merge)
        assert_matches_reference(g, reference_graph(img, merge))
    g = build_scene_graph(img, merge="absorb")
    assert (g.area >= scaled_threshold(1000, 64, 80)).all()
    assert g.area.sum() <= int((img != 255).sum())


_REPRESENTATIVE = np.array([SKY, TREE_ID, BUILDING, POLE, ROAD, SIGN, CAR], dtype=np.uint8)


def reference_absorb(train_ids: np.ndarray) -> np.ndarray:
    """Pixel-level reference of merge="absorb": returns the relabelled trainId image.

    Recomputes the components after every merge, so same-category regions that
    come to touch fuse by construction.
    """
    h, w = train_ids.shape
    cats = to_categories(train_ids).astype(np.int64)

    def components():
        comp = np.full((h, w), -1, dtype=np.int64)
        n = 0
        for c in range(7):
            k, lab = cv2.connectedComponents((cats == c).astype(np.uint8), connectivity=4, ltype=cv2.CV_32S)
            comp[lab > 0] = lab[lab > 0] - 1 + n
            n += k - 1
        return comp, n

    comp, n = components()
    for r in range(n):
        if (comp == r).sum() < scaled_threshold(100, h, w):
            cats[comp == r] = 255
    while True:
        comp, n = components()
        info = []
        for r in range(n):
            m = comp == r
            info.append((int(m.sum()), int(np.flatnonzero(m.ravel())[0]), r))
        small = sorted(x for x in info if x[0] < scaled_threshold(1000, h, w))
        if not small:
            break
        _, _, r = small[0]
        counts: dict[int, int] = {}
        for a, b in ((comp[:, :-1], comp[:, 1:]), (comp[:-1, :], comp[1:, :])):
            for p, q in ((a, b), (b, a)):
                sel = (p == r) & (q != r) & (q >= 0)
                for v in q[sel].tolist():
                    counts[v] = counts.get(v, 0) + 1
        if not counts:
            cats[comp == r] = 255
            continue
        area = {x[2]: x[0] for x in info}
        first = {x[2]: x[1] for x in info}
        dst = max(counts, key=lambda v: (counts[v], area[v], -first[v]))
        cats[comp == r] = cats[comp == dst][0]
    out = np.full((h, w), 255, dtype=np.uint8)
    out[cats < 255] = _REPRESENTATIVE[cats[cats < 255]]
    return out


def speckled(rng: np.random.Generator) -> np.ndarray:
    """64×80: 8×8 blocks of iid values with many small spots (1-9 px) and short lines."""
    pool = np.array([SKY, TREE_ID, BUILDING, POLE, ROAD, 1, SIGN, CAR, 255], dtype=np.uint8)
    img = np.repeat(np.repeat(rng.choice(pool, (8, 10)), 8, axis=0), 8, axis=1)
    for _ in range(int(rng.integers(10, 80))):
        y, x = int(rng.integers(0, 64)), int(rng.integers(0, 80))
        hh, ww = (int(v) for v in rng.integers(1, 4, 2)) if rng.random() < 0.8 else (1, 6)
        img[y : y + hh, x : x + ww] = rng.choice(pool)
    return img


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_absorb_matches_pixel_reference(seed) -> None:
    # Spots of 2..9 px are below t(1000) = 10.3 px and above t(100) = 1.03: chains of
    # merges, re-queueing, boundary ties and same-category fusion all occur.
    img = speckled(np.random.default_rng(seed))
    g = build_scene_graph(img, merge="absorb")
    assert_matches_reference(g, reference_graph(reference_absorb(img), merge=False))
