"""Levels of detail: coarser stand-ins of the high-triangle primitives, and their geometric error.

Trees are most of a campus scene's triangles (5 blobs of 32 faces per crown, 10-sided
cones). Level 1 and 2 replace each primitive kind by a coarser one (:data:`SUBSTITUTES`),
scaled to stay as close to the full-detail surface as it can; the largest radial deviation
left, as a fraction of the piece's radius, is the substitute's error factor. A part's
:class:`~worlds.scene.MeshLod` carries its error in metres, so a renderer picks a level by
how many pixels that error spans at the camera's distance (:mod:`render.renderer`).

Example:
    >>> kind, scale, err = substitute("blob", 2)
    >>> kind, 1.0 < scale < 1.5, 0.0 < err < 0.35
    ('octa', True, True)
"""

from __future__ import annotations

from functools import cache

import numpy as np

from worlds.primitives import Mesh, drop_ground_faces, merge, place, unit
from worlds.scene import MeshLod

__all__ = ["LOD_LEVELS", "SUBSTITUTES", "substitute", "lod_place", "group_lods", "EMPTY_MESH"]

#: Coarse levels beyond full detail (level 0).
LOD_LEVELS = 2

#: Full-detail kind -> its stand-in at levels 1, 2 (None: the piece is left out at that level).
SUBSTITUTES: dict[str, tuple[str | None, ...]] = {
    "blob": ("ico", "octa"),
    "cone": ("cone6", "cone4"),
    "cylinder6": ("cylinder4", "cylinder4"),
    "tube6": ("tube4", "tube4"),
    "stick4": ("stick4", None),
}
# Kinds fitted in 3-D (scaled on every axis); the others are prisms and cones, fitted in their base plane.
_ROUND = {"blob", "ico", "octa"}
# Closed stand-ins of open kinds, for the radial function only.
_CLOSED = {"tube6": "cylinder6", "tube4": "cylinder4", "stick4": "cylinder4"}

EMPTY_MESH: Mesh = (np.zeros((0, 3)), np.zeros((0, 3), np.int64))


def _directions(kind: str) -> np.ndarray:
    if kind in _ROUND:  # Fibonacci sphere
        n = 2000
        i = np.arange(n) + 0.5
        z = 1 - 2 * i / n
        a = np.pi * (1 + 5**0.5) * i
        r = np.sqrt(1 - z * z)
        return np.column_stack([r * np.cos(a), r * np.sin(a), z])
    a = np.linspace(0, 2 * np.pi, 1440, endpoint=False)
    return np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])


def _radial(kind: str, dirs: np.ndarray) -> np.ndarray:
    """(D,) distance from the unit kind's axis point to its surface along each direction (convex kinds)."""
    v, f = unit(_CLOSED.get(kind, kind))
    centre = np.zeros(3) if kind in _ROUND else np.array([0.0, 0.0, 1e-6])  # prisms and cones: on the base plane
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    d = np.einsum("ij,ij->i", n, t[:, 0] - centre)  # plane offsets, > 0 for a convex kind around centre
    cos = dirs @ n.T
    with np.errstate(divide="ignore"):
        dist = np.where(cos > 1e-9, d[None, :] / cos, np.inf)
    return dist.min(axis=1)


@cache
def substitute(kind: str, level: int) -> tuple[str | None, float, float]:
    """The stand-in of primitive ``kind`` at ``level``: (kind or None, scale, error factor).

    ``scale`` multiplies the piece's lateral radius (every axis for round kinds); the error
    factor times that radius bounds the radial deviation from the full-detail piece, metres.
    Level 0, and kinds without stand-ins, give (kind, 1.0, 0.0). A left-out piece's error
    is its full width (factor 2).
    """
    if level == 0 or kind not in SUBSTITUTES:
        return kind, 1.0, 0.0
    coarse = SUBSTITUTES[kind][min(level, LOD_LEVELS) - 1]
    if coarse is None:
        return None, 0.0, 2.0
    if coarse == kind:
        return kind, 1.0, 0.0
    dirs = _directions(kind)
    ref, cur = _radial(kind, dirs), _radial(coarse, dirs)
    scales = np.linspace(0.9, 1.5, 601)
    errs = np.abs(scales[:, None] * cur[None, :] - ref[None, :]).max(axis=1)
    k = int(np.argmin(errs))
    return coarse, float(scales[k]), float(errs[k])


def lod_place(kind: str, scale, yaw: float, at, level: int) -> Mesh:
    """:func:`worlds.primitives.place` of ``kind``'s stand-in at ``level`` (an empty mesh if left out)."""
    coarse, k, _ = substitute(kind, level)
    if coarse is None:
        return EMPTY_MESH
    sx, sy, sz = (float(s) for s in scale)
    return place(coarse, (sx * k, sy * k, sz * k if kind in _ROUND else sz), yaw, at)


def group_lods(keys: list, levels: list[dict[int, tuple[Mesh, float]]]) -> dict:
    """Coarse meshes of every group that holds a piece with a stand-in.

    Args:
        keys: per full-detail piece, its group key (:func:`worlds.scene_build.group_pieces`) and mesh,
            as (key, mesh) pairs, in piece order.
        levels: per coarse level, piece index -> (stand-in mesh, error metres); pieces not in it
            keep their full-detail mesh.

    Returns:
        key -> tuple of :class:`~worlds.scene.MeshLod` (levels 1..), vertices float32 and faces
        int32, read-only, ground-facing bottoms dropped; error = the group's largest.
    """
    touched = {keys[i][0] for lv in levels for i in lv}
    members: dict = {}
    for i, (key, _) in enumerate(keys):
        if key in touched:
            members.setdefault(key, []).append(i)
    out = {}
    for key in sorted(members):
        lods = []
        for lv in levels:
            meshes, err = [], 0.0
            for i in members[key]:
                if i in lv:
                    mesh, e = lv[i]
                    err = max(err, e)
                else:
                    mesh = keys[i][1]
                if len(mesh[1]):
                    meshes.append(mesh)
            v, f = merge(meshes)
            f = drop_ground_faces(v, f)
            v.setflags(write=False)
            f.setflags(write=False)
            lods.append(MeshLod(v, f, err))
        out[key] = tuple(lods)
    return out
