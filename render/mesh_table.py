"""The scene's meshes as flat arrays for :mod:`render.raster`, and its view-projection matrix.

Built once when a scene loads: every drawable body's triangles, texture coordinates and face
normals, one row per body of trainId, colour and texture, and every texture in one atlas.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

__all__ = ["MeshTable", "build_mesh_table", "view_projection"]


@dataclass(frozen=True, eq=False)
class MeshTable:
    """Every drawable body's triangles as flat arrays, built once when a scene loads.

    Body ``b`` owns triangles ``start[b]:start[b + 1]``.

    Attributes:
        tris: (T, 3, 3) float64 corners, world metres.
        uvs: (T, 3, 2) float32 texture coordinates (tiles, wrapped).
        normals: (T, 3) float64 unit face normals (counter-clockwise corners seen from the front).
        light: (3,) float32 unit vector towards the scene's light.
        start: (B + 1,) int64 first triangle of each body.
        train_id: (B,) uint8 trainId of each body.
        rgb: (B, 3) float32 ``rgbaColor`` R, G, B in 0..1.
        tex_offset: (B,) int64 first texel of the body's texture in ``atlas``.
        tex_size: (B, 2) int64 texture width, height (0, 0 = untextured: white).
        atlas: (N, 3) uint8 every texture's texels, row-major, rows top-down (v = 0 at the bottom).
    """

    tris: np.ndarray
    uvs: np.ndarray
    normals: np.ndarray
    light: np.ndarray
    start: np.ndarray
    train_id: np.ndarray
    rgb: np.ndarray
    tex_offset: np.ndarray
    tex_size: np.ndarray
    atlas: np.ndarray


def build_mesh_table(bodies, light_dir: np.ndarray) -> MeshTable:
    """Pack bodies into a :class:`MeshTable`.

    Args:
        bodies: sequence of ``(arrays, part)``: a :class:`render.meshes.ShapeArrays` and the
            :class:`worlds.scene.MeshPart` it was made from (train_id, rgba, texture).
        light_dir: (3,) direction towards the light (normalized here).
    """
    light = np.asarray(light_dir, np.float64)
    light = light / np.linalg.norm(light)
    tris, uvs, normals, start = [], [], [], [0]
    tids, rgbs, offsets, sizes, atlas, seen = [], [], [], [], [], {}
    n_texels = 0
    for arr, part in bodies:
        idx = np.asarray(arr.indices, np.int64).reshape(-1, 3)
        tris.append(np.asarray(arr.vertices, np.float64)[idx])
        uvs.append(np.asarray(arr.uvs, np.float64)[idx].astype(np.float32))
        normals.append(np.asarray(arr.normals, np.float64)[idx[:, 0]])
        start.append(start[-1] + len(idx))
        tids.append(int(part.train_id))
        rgbs.append(np.asarray(part.rgba, np.float64)[:3])
        if part.texture is None:
            offsets.append(0)
            sizes.append((0, 0))
            continue
        tex = np.ascontiguousarray(part.texture, dtype=np.uint8)
        key = hashlib.sha1(tex.tobytes() + str(tex.shape).encode()).hexdigest()
        if key not in seen:
            seen[key] = n_texels
            atlas.append(tex.reshape(-1, 3))
            n_texels += tex.shape[0] * tex.shape[1]
        offsets.append(seen[key])
        sizes.append((tex.shape[1], tex.shape[0]))
    nrm = np.concatenate(normals) if normals else np.zeros((0, 3))
    return MeshTable(
        tris=np.ascontiguousarray(np.concatenate(tris) if tris else np.zeros((0, 3, 3))),
        uvs=np.ascontiguousarray(np.concatenate(uvs) if uvs else np.zeros((0, 3, 2), np.float32)),
        normals=np.ascontiguousarray(nrm),
        light=light.astype(np.float32),
        start=np.array(start, np.int64),
        train_id=np.array(tids, np.uint8),
        rgb=np.array(rgbs, np.float64).reshape(-1, 3).astype(np.float32),
        tex_offset=np.array(offsets, np.int64),
        tex_size=np.array(sizes, np.int64).reshape(-1, 2),
        atlas=np.ascontiguousarray(np.concatenate(atlas) if atlas else np.zeros((1, 3), np.uint8)),
    )


def view_projection(projection: list[float], view: list[float], dtype=np.float64) -> np.ndarray:
    """(4, 4) ``P @ V`` in ``dtype`` from pybullet's column-major projection and view matrices
    (which it hands TinyRenderer as float32)."""
    p = np.asarray(projection, np.float32).astype(dtype).reshape(4, 4).T
    v = np.asarray(view, np.float32).astype(dtype).reshape(4, 4).T
    m = p[:, 3:] * v[3:, :]
    for k in (2, 1, 0):  # TinyRenderer's dot products run from the last term
        m = m + p[:, k : k + 1] * v[k : k + 1, :]
    return m
