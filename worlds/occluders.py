"""Stress occluders: cars, pedestrians and bicycles along the route, and a lead vehicle.

An occlusion stress session shows its base session's season with the session's
own dynamic objects removed and ``density`` occluders per 100 m of route whose
near side keeps ``gap`` metres from the edge of the camera's drift band.
Occluder candidates sit in fixed slots along the route (:data:`SLOT_M` apart, one
each side), each with a fixed uniform draw, and a slot is filled when its draw is
below the density's rate: a denser level holds a superset of a sparser one's
occluders. Draws come from the factor ``("stress", "occluders", key)`` of the
world's root seed, so the occluders depend on neither the level, the static
world nor the other sessions.

Occluder meshes are grouped into parts exactly as the world's own meshes are
(:func:`worlds.scene_build.mesh_parts`: one part per class, material and
``config.mesh_tile`` square), small enough for a renderer's per-shape vertex
limit and cullable tile by tile.

Example:
    >>> from worlds import WorldConfig, generate_world
    >>> world = generate_world(WorldConfig.preset("tiny"), seed=0)
    >>> parts = occluder_parts(world, world.session("SU"), OccluderSpec(density=30.0, gap=0.5), "SU")
    >>> all(p.name.startswith("occluder/") for p in parts), len(parts) > 0
    (True, True)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from common.seeds import factor_rng
from worlds.appearance import session_lighting
from worlds.dynamic import bicycle_pieces, car_pieces, person_pieces
from worlds.objects import Piece
from worlds.scene import GroundMap, Scene
from worlds.scene_build import build_scene, mesh_parts
from worlds.track import nominal_poses

__all__ = ["SLOT_M", "OccluderSpec", "occluder_pieces", "occluder_parts", "occluded_scene", "lead_vehicle_scene"]

#: Spacing of occluder slots along the route, metres (two slots per station, one each side).
SLOT_M = 3.0
_KINDS = ("car", "person", "bicycle")
_HALF_WIDTH = {"car": 0.93, "person": 0.25, "bicycle": 0.1}


@dataclass(frozen=True)
class OccluderSpec:
    """Occluders of one occlusion level.

    Attributes:
        density: occluders per 100 m of route (both sides together); at most 200 / SLOT_M = 66.7
            (every slot filled).
        gap: clearance between the camera's drift band and an occluder's near side, metres.
        mix: relative frequency of (car, person, bicycle).
        lead_gap: with a value, a car drives this many metres ahead of the camera (its rear
            to the camera), along the camera's heading; None: no lead vehicle.
    """

    density: float
    gap: float
    mix: tuple[float, float, float] = (0.5, 0.35, 0.15)
    lead_gap: float | None = None


def occluder_pieces(world, spec, occ: OccluderSpec, key: str) -> list[Piece]:
    """Meshes of the occluders of ``occ`` along ``world``'s route, as (material, trainId, mesh) pieces.

    Args:
        world: the world (its root seed and route).
        spec: the session they appear in (its ``lateral_drift_max`` is the band kept clear).
        occ: density, gap and mix.
        key: seed key, the same for every level of a sweep (e.g. the base session's name).
    """
    s, xy, heading = nominal_poses(world, SLOT_M)
    n = 2 * len(s)
    rng = factor_rng(world.seed, "stress", "occluders", key)
    # Every draw is made for every slot, so the level (density, gap) never shifts another slot's draws.
    u, kind_u, along = rng.random(n), rng.random(n), rng.uniform(-0.4, 0.4, n) * SLOT_M
    flip, colour, height = rng.random(n) < 0.5, rng.integers(0, 12, n), rng.uniform(1.55, 1.9, n)
    if occ.density <= 0:
        return []
    rate = min(1.0, occ.density * SLOT_M / 200.0)
    cum = np.cumsum(np.asarray(occ.mix, np.float64) / np.sum(occ.mix))
    route = nominal_poses(world, 1.0)[1]
    band = spec.lateral_drift_max
    pieces: list[Piece] = []
    for i in np.flatnonzero(u < rate):
        j, side = i // 2, (1.0 if i % 2 == 0 else -1.0)
        kind = _KINDS[int(np.searchsorted(cum, kind_u[i], side="right"))]
        h = heading[j]
        t, nrm = np.array([math.cos(h), math.sin(h)]), np.array([-math.sin(h), math.cos(h)])
        lat = band + occ.gap + _HALF_WIDTH[kind]
        c = xy[j] + along[i] * t + side * lat * nrm
        # Keep clear of every part of the route (bends, crossings), not only of this slot's station.
        if np.min(np.hypot(*(route - c).T)) < lat - 1e-6:
            continue
        yaw = float(h + (math.pi if flip[i] else 0.0))
        if kind == "car":
            pieces += car_pieces(float(c[0]), float(c[1]), yaw, int(colour[i]) % 4)
        elif kind == "person":
            pieces += person_pieces(float(c[0]), float(c[1]), float(height[i]), int(colour[i]) % 3)
        else:
            pieces += bicycle_pieces(float(c[0]), float(c[1]), yaw)
    return pieces


def occluder_parts(world, spec, occ: OccluderSpec, key: str) -> tuple:
    """The occluders of ``occ`` as :class:`~worlds.scene.MeshPart` s coloured for session ``spec``.

    One part per (class, material, ``world.config.mesh_tile`` square), named
    ``"occluder/<class>/<material>/<tile>/<digest>"``; arguments as :func:`occluder_pieces`.
    """
    pieces = occluder_pieces(world, spec, occ, key)
    return tuple(mesh_parts(pieces, float(world.config.mesh_tile), spec, prefix="occluder/"))


def occluded_scene(world, session_name: str, occ: OccluderSpec, key: str) -> Scene:
    """:func:`~worlds.scene_build.build_scene` of ``session_name`` plus the occluders of ``occ``.

    The world's own parts come first, in their order, then the occluder parts;
    ``key`` seeds the occluders (see :func:`occluder_pieces`).
    """
    scene = build_scene(world, session_name)
    extra = occluder_parts(world, world.session(session_name), occ, key)
    return dataclasses.replace(scene, parts=scene.parts + extra)


def lead_vehicle_scene(spec, gap: float, light_dir: np.ndarray, tile: float = 50.0) -> Scene:
    """A car ``gap`` metres ahead, in the camera's ground frame (x forward, y left, z up from the ground).

    Args:
        spec: the session whose colours it takes.
        gap: metres from the camera to the car's rear.
        light_dir: (3,) float64 unit vector towards the light (the world scene's).
        tile: mesh tile side, metres (parts grouped as :func:`occluder_parts` groups them).

    Returns:
        A scene holding only the car (empty ground, black sky), named ``"lead/..."``.
    """
    parts = mesh_parts(car_pieces(gap + 2.15, 0.0, 0.0, 1), float(tile), spec, prefix="lead/")
    ground = GroundMap(np.zeros(2), 1.0, np.zeros((1, 1), np.uint8), np.zeros((1, 1, 3), np.uint8))
    return Scene(tuple(parts), ground, np.zeros(3, np.uint8), np.asarray(light_dir, np.float64), session_lighting(spec))
