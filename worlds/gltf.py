"""Export a session's whole scene, ground included, as binary glTF (.glb)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from common.files import atomic_write_bytes
from worlds.appearance import ground_palette
from worlds.ground import ground_layers, ground_raster
from worlds.scene_build import build_scene

__all__ = ["export_glb", "ground_mesh"]


def ground_mesh(world, spec, z: float = 0.0) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """The ground raster as flat quads, one mesh per ground material.

    Each raster row's runs of equal material become one quad, which keeps the
    triangle count proportional to the number of material boundaries.

    Returns:
        [(name, vertices (V, 3) float64, faces (F, 3) int64, rgba (4,) uint8)].
    """
    _, mat = ground_layers(world)
    raster = ground_raster(world)
    pal = ground_palette(spec)
    res = raster.res
    out = []
    h, w = mat.shape
    # Run starts/ends per row.
    change = np.ones((h, w + 1), dtype=bool)
    change[:, 1:w] = mat[:, 1:] != mat[:, :-1]
    for m in np.unique(mat):
        quads = []
        for r in range(h):
            edges = np.flatnonzero(change[r])
            starts, ends = edges[:-1], edges[1:]
            sel = mat[r, starts] == m
            for c0, c1 in zip(starts[sel], ends[sel], strict=True):
                quads.append((r, c0, c1))
        if not quads:
            continue
        q = np.array(quads, dtype=np.float64)
        x0 = raster.x0 + q[:, 0] * res
        x1 = x0 + res
        y0 = raster.y0 + q[:, 1] * res
        y1 = raster.y0 + q[:, 2] * res
        v = np.stack([np.stack([x0, y0], 1), np.stack([x1, y0], 1), np.stack([x1, y1], 1), np.stack([x0, y1], 1)], 1)
        v = np.concatenate([v.reshape(-1, 2), np.full((len(q) * 4, 1), z)], axis=1)
        base = np.arange(len(q))[:, None] * 4
        f = np.concatenate([base + [0, 1, 2], base + [0, 2, 3]], axis=0)
        out.append((f"ground/{int(m)}", v, f, np.append(pal[int(m)], 255).astype(np.uint8)))
    return out


def export_glb(world, session_name: str, path: str | Path) -> Path:
    """Write session ``session_name`` of ``world`` (meshes and ground) to ``path`` as .glb, atomically.

    glTF is y-up; the world's z-up frame is rotated so that any viewer shows it upright.
    """
    spec = world.session(session_name)
    scene = build_scene(world, session_name)
    tm = trimesh.Scene()
    to_y_up = trimesh.transformations.rotation_matrix(-np.pi / 2, [1, 0, 0])

    def add(name: str, v: np.ndarray, f: np.ndarray, rgba: np.ndarray) -> None:
        mesh = trimesh.Trimesh(vertices=v, faces=f, process=False)
        mat = trimesh.visual.material.PBRMaterial(
            name=name, baseColorFactor=rgba, metallicFactor=0.0, roughnessFactor=0.9
        )
        mesh.visual = trimesh.visual.TextureVisuals(material=mat)
        mesh.apply_transform(to_y_up)
        tm.add_geometry(mesh, geom_name=name, node_name=name)

    for name, v, f, rgba in ground_mesh(world, spec):
        add(name, v, f, rgba)
    for p in scene.parts:
        add(p.name, p.vertices.astype(np.float64), p.faces, np.round(p.rgba * 255).astype(np.uint8))
    data = trimesh.exchange.gltf.export_glb(tm)
    path = Path(path)
    atomic_write_bytes(path, data)
    return path
