"""The Scene contract: parts, dtypes, names, the ground raster, part budget."""

import numpy as np

from worlds import build_scene
from worlds.classes import CLASS_NAMES, ROAD, SIDEWALK, TERRAIN


def test_parts_follow_the_contract(small_scenes):
    for scene in small_scenes.values():
        names = [p.name for p in scene.parts]
        assert len(names) == len(set(names))
        assert 20 < len(scene.parts) < 600
        for p in scene.parts:
            assert p.vertices.dtype == np.float32 and p.vertices.ndim == 2 and p.vertices.shape[1] == 3
            assert p.faces.dtype == np.int32 and p.faces.shape[1] == 3
            assert p.faces.min() >= 0 and p.faces.max() < len(p.vertices)
            assert p.rgba.shape == (4,) and p.rgba.dtype == np.float32 and 0 <= p.rgba.min() and p.rgba.max() <= 1
            assert p.train_id in CLASS_NAMES and p.train_id not in (ROAD, SIDEWALK)
            # No flat ground geometry among the parts.
            assert p.vertices[:, 2].max() > 0.2, p.name
            assert p.vertices[:, 2].min() >= -1e-4, p.name  # nothing below the ground plane
        assert sum(len(p.faces) for p in scene.parts) < 200_000
        assert scene.sky_rgb.dtype == np.uint8 and np.isclose(np.linalg.norm(scene.light_dir), 1.0)


def test_part_names_are_stable_and_content_keyed(small, small_scenes):
    again = build_scene(small, "WI")
    assert [p.name for p in again.parts] == [p.name for p in small_scenes["WI"].parts]
    # Same name => same geometry, across sessions.
    by_name = {}
    for scene in small_scenes.values():
        for p in scene.parts:
            if p.name in by_name:
                assert np.array_equal(by_name[p.name], p.vertices)
            by_name[p.name] = p.vertices


def test_ground_raster_labels_hand_checked(tiny):
    g = build_scene(tiny, "SU").ground
    assert g.train_id.dtype == np.uint8 and g.rgb.shape == g.train_id.shape + (3,)
    road = tiny.layout.roads[0]
    a, b = np.asarray(road.points[0]), np.asarray(road.points[-1])
    mid = (a + b) / 2
    t = (b - a) / np.hypot(*(b - a))
    n = np.array([-t[1], t[0]])

    def label(p):
        r = int((p[0] - g.origin[0]) / g.resolution)
        c = int((p[1] - g.origin[1]) / g.resolution)
        return int(g.train_id[r, c])

    hw, sw = road.width / 2, road.sidewalk_width
    assert label(mid) == ROAD
    assert label(mid + n * (hw - 0.3)) == ROAD
    assert label(mid + n * (hw + sw / 2)) == SIDEWALK
    assert label(mid + n * (hw + sw + 0.5)) in (TERRAIN, SIDEWALK)  # lawn (or an entrance path)
    # Fractions: the raster area of road is close to the analytic strip area of the streets.
    road_area = (g.train_id == ROAD).sum() * g.resolution**2
    assert road_area > sum(
        r.width * 0.8 * np.hypot(*np.diff(np.asarray(r.points), axis=0).T).sum() for r in tiny.layout.roads
    )
