"""The segmentation-error model: identity at severity 0, each error kind, statistics, errors."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from experiments.stress.segnoise import (
    DEFAULT_CONFUSION,
    PRESETS,
    SegNoise,
    SegNoiseError,
    apply_segnoise,
    confusion_field,
    load_confusion,
    severity_of,
)

ONLY_CONFUSION = dict(jitter=0.0, blobs=0.0, thin_miss=0.0)


def _street(h: int = 80, w: int = 64) -> np.ndarray:
    ids = np.full((h, w), 10, np.uint8)
    ids[h // 2 :] = 0
    ids[h // 2 :, : w // 5] = 1
    ids[h // 4 : h // 2, : w // 3] = 2
    ids[h // 5 : h // 2, w // 2 : w // 2 + 2] = 5
    cv2.circle(ids, (3 * w // 4, h // 3), 8, 8, -1)
    return ids


@settings(max_examples=30, deadline=None)
@given(
    arrays(
        np.uint8,
        st.tuples(st.integers(1, 30), st.integers(1, 30)),
        elements=st.sampled_from([0, 1, 2, 5, 7, 8, 9, 10, 13, 255]),
    ),
    st.sampled_from(["winter", "spring", "summer", "autumn"]),
    st.integers(0, 2**32 - 1),
)
def test_severity_zero_is_identity(ids, season, seed):
    before = ids.copy()
    out = apply_segnoise(ids, SegNoise(severity=0.0), season, np.random.default_rng(seed))
    assert out.dtype == np.uint8 and out.shape == ids.shape
    assert np.array_equal(out, before) and np.array_equal(ids, before)
    assert out is not ids


def test_presets_and_levels():
    assert SegNoise.preset("none").severity == 0.0 and SegNoise.preset("severe").severity == 1.0
    assert [severity_of(k) for k in PRESETS] == sorted(PRESETS.values())
    assert severity_of("0.3") == 0.3
    for bad in ("loud", "-0.1", 1.5, None):
        with pytest.raises(SegNoiseError):
            severity_of(bad)


def test_deterministic_given_rng_and_input_untouched():
    ids = _street()
    before = ids.copy()
    a = apply_segnoise(ids, SegNoise(severity=0.8), "winter", np.random.default_rng(7))
    b = apply_segnoise(ids, SegNoise(severity=0.8), "winter", np.random.default_rng(7))
    c = apply_segnoise(ids, SegNoise(severity=0.8), "winter", np.random.default_rng(8))
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.array_equal(ids, before)
    assert (a != ids).any()


def test_uniform_field_marginals():
    u = np.stack([confusion_field((40, 30), 9.0, np.random.default_rng(i)) for i in range(400)])
    assert u.min() >= 0 and u.max() <= 1
    # Each pixel is marginally U(0, 1): mean 1/2, variance 1/12, over independent draws.
    assert abs(u.mean() - 0.5) < 0.03  # ~4 standard errors: each draw holds only a few independent patches
    assert np.abs(u.mean(axis=0) - 0.5).max() < 0.1
    assert abs(u.var(axis=0).mean() - 1 / 12) < 0.004
    # ... and spatially smooth: neighbours are strongly correlated.
    assert np.corrcoef(u[:, :, 10].ravel(), u[:, :, 11].ravel())[0, 1] > 0.9


def test_confusion_matrix_honoured_statistically():
    matrix = {"winter": {8: {10: 0.3, 4: 0.1}, 1: {9: 0.5}}}
    model = SegNoise(severity=0.8, confusion=matrix, confusion_scale=0.04, **ONLY_CONFUSION)
    ids = np.full((100, 100), 8, np.uint8)
    ids[:, 60:] = 1
    ids[:, 90:] = 13  # not in the matrix: never changes
    fr = {k: [] for k in ("veg_sky", "veg_fence", "veg_kept", "side_terrain")}
    for i in range(60):
        out = apply_segnoise(ids, model, "winter", np.random.default_rng(i))
        veg, side = out[:, :60], out[:, 60:90]
        assert set(np.unique(veg)) <= {8, 10, 4} and set(np.unique(side)) <= {1, 9}
        assert (out[:, 90:] == 13).all()
        fr["veg_sky"].append((veg == 10).mean())
        fr["veg_fence"].append((veg == 4).mean())
        fr["veg_kept"].append((veg == 8).mean())
        fr["side_terrain"].append((side == 9).mean())
    expect = {"veg_sky": 0.8 * 0.3, "veg_fence": 0.8 * 0.1, "veg_kept": 1 - 0.8 * 0.4, "side_terrain": 0.8 * 0.5}
    for k, p in expect.items():
        f = np.asarray(fr[k])
        se = f.std(ddof=1) / np.sqrt(f.size)  # frames are independent; pixels within a frame are not
        assert abs(f.mean() - p) < max(4 * se, 0.005), (k, f.mean(), p, se)
        assert abs(f.mean() - p) < 0.03, (k, f.mean(), p)
    # Chi-square over the three outcomes of vegetation, with frames as the unit of independence.
    obs = np.array([np.mean(fr["veg_sky"]), np.mean(fr["veg_fence"]), np.mean(fr["veg_kept"])])
    exp = np.array([expect["veg_sky"], expect["veg_fence"], expect["veg_kept"]])
    chi2 = 60 * np.sum((obs - exp) ** 2 / exp)
    assert chi2 < 13.8  # 99.9 % quantile of chi-square with 2 dof


def test_season_selects_matrix():
    ids = np.full((60, 60), 8, np.uint8)
    model = SegNoise(severity=1.0, **ONLY_CONFUSION)
    win = apply_segnoise(ids, model, "winter", np.random.default_rng(0))
    aut = apply_segnoise(ids, model, "autumn", np.random.default_rng(0))
    assert set(np.unique(win)) <= {8} | set(DEFAULT_CONFUSION["winter"][8])
    assert set(np.unique(aut)) <= {8} | set(DEFAULT_CONFUSION["autumn"][8])
    assert (win == 10).any() and not (aut == 10).any()  # bare trees read as sky only in winter


def test_missed_thin_objects_take_their_surroundings():
    ids = np.full((50, 40), 10, np.uint8)
    ids[:, :20] = 2
    ids[10:40, 19:21] = 5  # a pole on the building/sky edge
    ids[5:9, 30:34] = 7  # a sign in the sky
    out = apply_segnoise(
        ids,
        SegNoise(severity=1.0, jitter=0.0, blobs=0.0, thin_miss=1.0, confusion={}),
        "summer",
        np.random.default_rng(0),
    )
    assert not np.isin(out, [5, 6, 7]).any()
    assert (out[10:40, 19] == 2).all() and (out[10:40, 20] == 10).all()
    assert (out[5:9, 30:34] == 10).all()
    assert np.array_equal(out[ids < 5], ids[ids < 5]) and np.array_equal(out[ids == 10], ids[ids == 10])


def test_missed_fraction_follows_severity():
    ids = np.full((60, 200), 10, np.uint8)
    for c in range(4, 196, 8):  # 24 separate poles
        ids[10:50, c : c + 2] = 5
    model = SegNoise(severity=0.5, jitter=0.0, blobs=0.0, thin_miss=0.8, confusion={})
    kept = []
    for i in range(40):
        out = apply_segnoise(ids, model, "summer", np.random.default_rng(i))
        kept.append(cv2.connectedComponents((out == 5).astype(np.uint8))[0] - 1)
    assert abs(1 - np.mean(kept) / 24 - 0.4) < 0.05  # miss probability severity * thin_miss


def test_jitter_moves_boundaries_only():
    ids = np.zeros((80, 80), np.uint8)
    ids[:, 40:] = 2
    model = SegNoise(severity=1.0, jitter=0.05, blobs=0.0, thin_miss=0.0, confusion={})
    changed = np.zeros_like(ids, dtype=bool)
    for i in range(10):
        out = apply_segnoise(ids, model, "summer", np.random.default_rng(i))
        assert set(np.unique(out)) <= {0, 2}
        changed |= out != ids
    cols = np.flatnonzero(changed.any(axis=0))
    assert cols.size and np.abs(cols - 39.5).max() < 0.05 * 80 * 5  # within 5 std of the edge
    assert not changed[:, :10].any() and not changed[:, 70:].any()


def test_blobs_use_classes_of_the_frame():
    ids = np.zeros((100, 100), np.uint8)
    ids[:50] = 10
    model = SegNoise(severity=1.0, jitter=0.0, blobs=20.0, thin_miss=0.0, confusion={})
    frac = []
    for i in range(20):
        out = apply_segnoise(ids, model, "summer", np.random.default_rng(i))
        assert set(np.unique(out)) <= {0, 10}
        frac.append((out != ids).mean())
    assert 0.002 < np.mean(frac) < 0.2


def test_bad_settings(tmp_path):
    with pytest.raises(SegNoiseError, match="severity"):
        SegNoise(severity=1.2)
    with pytest.raises(SegNoiseError, match="sum to"):
        SegNoise(confusion={"winter": {8: {10: 0.7, 9: 0.6}}})
    with pytest.raises(SegNoiseError, match="unknown season"):
        SegNoise(confusion={"monsoon": {}})
    with pytest.raises(SegNoiseError, match="not in 0..18"):
        SegNoise(confusion={"winter": {8: {40: 0.1}}})
    with pytest.raises(SegNoiseError, match="season"):
        apply_segnoise(np.zeros((4, 4), np.uint8), SegNoise(), "monsoon", np.random.default_rng(0))
    with pytest.raises(SegNoiseError, match="uint8"):
        apply_segnoise(np.zeros((4, 4), np.int32), SegNoise(), "winter", np.random.default_rng(0))
    p = tmp_path / "conf.json"
    p.write_text(json.dumps({"winter": {"8": {"10": 0.25}}}))
    assert load_confusion(p) == {"winter": {8: {10: 0.25}}}
    p.write_text("{nope")
    with pytest.raises(SegNoiseError, match="conf.json"):
        load_confusion(p)
