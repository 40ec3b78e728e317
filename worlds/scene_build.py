"""Assemble a session's :class:`~worlds.scene.Scene`: merged meshes, ground map, sky and sun.

Meshes of one (trainId, material) inside one ``config.mesh_tile`` square are
merged into a single :class:`~worlds.scene.MeshPart`, keeping the part count
modest for renderers with per-body overhead. Faces on the ground plane that
face down (box bottoms, mound bases) are dropped: no viewpoint above the ground
sees them, and TinyRenderer pays for every triangle. Part names are
``"<class>/<material>/<tile>/<digest>"``; the digest hashes the geometry, so a name
is a safe mesh-cache key across sessions. :func:`mesh_parts` is that grouping for
any list of pieces (the stress occluders of :mod:`worlds.occluders` use it too).
"""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from worlds.appearance import light_dir, material_look, session_lighting, sky_panorama, sky_rgb
from worlds.classes import BUILDING, CLASS_NAMES
from worlds.ground import ground_map
from worlds.lod import LOD_LEVELS, group_lods
from worlds.objects import (
    Piece,
    barrier_pieces,
    bench_pieces,
    building_pieces,
    pole_pieces,
    sign_pieces,
    tree_lod_error,
    tree_static_pieces,
)
from worlds.primitives import drop_ground_faces, merge
from worlds.scene import MeshPart, Scene

__all__ = ["build_scene", "static_pieces", "group_pieces", "mesh_parts"]


def static_pieces(world) -> list[Piece]:
    """Pieces of everything in the layout except deciduous crowns (which depend on the session)."""
    lay = world.layout
    out: list[Piece] = []
    for t in lay.trees:
        out += tree_static_pieces(t)
    for b in lay.buildings:
        out += building_pieces(b)
    for p in lay.poles:
        out += pole_pieces(p)
    for s in lay.signs:
        out += sign_pieces(s)
    for w in lay.walls + lay.fences:
        out += barrier_pieces(w)
    for b in lay.benches:
        out += bench_pieces(b)
    return out


_Merged = dict[tuple[int, str, int, int], tuple[str, np.ndarray, np.ndarray]]
_STATIC_CACHE: dict[tuple, _Merged] = {}


def _key(mat: str, tid: int, mesh, tile: float) -> tuple[int, str, int, int]:
    c = mesh[0][0]  # tile of the first vertex: cheap and deterministic
    return (tid, mat, int(c[0] // tile), int(c[1] // tile))


def _lods(merged: _Merged, full: list[Piece], coarse: list[list[tuple[Piece, float]]], tile: float) -> dict:
    """Part name -> its :class:`~worlds.scene.MeshLod` levels, for the groups of ``full`` with stand-ins.

    ``coarse[level - 1]`` holds (stand-in piece, error) for the first pieces of ``full``, in order.
    """
    keys = [(_key(m, t, mesh, tile), mesh) for m, t, mesh in full]
    levels = [{i: (p[2], e) for i, (p, e) in enumerate(lv)} for lv in coarse]
    return {merged[k][0]: lods for k, lods in group_lods(keys, levels).items()}


def group_pieces(pieces: list[Piece], tile: float, prefix: str = "") -> _Merged:
    """Merge pieces per (trainId, material, tile), ground-facing bottoms dropped.

    Args:
        pieces: (material, trainId, mesh) pieces, world metres.
        tile: side of the square tiles, metres; a piece's tile is that of its first vertex.
        prefix: prepended to every part name (e.g. ``"occluder/"``).

    Returns:
        (trainId, material, i, j) -> (name, (V, 3) float32 vertices, (F, 3) int32 faces), sorted
        by key; the arrays are read-only.
    """
    groups: dict[tuple[int, str, int, int], list] = {}
    for mat, tid, mesh in pieces:
        groups.setdefault(_key(mat, tid, mesh, tile), []).append(mesh)
    out: _Merged = {}
    for key in sorted(groups):
        tid, mat, i, j = key
        v, f = merge(groups[key])
        f = drop_ground_faces(v, f)
        # Read-only: static parts share these arrays across sessions (see _static_groups).
        v.setflags(write=False)
        f.setflags(write=False)
        digest = hashlib.blake2b(v.tobytes() + f.tobytes(), digest_size=6).hexdigest()
        out[key] = (f"{prefix}{CLASS_NAMES[tid].replace(' ', '_')}/{mat}/{i}_{j}/{digest}", v, f)
    return out


def _static_groups(world) -> tuple[_Merged, dict]:
    key = (world.seed, world.config, hash(world.layout))
    if key not in _STATIC_CACHE:
        if len(_STATIC_CACHE) > 4:
            _STATIC_CACHE.clear()
        full, tile = static_pieces(world), world.config.mesh_tile
        merged = group_pieces(full, tile)
        # Trees come first in static_pieces: their stand-ins line up with its first pieces.
        coarse = [
            [(p, tree_lod_error(t, lv, p[0])) for t in world.layout.trees for p in tree_static_pieces(t, lv)]
            for lv in range(1, LOD_LEVELS + 1)
        ]
        _STATIC_CACHE[key] = (merged, _lods(merged, full, coarse, tile))
    return _STATIC_CACHE[key]


def _parts(merged: _Merged, spec) -> list[MeshPart]:
    # Arrays are shared between sessions' parts; MeshPart is frozen and nothing writes to them.
    return [MeshPart(name, key[0], v, f, *material_look(key[1], spec)) for key, (name, v, f) in merged.items()]


def mesh_parts(pieces: list[Piece], tile: float, spec, prefix: str = "") -> list[MeshPart]:
    """One :class:`~worlds.scene.MeshPart` per (trainId, material, tile) of ``pieces``, coloured for
    session ``spec``, in key order (see :func:`group_pieces`)."""
    return _parts(group_pieces(pieces, tile, prefix), spec)


def _crown_lods(world, spec, level: int) -> list[tuple[Piece, float]]:
    """Stand-ins of the session's crown pieces at ``level``, with each tree's error, in piece order."""
    from worlds.seasonal import tree_season_pieces

    per_tree = tree_season_pieces(world, spec, lod=level, per_tree=True)
    return [(p, tree_lod_error(t, level, p[0])) for t, ps in zip(world.layout.trees, per_tree, strict=True) for p in ps]


def build_scene(world, session_name: str) -> Scene:
    """Everything visible in session ``session_name``.

    Args:
        world: the world.
        session_name: one of ``world.session_names``.

    Returns:
        The :class:`~worlds.scene.Scene`: static layout meshes, the session's tree
        crowns, seasonal geometry and dynamic objects, the ground raster, sky and sun.
    """
    from worlds.dynamic import dynamic_pieces
    from worlds.seasonal import seasonal_pieces, tree_season_pieces

    spec = world.session(session_name)
    crowns, tile = tree_season_pieces(world, spec), world.config.mesh_tile
    pieces = crowns + seasonal_pieces(world, spec) + dynamic_pieces(world, spec)
    static, lods = _static_groups(world)
    merged = group_pieces(pieces, tile)
    coarse = [_crown_lods(world, spec, lv) for lv in range(1, LOD_LEVELS + 1)]
    lods = {**lods, **_lods(merged, pieces, coarse, tile)}
    parts = _parts(static, spec) + _parts(merged, spec)
    parts = [dataclasses.replace(p, lods=lods[p.name]) if p.name in lods else p for p in parts]
    # Building solids are closed (worlds.extrude): a renderer may skip their back faces.
    parts = [dataclasses.replace(p, closed=True) if p.train_id == BUILDING else p for p in parts]
    parts.sort(key=lambda p: p.name)
    look = (session_lighting(spec), sky_panorama(spec))
    return Scene(tuple(parts), ground_map(world, spec), sky_rgb(spec), light_dir(spec), *look)
