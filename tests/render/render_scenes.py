"""Hand-made scenes with known geometry: exact expectations for the renderer.

(A uniquely named module, not conftest, so that tests can import it.)
"""

from __future__ import annotations

import numpy as np
import trimesh

from worlds.scene import GroundMap, MeshPart, Scene

SKY = np.array([120, 160, 220], dtype=np.uint8)


def box_part(name: str, train_id: int, lo, hi, rgba, texture=None) -> MeshPart:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return MeshPart(
        name, train_id, m.vertices.astype(np.float32), m.faces.astype(np.int32), np.asarray(rgba, np.float32), texture
    )


def tree_parts(name: str, x: float, y: float, canopy_rgba) -> tuple[MeshPart, MeshPart]:
    trunk = trimesh.creation.cylinder(radius=0.2, height=2.0)
    trunk.apply_translation([x, y, 1.0])
    crown = trimesh.creation.icosphere(subdivisions=2, radius=1.5)
    crown.apply_translation([x, y, 3.2])
    return (
        MeshPart(
            f"{name}/trunk",
            8,
            trunk.vertices.astype(np.float32),
            trunk.faces.astype(np.int32),
            np.array([0.4, 0.3, 0.2, 1], np.float32),
        ),
        MeshPart(
            f"{name}/crown",
            8,
            crown.vertices.astype(np.float32),
            crown.faces.astype(np.int32),
            np.asarray(canopy_rgba, np.float32),
        ),
    )


def ground_map(season_rgb=(90, 120, 60)) -> GroundMap:
    """40 m x 40 m raster at 0.5 m around the origin: terrain, a road along x (|y| < 2 m)."""
    res, n = 0.5, 80
    tid = np.full((n, n), 9, np.uint8)
    ys = -20 + (np.arange(n) + 0.5) * res
    tid[:, np.abs(ys) < 2] = 0
    rgb = np.zeros((n, n, 3), np.uint8)
    rgb[tid == 9] = season_rgb
    rgb[tid == 0] = (100, 100, 100)
    return GroundMap(np.array([-20.0, -20.0]), res, tid, rgb)


def make_scene(season: str = "summer") -> Scene:
    """A building 10..14 m north (x), 6 m wide, 8 m tall; a tree north-west; a pole."""
    canopy = {"summer": (0.2, 0.6, 0.2, 1), "autumn": (0.8, 0.4, 0.1, 1)}[season]
    wall = {"summer": (0.7, 0.6, 0.5, 1), "autumn": (0.6, 0.5, 0.45, 1)}[season]
    tex = np.zeros((8, 8, 3), np.uint8)
    tex[::2] = 255
    tex[1::2] = 180
    parts = (
        box_part("building", 2, (10, -3, 0), (14, 3, 8), wall, tex),
        *tree_parts("tree", 6, 6, canopy),
        box_part("pole", 5, (5, -3.1, 0), (5.2, -2.9, 4), (0.5, 0.5, 0.5, 1)),
    )
    grass = {"summer": (90, 140, 60), "autumn": (140, 120, 60)}[season]
    return Scene(parts, ground_map(grass), SKY, np.array([0.3, 0.2, 0.93]) / np.linalg.norm([0.3, 0.2, 0.93]))
