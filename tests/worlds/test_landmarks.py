"""Landmark-sparse stretches: the knob thins buildings near the route, nests, and leaves defaults byte-identical."""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np
import pytest

from worlds import WorldConfig, WorldError, generate_world, load_world, save_world
from worlds.landmarks import building_distances, clear_stretches, gap_stretches, landmark_free_fraction
from worlds.layout import Building

#: SHA-256 of the seed-0 world JSON with no landmark knobs set (re-pinned when sessions gained appearance factors).
MAIN_SHA = {
    "tiny": "79bc6ef954a2c3a105e81c8a1771b0a5f33a78b725b6513a685d8b9fae6fa6a8",
    "campus-small": "79766dc021f50a62f4db6c6d2fdd4f2d7c901dea2b20dd594f38323af639d03a",
}


def _world(gaps: float, preset: str = "campus-small", seed: int = 0, **kw):
    return generate_world(dataclasses.replace(WorldConfig.preset(preset), landmark_gaps=gaps, **kw), seed)


@pytest.mark.parametrize("preset", sorted(MAIN_SHA))
def test_default_world_json_is_byte_identical_to_main(preset):
    text = generate_world(WorldConfig.preset(preset), 0).to_json()
    assert "landmark_" not in text
    assert hashlib.sha256(text.encode()).hexdigest() == MAIN_SHA[preset]


def test_buildings_near_the_route_fall_as_sparsity_rises_and_nest():
    worlds = {g: _world(g) for g in (0.0, 0.25, 0.5, 1.0)}
    pts = np.asarray(worlds[0.0].route.points)
    near = {g: int((building_distances(w.layout.buildings, pts).min(axis=1) <= 20.0).sum()) for g, w in worlds.items()}
    assert near[0.0] > near[0.25] > near[0.5] > near[1.0] == 0
    free = [landmark_free_fraction(w.layout.buildings, pts, 20.0) for w in worlds.values()]
    assert free == sorted(free) and free[-1] == 1.0
    for a, b in ((0.0, 0.25), (0.25, 0.5), (0.5, 1.0)):  # sparser = a subset of the denser world's buildings
        assert set(worlds[b].layout.buildings) <= set(worlds[a].layout.buildings)
    w0, w1 = worlds[0.0].layout, worlds[0.5].layout
    assert w0.trees == w1.trees and w0.roads == w1.roads and worlds[0.0].route == worlds[0.5].route
    assert len(w1.sidewalks) == len(w1.buildings)  # each kept building keeps its entrance path


def test_a_gap_of_the_requested_length_has_no_building_within_the_clearance():
    w = _world(0.25, landmark_gap_length=50.0, landmark_clearance=15.0)
    pts = np.asarray(w.route.points)
    free = building_distances(w.layout.buildings, pts).min(axis=0) > 15.0
    # Longest run of consecutive landmark-free route points (1 m apart).
    run = best = 0
    for f in free:
        run = run + 1 if f else 0
        best = max(best, run)
    assert best >= 50


def test_gap_stretches_by_hand_and_nesting():
    pts = np.stack([np.arange(0.0, 301.0), np.zeros(301)], axis=1)  # 300 m: 5 slots of 60 m
    assert gap_stretches(pts, 0.0, 60.0, np.random.default_rng(0)) == []
    full = gap_stretches(pts, 1.0, 60.0, np.random.default_rng(0))
    assert full == [(0.0, 300.0)]  # adjacent slots merge
    small = gap_stretches(pts, 0.01, 60.0, np.random.default_rng(3))
    assert len(small) == 1 and small[0][1] - small[0][0] == 60.0  # any positive fraction: one gap
    half = gap_stretches(pts, 0.6, 60.0, np.random.default_rng(3))
    assert sum(b - a for a, b in half) == 180.0
    assert any(a <= small[0][0] and small[0][1] <= b for a, b in half)


def test_clear_stretches_keeps_only_far_buildings():
    pts = np.stack([np.arange(0.0, 101.0), np.zeros(101)], axis=1)
    near = Building(((30.0, 10.0, 5.0, 4.0, 0.0),), 10.0, "flat", 0.4, 0)  # 6 m from the x axis
    far = Building(((30.0, 40.0, 5.0, 4.0, 0.0),), 10.0, "flat", 0.4, 0)  # 36 m
    beyond = Building(((90.0, 8.0, 2.0, 2.0, 0.0),), 10.0, "flat", 0.4, 0)  # near the route, outside the gap
    np.testing.assert_allclose(building_distances([near], [[30.0, 0.0], [40.0, 0.0]]), [[6.0, np.hypot(5.0, 6.0)]])
    keep = clear_stretches((near, far, beyond), pts, [(0.0, 60.0)], 20.0)
    assert keep.tolist() == [False, True, True]


def test_sparse_world_is_deterministic_round_trips_and_depends_on_the_seed(tmp_path):
    a, b = _world(0.5), _world(0.5)
    assert a.to_json() == b.to_json()
    assert a.to_json() != _world(0.5, seed=1).to_json()
    save_world(a, tmp_path / "w.json")
    back = load_world(tmp_path / "w.json")
    assert back.config.landmark_gaps == 0.5 and back.to_json() == a.to_json()


@pytest.mark.parametrize(
    "field, value",
    [("landmark_gaps", 1.5), ("landmark_gaps", -0.1), ("landmark_gap_length", 5.0), ("landmark_clearance", -1.0)],
)
def test_bad_knob_values_name_the_field(field, value):
    with pytest.raises(WorldError, match=f"config: {field}"):
        WorldConfig(**{field: value})
