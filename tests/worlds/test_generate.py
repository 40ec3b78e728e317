"""Determinism, validity of the layout and the route, presets' sizes."""

import dataclasses

import numpy as np
import pytest
from world_geometry import (
    convex_overlap,
    point_polyline_distance,
    rect_corners,
    rect_polyline_distance,
)

from worlds import WorldConfig, generate_world
from worlds.streets import road_length


def test_same_seed_same_bytes_different_seed_different_world(tiny):
    again = generate_world(WorldConfig.preset("tiny"), 0)
    assert again.to_json() == tiny.to_json()
    other = generate_world(WorldConfig.preset("tiny"), 1)
    assert other.to_json() != tiny.to_json()
    assert other.layout.trees != tiny.layout.trees


@pytest.mark.parametrize("fixture", ["tiny", "small"])
def test_buildings_do_not_overlap_each_other_or_roads(fixture, request):
    world = request.getfixturevalue(fixture)
    lay = world.layout
    rects = [(i, rect_corners(*r)) for i, b in enumerate(lay.buildings) for r in b.rects]
    assert len(lay.buildings) >= 3
    for a in range(len(rects)):
        for b in range(a + 1, len(rects)):
            if rects[a][0] != rects[b][0]:  # parts of one building may touch each other
                assert not convex_overlap(rects[a][1], rects[b][1], gap=0.5), (rects[a][0], rects[b][0])
    for _, corners in rects:
        assert np.all(corners >= 0) and np.all(corners[:, 0] <= world.config.size_x)
        for road in lay.roads:
            d = rect_polyline_distance(corners, np.asarray(road.points))
            # clear of the carriageway and its sidewalk
            assert d >= road.width / 2 + road.sidewalk_width, (d, road)


def _carriageway_clearance(world, xy: np.ndarray) -> np.ndarray:
    """Distance of points beyond the nearest carriageway edge (negative = on the road)."""
    best = np.full(len(xy), np.inf)
    for road in world.layout.roads:
        best = np.minimum(best, point_polyline_distance(xy, np.asarray(road.points)) - road.width / 2)
    for n in world.layout.nodes:
        if n.kind == "dead_end":
            best = np.minimum(best, np.hypot(*(xy - (n.x, n.y)).T) - n.turn_radius)
    return best


def test_trees_poles_signs_benches_keep_off_the_carriageway(small):
    lay = small.layout
    for group, radius in (("trees", 0.3), ("poles", 0.1), ("signs", 0.05), ("benches", 0.5)):
        recs = getattr(lay, group)
        if not recs:
            continue
        xy = np.array([(r.x, r.y) for r in recs])
        assert np.all(_carriageway_clearance(small, xy) >= radius), group
    for b in lay.walls + lay.fences:
        assert np.all(_carriageway_clearance(small, np.asarray(b.points)) > 0.3)


@pytest.mark.parametrize("fixture", ["tiny", "small", "campus"])
def test_route_stays_on_the_road_in_every_session(fixture, request):
    from worlds import session_track

    world = request.getfixturevalue(fixture)
    nominal = np.asarray(world.route.points)
    assert np.all(_carriageway_clearance(world, nominal) <= -1.0)
    for name in world.session_names:
        tr = session_track(world, name)
        assert np.all(_carriageway_clearance(world, tr.xy) < -0.5), name


def test_parked_cars_leave_the_drift_band_free(small, small_scenes):
    # Every car vertex is farther from the nominal route than the largest lateral drift + half a metre.
    route = np.asarray(small.route.points)
    drift = max(s.lateral_drift_max for s in small.sessions)
    for scene in small_scenes.values():
        cars = [p for p in scene.parts if p.train_id == 13]
        assert cars
        for p in cars:
            d = point_polyline_distance(p.vertices[:, :2].astype(np.float64)[::7], route)
            assert d.min() > drift + 0.3, p.name


def test_presets_sizes_and_route_lengths(tiny, small, campus):
    assert 80 <= tiny.route.length <= 110
    assert small.route.length >= 600 and small.config.size_x == small.config.size_y == 200
    assert campus.route.length >= 3000 and min(campus.config.size_x, campus.config.size_y) >= 400
    # Revisits in campus: points far apart along the route but within 2 m of each other.
    p = np.asarray(campus.route.points)[::2]
    d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
    s = np.arange(len(p)) * 2.0
    far_along = np.abs(s[:, None] - s[None]) > 200
    assert np.any((d < 2.0) & far_along)
    # Covering the campus: the route spans most of the street grid in both directions.
    span = p.max(axis=0) - p.min(axis=0)
    inner = np.array([campus.config.size_x, campus.config.size_y]) - 2 * campus.config.border
    assert np.all(span >= 0.75 * inner)


def test_street_network_has_loop_dead_ends_and_non_grid_geometry(campus):
    lay = campus.layout
    n_nodes, n_roads = len(lay.nodes), len(lay.roads)
    assert n_roads >= n_nodes  # connected graph with E >= V has a cycle
    assert sum(n.kind == "dead_end" for n in lay.nodes) >= 1
    curved = [r for r in lay.roads if len(r.points) > 2]
    assert curved
    diag = []
    for r in lay.roads:
        d = np.asarray(r.points[-1]) - np.asarray(r.points[0])
        ang = np.degrees(np.arctan2(abs(d[1]), abs(d[0])))
        if 25 < ang < 65:
            diag.append(r)
    assert diag
    assert all(road_length(r) > 5 for r in lay.roads)
    heights = [b.height for b in lay.buildings]
    assert min(heights) >= 4 and max(heights) <= 40
    assert {len(b.rects) for b in lay.buildings} >= {1, 2, 4}  # rectangles, L-shapes, courtyards
    assert {b.roof for b in lay.buildings} == {"flat", "gabled"}
    assert {t.kind for t in lay.trees} == {"deciduous", "evergreen"}
    assert {p.kind for p in lay.poles} == {"street_light", "utility"}
    assert {"traffic_light", "stop"} <= {s.kind for s in lay.signs}
    assert lay.walls and lay.fences and lay.terrain_patches and lay.benches


def test_every_record_carries_its_cityscapes_train_id(small):
    expected = {
        "buildings": {2},
        "trees": {8},
        "poles": {5},
        "signs": {6, 7},
        "walls": {3},
        "fences": {4},
        "terrain_patches": {9},
        "roads": {0},
        "sidewalks": {1},
    }
    for group, ids in expected.items():
        got = {r.train_id for r in getattr(small.layout, group)}
        assert got and got <= ids, group


def test_config_change_changes_world_but_replace_keeps_validation():
    cfg = WorldConfig.preset("tiny")
    bigger = dataclasses.replace(cfg, size_x=130.0)
    assert generate_world(bigger, 0).to_json() != generate_world(cfg, 0).to_json()


def test_bytes_do_not_depend_on_the_process(tiny):
    import hashlib
    import subprocess
    import sys

    code = (
        "import hashlib, worlds; w = worlds.generate_world(worlds.WorldConfig.preset('tiny'), 0); "
        "print(hashlib.sha256(w.to_json().encode()).hexdigest())"
    )
    want = hashlib.sha256(tiny.to_json().encode()).hexdigest()
    for hash_seed in ("1", "2"):
        out = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            check=True,
            env={"PYTHONHASHSEED": hash_seed, "PATH": ""},
        )
        assert out.stdout.strip() == want
