"""Meshes of the static objects, as (material, trainId, mesh) pieces.

Materials are names (``"roof"``, ``"crown"``, ...) that :mod:`worlds.appearance`
colours per season. Deciduous crowns are clusters of low-poly blobs; a
session's ``foliage`` fraction decides how many blobs each tree keeps, so the
crown volume (and its vegetation pixels) shrinks from summer to winter while the
trunk and branches stay.
"""

from __future__ import annotations

import numpy as np

from worlds.classes import (
    BENCH,
    BUILDING,
    FENCE,
    POLE,
    TRAFFIC_LIGHT,
    TRAFFIC_SIGN,
    VEGETATION,
    WALL,
)
from worlds.extrude import building_solid
from worlds.layout import Barrier, Bench, Building, Pole, Sign, Tree
from worlds.lod import EMPTY_MESH, lod_place, substitute
from worlds.primitives import Mesh, place, segment_cylinder

__all__ = [
    "Piece",
    "building_pieces",
    "tree_pieces",
    "tree_static_pieces",
    "crown_pieces",
    "crown_blobs",
    "tree_lod_error",
    "pole_pieces",
    "sign_pieces",
    "barrier_pieces",
    "bench_pieces",
]

#: (material, trainId, mesh)
Piece = tuple[str, int, Mesh]

#: How far a flat roof's slab overhangs the walls, metres.
ROOF_OVERHANG_M = 0.15


def building_pieces(b: Building) -> list[Piece]:
    """Walls and roof of a building: one closed solid over the union of its rectangles.

    See :func:`worlds.extrude.building_solid`: no wall inside the building, no two faces on top
    of each other (overlapping rectangles used to draw their shared walls and slabs twice).
    """
    walls, roof = building_solid(b.rects, b.height, b.roof, b.roof_height, ROOF_OVERHANG_M)
    return [(f"wall{b.material}", BUILDING, walls), ("roof", BUILDING, roof)]


def _branch_tips(t: Tree) -> np.ndarray:
    """(4, 3) float64 tips of a deciduous tree's branches, fixed by its ``shape_seed``."""
    rng = np.random.default_rng(t.shape_seed + 1)
    top = t.height - t.crown_radius
    ang = rng.uniform(0, 2 * np.pi) + np.arange(4) * np.pi / 2
    lift = rng.uniform(0.1, 0.6, size=4)
    return np.column_stack(
        [
            t.x + np.cos(ang) * t.crown_radius * 0.8,
            t.y + np.sin(ang) * t.crown_radius * 0.8,
            top + t.crown_radius * lift,
        ]
    )


def crown_blobs(t: Tree) -> np.ndarray:
    """(5, 4) float64 blobs (x, y, z, radius) of a deciduous crown at full foliage.

    A central blob over the trunk and one blob over each of the four branch tips,
    the latter sized by the tree's ``shape_seed`` (a layout draw), so the layout is
    the same in every session. Five large low-poly blobs (32 faces each) replace
    many small round ones: a TinyRenderer frame costs per triangle as well as per
    pixel, and overlapping blobs draw the same pixels repeatedly.
    """
    rng = np.random.default_rng(t.shape_seed)
    r = t.crown_radius
    zc = t.height - r
    blobs = [(t.x, t.y, zc + 0.1 * r, 0.8 * r)]
    for tip in _branch_tips(t):
        # Centred a little inside the tip, towards the trunk axis, so the tip stays covered.
        d = (tip[:2] - (t.x, t.y)) * 0.7
        blobs.append((t.x + d[0], t.y + d[1], tip[2] - 0.05 * r, r * rng.uniform(0.5, 0.62)))
    return np.array(blobs)


def tree_pieces(t: Tree, keep: np.ndarray | None = None, crown_material: str = "crown") -> list[Piece]:
    """Trunk, branches and the crown blobs selected by ``keep`` ((K,) bool; None = all)."""
    return tree_static_pieces(t) + crown_pieces(t, keep, crown_material)


def crown_pieces(t: Tree, keep: np.ndarray | None = None, crown_material: str = "crown", lod: int = 0) -> list[Piece]:
    """The deciduous crown blobs selected by ``keep`` ((K,) bool; None = all); nothing for evergreens.

    Each blob is a low-poly ellipsoid (``"blob"``, 32 faces), flattened to 0.85 of
    its radius in height; ``lod`` > 0 gives its coarser stand-in (:mod:`worlds.lod`),
    one piece per blob at every level.
    """
    if t.kind == "evergreen":
        return []
    return [
        (crown_material, VEGETATION, lod_place("blob", (r, r, r * 0.85), 0.0, (x, y, z), lod))
        for i, (x, y, z, r) in enumerate(crown_blobs(t))
        if keep is None or keep[i]
    ]


def tree_static_pieces(t: Tree, lod: int = 0) -> list[Piece]:
    """What a tree keeps all year: trunk and branches, or an evergreen's cones.

    An evergreen's trunk is an open tube (its top is inside the lowest cone, its
    foot on the ground); branches are square sticks whose foot lies inside the
    trunk. Bottoms on the ground are dropped later (:mod:`worlds.scene_build`).
    ``lod`` > 0 gives the coarser stand-ins (:mod:`worlds.lod`): the same pieces in the
    same order, a left-out one as an empty mesh.
    """
    out: list[Piece] = []
    if t.kind == "evergreen":
        scale = (t.trunk_radius, t.trunk_radius, t.height * 0.35)
        out.append(("trunk", VEGETATION, lod_place("tube6", scale, 0.0, (t.x, t.y, 0.0), lod)))
        z, r = t.height * 0.25, t.crown_radius
        for i, (hf, rf) in enumerate(((0.45, 1.0), (0.35, 0.75), (0.3, 0.5))):
            h = t.height * hf * 1.15
            out.append(("conifer", VEGETATION, lod_place("cone", (r * rf, r * rf, h), i * 0.5, (t.x, t.y, z), lod)))
            z += t.height * hf * 0.75
        return out
    top = t.height - t.crown_radius
    scale = (t.trunk_radius, t.trunk_radius, top)
    out.append(("trunk", VEGETATION, lod_place("cylinder6", scale, 0.0, (t.x, t.y, 0.0), lod)))
    base = np.array([t.x, t.y, top * 0.65])
    stick = substitute("stick4", lod)[0]
    for tip in _branch_tips(t):
        mesh = EMPTY_MESH if stick is None else segment_cylinder(base, tip, t.trunk_radius * 0.35, stick)
        out.append(("trunk", VEGETATION, mesh))
    return out


def tree_lod_error(t: Tree, lod: int, material: str) -> float:
    """Largest distance, metres, between the tree's ``material`` pieces at ``lod`` and at full detail.

    ``material`` is ``"trunk"`` (trunk and branches), ``"conifer"`` or a crown material.
    """
    if lod == 0:
        return 0.0
    if material == "trunk":
        if t.kind == "evergreen":
            return substitute("tube6", lod)[2] * t.trunk_radius
        return max(substitute("cylinder6", lod)[2], substitute("stick4", lod)[2] * 0.35) * t.trunk_radius
    if material == "conifer":
        return substitute("cone", lod)[2] * t.crown_radius
    return substitute("blob", lod)[2] * float(crown_blobs(t)[:, 3].max())


def pole_pieces(p: Pole) -> list[Piece]:
    out: list[Piece] = []
    mat = "metal" if p.kind == "street_light" else "wood"
    out.append(
        (
            mat,
            POLE,
            place(
                "cylinder6" if p.kind == "street_light" else "cylinder",
                (p.radius, p.radius, p.height),
                0.0,
                (p.x, p.y, 0.0),
            ),
        )
    )
    d = np.array([np.cos(p.yaw), np.sin(p.yaw)])
    if p.kind == "street_light":
        tip = np.array([p.x, p.y]) + d * 1.6
        out.append(
            ("metal", POLE, segment_cylinder((p.x, p.y, p.height - 0.1), (tip[0], tip[1], p.height + 0.15), 0.05))
        )
        out.append(("lamp", POLE, place("box", (0.6, 0.3, 0.15), p.yaw, (tip[0], tip[1], p.height))))
    else:
        out.append(("wood", POLE, place("box", (0.12, 2.0, 0.12), p.yaw, (p.x, p.y, p.height - 0.8))))
    return out


def sign_pieces(s: Sign) -> list[Piece]:
    out: list[Piece] = [("metal", POLE, place("cylinder6", (0.05, 0.05, s.height), 0.0, (s.x, s.y, 0.0)))]
    face = np.array([np.cos(s.yaw), np.sin(s.yaw)]) * 0.08
    cx, cy = s.x + face[0], s.y + face[1]
    if s.kind == "traffic_light":
        out.append(("tl_head", TRAFFIC_LIGHT, place("box", (0.3, 0.35, 1.0), s.yaw, (cx, cy, s.height - 1.0))))
    elif s.kind == "stop":
        out.append(
            (
                "sign_red",
                TRAFFIC_SIGN,
                place("octagon", (0.04, s.size / 2, s.size / 2), s.yaw, (cx, cy, s.height - s.size / 2)),
            )
        )
    else:
        mat = {"yield": "sign_white", "speed": "sign_white", "info": "sign_blue"}[s.kind]
        out.append(
            (
                mat,
                TRAFFIC_SIGN,
                place(
                    "box",
                    (0.04, s.size, s.size * (0.7 if s.kind == "info" else 1.0)),
                    s.yaw,
                    (cx, cy, s.height - s.size),
                ),
            )
        )
    return out


def barrier_pieces(b: Barrier) -> list[Piece]:
    out: list[Piece] = []
    pts = np.asarray(b.points)
    tid = WALL if b.kind == "wall" else FENCE
    mat = "wall" if b.kind == "wall" else "fence"
    for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:], strict=True):
        length = float(np.hypot(bx - ax, by - ay))
        yaw = float(np.arctan2(by - ay, bx - ax))
        mid = ((ax + bx) / 2, (ay + by) / 2, 0.0)
        if b.kind == "wall":
            out.append((mat, tid, place("box", (length + 0.02, b.thickness, b.height), yaw, mid)))
        else:
            out.append((mat, tid, place("box", (length, b.thickness, b.height * 0.85), yaw, (mid[0], mid[1], 0.1))))
            out.append((mat, tid, place("cylinder6", (0.04, 0.04, b.height), 0.0, (ax, ay, 0.0))))
    if b.kind == "fence":
        out.append((mat, tid, place("cylinder6", (0.04, 0.04, b.height), 0.0, (pts[-1, 0], pts[-1, 1], 0.0))))
    return out


def bench_pieces(b: Bench) -> list[Piece]:
    c, s = np.cos(b.yaw), np.sin(b.yaw)
    back = (b.x - c * 0.25, b.y - s * 0.25)
    out: list[Piece] = [
        ("bench", BENCH, place("box", (0.45, b.length, 0.06), b.yaw, (b.x, b.y, 0.42))),
        ("bench", BENCH, place("box", (0.05, b.length, 0.4), b.yaw, (back[0], back[1], 0.5))),
    ]
    for k in (-1, 1):
        lx, ly = b.x - s * k * b.length * 0.4, b.y + c * k * b.length * 0.4
        out.append(("bench_leg", BENCH, place("box", (0.45, 0.06, 0.42), b.yaw, (lx, ly, 0.0))))
    return out
