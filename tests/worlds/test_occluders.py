"""Stress occluders built in worlds: the world's part grouping, seeded by their own factor, nested levels."""

from __future__ import annotations

import numpy as np
import pytest

from worlds import build_scene, generate_world, with_session
from worlds.classes import BICYCLE, CAR, PERSON
from worlds.occluders import (
    OccluderSpec,
    lead_vehicle_scene,
    occluded_scene,
    occluder_parts,
    occluder_pieces,
)
from worlds.primitives import place
from worlds.scene_build import mesh_parts
from worlds.track import nominal_poses


@pytest.fixture(scope="module")
def bare(tiny):
    """The tiny world with a session ``SUo``: SU's season, no dynamic objects of its own."""
    spec = tiny.session("SU").replace(name="SUo", parked_car_density=0.0, pedestrian_density=0.0, bicycle_density=0.0)
    return with_session(tiny, spec)


def _same_parts(a, b) -> bool:
    return [p.name for p in a] == [p.name for p in b] and all(
        np.array_equal(p.vertices, q.vertices) and np.array_equal(p.faces, q.faces) for p, q in zip(a, b, strict=True)
    )


def test_mesh_parts_group_per_class_material_and_tile(tiny):
    spec = tiny.session("SU")
    box = (2.0, 2.0, 2.0)
    pieces = [
        ("car0", CAR, place("box", box, 0.0, (5.0, 5.0, 1.0))),
        ("car0", CAR, place("box", box, 0.0, (20.0, 5.0, 1.0))),  # same class, material, 50 m tile
        ("car0", CAR, place("box", box, 0.0, (60.0, 5.0, 1.0))),  # next tile along x
        ("car1", CAR, place("box", box, 0.0, (5.0, -30.0, 1.0))),  # other material, tile (0, -1)
        ("car0", PERSON, place("box", box, 0.0, (5.0, 5.0, 1.0))),  # other class
    ]
    parts = mesh_parts(pieces, 50.0, spec, prefix="x/")
    tiles = sorted((p.train_id, p.name.split("/")[2], p.name.split("/")[3]) for p in parts)
    assert tiles == sorted([(CAR, "car0", "0_0"), (CAR, "car0", "1_0"), (CAR, "car1", "0_-1"), (PERSON, "car0", "0_0")])
    merged = next(p for p in parts if p.train_id == CAR and "/car0/0_0/" in p.name)
    assert len(merged.vertices) == 2 * len(pieces[0][2][0])  # the two boxes of one tile are one part
    assert all(p.name.startswith("x/") for p in parts) and len({p.name for p in parts}) == len(parts)


def test_occluder_parts_are_the_grouped_occluder_pieces(bare):
    spec = bare.session("SUo")
    occ = OccluderSpec(density=50.0, gap=0.5)
    pieces = occluder_pieces(bare, spec, occ, "SU")
    parts = occluder_parts(bare, spec, occ, "SU")
    tile = bare.config.mesh_tile
    keys = {(tid, mat, int(m[0][0][0] // tile), int(m[0][0][1] // tile)) for mat, tid, m in pieces}
    assert len(parts) == len(keys) > 3
    assert {p.train_id for p in parts} <= {CAR, PERSON, BICYCLE} and all(p.name.startswith("occluder/") for p in parts)
    # Merging keeps every vertex; only ground-facing bottoms lose their faces.
    assert sum(len(p.vertices) for p in parts) == sum(len(m[0]) for _, _, m in pieces)
    assert sum(len(p.faces) for p in parts) <= sum(len(m[1]) for _, _, m in pieces)


def test_occluders_are_deterministic_and_nested(bare):
    spec = bare.session("SUo")
    a = occluder_parts(bare, spec, OccluderSpec(30.0, 0.5), "SU")
    assert _same_parts(a, occluder_parts(bare, spec, OccluderSpec(30.0, 0.5), "SU"))
    assert not _same_parts(a, occluder_parts(bare, spec, OccluderSpec(30.0, 0.5), "AU"))
    assert occluder_parts(bare, spec, OccluderSpec(0.0, 0.5), "SU") == ()

    def centres(density):  # one row per occluder mesh: its first vertex
        return {
            tuple(np.round(m[0][0], 5)) for _, _, m in occluder_pieces(bare, spec, OccluderSpec(density, 0.5), "SU")
        }

    sparse, dense = centres(20.0), centres(60.0)
    assert sparse < dense  # a denser level holds every occluder of a sparser one


def test_occluders_keep_clear_of_the_camera_band(bare):
    spec = bare.session("SUo")
    gap = 1.0
    route = nominal_poses(bare, 0.25)[1]
    for _, tid, (v, _f) in occluder_pieces(bare, spec, OccluderSpec(66.0, gap), "SU"):
        d = np.min(np.hypot(*(v[:, None, :2] - route[None]).transpose(2, 0, 1)))
        # A footprint's centre keeps band + gap + its half width off the route (tyres stick out 0.01 m).
        assert d > spec.lateral_drift_max + gap - 0.02, (tid, d)


def test_occluded_scene_adds_occluders_without_touching_the_world(bare):
    base = build_scene(bare, "SUo")
    scene = occluded_scene(bare, "SUo", OccluderSpec(40.0, 0.5), "SU")
    other = occluded_scene(bare, "SUo", OccluderSpec(40.0, 0.5), "AU")
    n = len(base.parts)
    assert len(scene.parts) > n and len(other.parts) > n
    # A changed occluder seed changes the occluders and nothing of the static world.
    assert _same_parts(scene.parts[:n], base.parts) and _same_parts(other.parts[:n], base.parts)
    assert not _same_parts(scene.parts[n:], other.parts[n:])
    assert np.array_equal(scene.ground.train_id, base.ground.train_id) and np.array_equal(scene.sky_rgb, base.sky_rgb)


def test_occluders_depend_on_the_world_seed(tiny):
    other = generate_world(tiny.config, seed=1)
    spec = tiny.session("SU")
    a = occluder_parts(tiny, spec, OccluderSpec(40.0, 0.5), "SU")
    b = occluder_parts(other, other.session("SU"), OccluderSpec(40.0, 0.5), "SU")
    assert not _same_parts(a, b)


def test_lead_vehicle_scene_is_a_car_gap_metres_ahead(tiny):
    spec = tiny.session("SU")
    follow = lead_vehicle_scene(spec, 6.0, np.array([0.0, 0.0, 1.0]))
    v = np.vstack([p.vertices for p in follow.parts])
    assert {p.train_id for p in follow.parts} == {CAR} and all(p.name.startswith("lead/") for p in follow.parts)
    # Body 4.3 m long centred 2.15 m beyond the gap: its rear is the gap, its nose 4.3 m further.
    assert v[:, 0].min() == pytest.approx(6.0, abs=1e-5) and v[:, 0].max() == pytest.approx(10.3, abs=1e-5)
    assert v[:, 1].min() == pytest.approx(-v[:, 1].max(), abs=1e-5) and v[:, 2].min() >= -1e-5
