"""Factor isolation: seasons and sessions change only foliage, snow, seasonal and dynamic objects, drift."""

import dataclasses

import numpy as np
import trimesh

from worlds import build_scene, generate_world, session_track, with_session
from worlds.classes import BICYCLE, CAR, PERSON, TERRAIN

STATIC = ("building/", "pole/", "traffic_light/", "traffic_sign/", "wall/", "fence/wall", "static/")


def _parts(scene, prefix):
    return {p.name: p for p in scene.parts if p.name.startswith(prefix)}


def _volume(parts) -> float:
    return sum(trimesh.Trimesh(p.vertices, p.faces, process=False).volume for p in parts)


def test_static_geometry_is_identical_in_every_session(small_scenes):
    ref = small_scenes["SU"]
    for prefix in (
        "building/",
        "pole/",
        "traffic_light/",
        "traffic_sign/",
        "wall/",
        "vegetation/trunk",
        "vegetation/conifer",
    ):
        names = set(_parts(ref, prefix))
        assert names, prefix
        for name, scene in small_scenes.items():
            got = _parts(scene, prefix)
            assert set(got) == names, (prefix, name)
            for n, p in got.items():
                assert np.array_equal(p.vertices, _parts(ref, prefix)[n].vertices)
    # ... and the ground labels too.
    for scene in small_scenes.values():
        assert np.array_equal(scene.ground.train_id, ref.ground.train_id)


def test_deciduous_crowns_follow_the_seasons(small_scenes):
    vol = {
        n: _volume([p for p in s.parts if p.name.startswith(("vegetation/crown/", "vegetation/crown_b/"))])
        for n, s in small_scenes.items()
    }
    assert vol["WI"] == 0.0  # bare: trunk and branches only
    assert vol["SU"] > 0
    assert 0.15 * vol["SU"] < vol["SP"] < 0.6 * vol["SU"]  # sparse
    assert vol["SP"] < vol["AU"] < vol["SU"]  # thinning
    assert vol["AU"] < vol["EX"] < vol["SU"]
    # Evergreens stay.
    conifer = {n: _volume(_parts(s, "vegetation/conifer").values()) for n, s in small_scenes.items()}
    assert len(set(np.round(list(conifer.values()), 6))) == 1 and conifer["WI"] > 0


def test_snow_banks_only_in_winter_labelled_terrain(small_scenes):
    snow = {n: [p for p in s.parts if "/snow/" in p.name] for n, s in small_scenes.items()}
    assert snow["WI"] and all(p.train_id == TERRAIN for p in snow["WI"])
    assert all(not v for n, v in snow.items() if n != "WI")
    assert all(p.vertices[:, 2].max() > 0.2 for p in snow["WI"])  # raised, not flat ground
    # Winter ground and roofs look white; labels do not change.
    wi, su = small_scenes["WI"], small_scenes["SU"]
    grass = wi.ground.train_id == TERRAIN
    assert wi.ground.rgb[grass].mean() > su.ground.rgb[grass].mean() + 60
    roof_wi = [p.rgba for p in wi.parts if "/roof/" in p.name][0]
    roof_su = [p.rgba for p in su.parts if "/roof/" in p.name][0]
    assert roof_wi[:3].mean() > roof_su[:3].mean() + 0.3
    assert not np.array_equal(wi.sky_rgb, su.sky_rgb)
    assert wi.light_dir[2] < su.light_dir[2]  # lower winter sun


def test_seasonal_objects_differ(small_scenes):
    kinds = {n: {p.name.split("/")[1] for p in s.parts} for n, s in small_scenes.items()}
    assert "leaves" in kinds["AU"] and "leaves" not in kinds["SU"]
    assert "construction" in kinds["SU"] | kinds["SP"] and "construction" not in kinds["WI"]


def test_dynamic_objects_differ_between_sessions(small_scenes):
    def dyn(scene):
        return {p.name for p in scene.parts if p.train_id in (CAR, PERSON, BICYCLE)}

    sets = [dyn(s) for s in small_scenes.values()]
    assert all(sets)
    assert len({frozenset(s) for s in sets}) == len(sets)


def test_new_session_seed_moves_nothing_static(small, small_scenes):
    spec = small.session("SU")
    other = with_session(
        small, dataclasses.replace(spec, name="SU2", objects_seed=spec.objects_seed + 1, drift_seed=spec.drift_seed + 1)
    )
    assert other.layout == small.layout and other.route == small.route
    assert other.session_names == small.session_names + ("SU2",)
    a, b = small_scenes["SU"], build_scene(other, "SU2")
    names_a = {p.name for p in a.parts if p.train_id not in (CAR, PERSON, BICYCLE)}
    names_b = {p.name for p in b.parts if p.train_id not in (CAR, PERSON, BICYCLE)}
    assert names_a == names_b  # same season seed: same crowns, same seasonal objects
    dyn_a = {p.name for p in a.parts if p.train_id == CAR}
    assert dyn_a != {p.name for p in b.parts if p.train_id == CAR}
    ta, tb = session_track(small, "SU"), session_track(other, "SU2")
    assert not np.allclose(ta.xy, tb.xy)
    # Replacing a session keeps the order and the other sessions.
    replaced = with_session(small, dataclasses.replace(spec, pedestrian_density=0.0))
    assert replaced.session_names == small.session_names
    assert not [p for p in build_scene(replaced, "SU").parts if p.train_id == PERSON]


def test_densities_scale_object_counts(tiny):
    spec = tiny.session("SU")
    dense = with_session(tiny, dataclasses.replace(spec, name="D", parked_car_density=12.0, pedestrian_density=8.0))
    none = with_session(
        tiny, dataclasses.replace(spec, name="N", parked_car_density=0.0, pedestrian_density=0.0, bicycle_density=0.0)
    )
    count = lambda w, n, tid: sum(len(p.faces) for p in build_scene(w, n).parts if p.train_id == tid)  # noqa: E731
    assert count(dense, "D", PERSON) > count(tiny, "SU", PERSON) > 0
    assert count(none, "N", CAR) == count(none, "N", PERSON) == count(none, "N", BICYCLE) == 0


def test_layout_seed_changes_everything():
    from worlds import WorldConfig

    a = generate_world(WorldConfig.preset("tiny"), 0)
    b = generate_world(WorldConfig.preset("tiny"), 5)
    assert a.layout.buildings != b.layout.buildings and a.sessions != b.sessions


def test_pedestrians_and_bicycles_do_not_stand_in_static_objects(small, small_scenes):
    from world_geometry import point_polyline_distance

    lay = small.layout
    posts = np.array([(o.x, o.y) for o in lay.poles + lay.signs] + [(t.x, t.y) for t in lay.trees])
    walls = [np.asarray(w.points) for w in lay.walls + lay.fences]
    for scene in small_scenes.values():
        for p in scene.parts:
            if p.train_id not in (PERSON, BICYCLE):
                continue
            xy = p.vertices[:, :2].astype(np.float64)
            d = np.hypot(*(xy[:, None] - posts[None]).transpose(2, 0, 1))
            assert d.min() > 0.25, p.name
            for w in walls:
                assert point_polyline_distance(xy, w).min() > 0.1, p.name


def test_season_seed_changes_only_seasonal_geometry(tiny):
    spec = tiny.session("AU")
    other = with_session(tiny, dataclasses.replace(spec, name="AU2", season_seed=spec.season_seed + 1))
    a, b = build_scene(tiny, "AU"), build_scene(other, "AU2")
    seasonal = ("vegetation/crown", "terrain/leaves", "fence/construction")

    def split(scene):
        s = {p.name for p in scene.parts if p.name.startswith(seasonal)}
        return s, {p.name for p in scene.parts if not p.name.startswith(seasonal)}

    (sa, ra), (sb, rb) = split(a), split(b)
    assert ra == rb and sa != sb
