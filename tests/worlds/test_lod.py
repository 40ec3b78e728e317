"""Levels of detail of the scene (worlds.lod): stand-ins, their errors, full detail unchanged."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from worlds import build_scene
from worlds.classes import BUILDING, VEGETATION
from worlds.lod import LOD_LEVELS, SUBSTITUTES, lod_place, substitute
from worlds.objects import _branch_tips, crown_pieces, tree_lod_error, tree_static_pieces
from worlds.primitives import place, segment_cylinder, unit


def _convex_distance(points: np.ndarray, mesh) -> np.ndarray:
    """Distance of points to the surface of a closed convex mesh (from its face planes, no sampling)."""
    v, f = mesh
    t = v[f]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    s = points @ n.T - np.einsum("ij,ij->i", n, t[:, 0])  # signed plane distances
    out = s.max(axis=1)
    # Outside: at least the largest plane distance (exact enough for these small deviations);
    # inside: the nearest plane.
    return np.where(out > 0, out, -out)


@pytest.mark.parametrize("kind", ["blob", "cone", "cylinder6"])
@pytest.mark.parametrize("level", [1, 2])
def test_stand_in_vertices_lie_within_the_error_of_the_full_surface(kind, level):
    r, h = 2.0, 3.0
    scale = (r, r, r) if kind == "blob" else (r, r, h)
    full = place(kind, scale, 0.0, (0.0, 0.0, 0.0))
    coarse = lod_place(kind, scale, 0.0, (0.0, 0.0, 0.0), level)
    _, _, err = substitute(kind, level)
    assert len(coarse[1]) < len(full[1])
    dist = _convex_distance(coarse[0], full)
    assert dist.max() <= err * r + 1e-6
    assert 0 < err < 0.35


def test_level_zero_and_unknown_kinds_are_unchanged():
    assert substitute("blob", 0) == ("blob", 1.0, 0.0)
    assert substitute("box", 2) == ("box", 1.0, 0.0)
    assert substitute("stick4", 2) == (None, 0.0, 2.0)  # left out: its whole width
    for kind, coarse in SUBSTITUTES.items():
        faces = [len(unit(kind)[1])] + [len(unit(c)[1]) for c in coarse if c is not None]
        assert faces == sorted(faces, reverse=True), kind


def test_tree_pieces_at_full_detail_are_the_previous_meshes(small):
    # The constructions of trees before levels of detail existed, written out.
    for t in small.layout.trees[:20]:
        pieces = tree_static_pieces(t)
        if t.kind == "evergreen":
            v, f = place("tube6", (t.trunk_radius, t.trunk_radius, t.height * 0.35), 0.0, (t.x, t.y, 0.0))
        else:
            top = t.height - t.crown_radius
            v, f = place("cylinder6", (t.trunk_radius, t.trunk_radius, top), 0.0, (t.x, t.y, 0.0))
            for (_, _, branch), tip in zip(pieces[1:], _branch_tips(t), strict=True):
                sv, sf = segment_cylinder((t.x, t.y, top * 0.65), tip, t.trunk_radius * 0.35, "stick4")
                assert np.array_equal(branch[0], sv) and np.array_equal(branch[1], sf)
        assert np.array_equal(pieces[0][2][0], v) and np.array_equal(pieces[0][2][1], f)
        for (_, _, (cv, cf)), (x, y, z, r) in zip(crown_pieces(t), _blobs(t), strict=True):
            bv, bf = place("blob", (r, r, r * 0.85), 0.0, (x, y, z))
            assert np.array_equal(cv, bv) and np.array_equal(cf, bf)


def _blobs(t):
    from worlds.objects import crown_blobs

    return crown_blobs(t) if t.kind == "deciduous" else []


# Digests of the part names (which hash the geometry) of the tiny world before levels of detail.
_TINY_BEFORE = {"SU": ("c72934a4795e4e71", "75beae46f8aa1759"), "WI": ("28c0035a7ad89169", "276e347f5a64a457")}


@pytest.mark.parametrize("session", ["SU", "WI"])
def test_full_detail_parts_are_byte_identical_to_before(tiny, session):
    scene = build_scene(tiny, session)
    veg = sorted(p.name for p in scene.parts if p.train_id == VEGETATION)
    rest = sorted(p.name for p in scene.parts if p.train_id != BUILDING)
    got = tuple(hashlib.sha256("|".join(names).encode()).hexdigest()[:16] for names in (veg, rest))
    assert got == _TINY_BEFORE[session]


def test_scene_lods_are_coarser_with_growing_errors(small_scenes):
    scene = small_scenes["SU"]
    with_lods = [p for p in scene.parts if p.lods]
    assert with_lods and all(p.train_id == VEGETATION for p in with_lods)
    for p in with_lods:
        assert len(p.lods) == LOD_LEVELS
        faces = [len(p.faces)] + [len(m.faces) for m in p.lods]
        errors = [0.0] + [m.error_m for m in p.lods]
        assert faces == sorted(faces, reverse=True) and faces[-1] < faces[0], p.name
        assert errors == sorted(errors) and errors[-1] > 0, p.name
        for m in p.lods:
            assert m.vertices.dtype == np.float32 and m.faces.dtype == np.int32
            assert not m.vertices.flags.writeable
            assert m.faces.size == 0 or m.faces.max() < len(m.vertices)
    total = sum(len(p.faces) for p in scene.parts)
    coarse = sum(len(p.lods[-1].faces) if p.lods else len(p.faces) for p in scene.parts)
    assert coarse < 0.9 * total
    assert all(p.closed == (p.train_id == BUILDING) for p in scene.parts)


def test_tree_errors_bound_the_stand_ins(small):
    for t in small.layout.trees[:10]:
        for mat in ("trunk", "conifer" if t.kind == "evergreen" else "crown"):
            assert tree_lod_error(t, 0, mat) == 0.0
            assert 0 < tree_lod_error(t, 1, mat) <= tree_lod_error(t, 2, mat) < 2.0 * max(t.crown_radius, 0.5)
        # Same number of pieces at every level (a left-out branch is an empty mesh).
        assert len({len(tree_static_pieces(t, lv)) for lv in range(LOD_LEVELS + 1)}) == 1


def test_lods_are_deterministic(small):
    a, b = build_scene(small, "AU"), build_scene(small, "AU")
    for p, q in zip(a.parts, b.parts, strict=True):
        assert p.name == q.name and len(p.lods) == len(q.lods)
        for m, n in zip(p.lods, q.lods, strict=True):
            assert m.vertices.tobytes() == n.vertices.tobytes() and m.faces.tobytes() == n.faces.tobytes()
            assert m.error_m == n.error_m
