"""Building footprints as one closed solid each: walls and roof, no internal or coincident faces.

A footprint is a union of rectangles ``(cx, cy, half_u, half_v, yaw)`` that share one
yaw (L-shapes and courtyards overlap or abut). In the building frame (u along the
first rectangle's yaw, v across) the union is rectilinear, so the grid of its unique
edge coordinates cuts it into exact cells. The solid is a stack of layers of cells:
walls (the union, z in [0, height]) and, for a flat roof, a slab (the union grown by
the overhang, z in [height, height + thickness]). Its surface is every cell face
between a filled and an empty cell, so no face lies inside the solid or on another
face, and every edge is shared by exactly two faces (watertight; the bottom at z = 0
faces down and is dropped later with the other ground faces). A gabled roof sits on a
single rectangle's walls, its slopes and gable ends closing their open top.

Example:
    >>> walls, roof = building_solid([(1.0, 0.5, 1.0, 0.5, 0.0), (0.5, 1.5, 0.5, 0.5, 0.0)], 3.0, "flat", 0.4, 0.0)
    >>> len(walls[1]), len(roof[1])  # 8 wall edges x 2 + bottom 3 x 2; slab sides 16 + top 6
    (22, 22)
"""

from __future__ import annotations

import numpy as np

from worlds.primitives import Mesh, gable

__all__ = ["building_solid", "footprint_grid", "SNAP_M"]

#: Edge coordinates closer than this are one grid line (layouts round rectangles to mm).
SNAP_M = 5e-3


def _snap(values: np.ndarray) -> np.ndarray:
    """Sorted unique grid coordinates of ``values``, clusters closer than :data:`SNAP_M` merged to their mean."""
    s = np.sort(values)
    breaks = np.flatnonzero(np.diff(s) > SNAP_M) + 1
    return np.array([g.mean() for g in np.split(s, breaks)])


def _frame(rects) -> tuple[np.ndarray, float, np.ndarray]:
    """(origin (2,), yaw, local bounds (R, 4) u0, u1, v0, v1) of a footprint's rectangles."""
    r = np.asarray(rects, dtype=np.float64).reshape(-1, 5)
    if len(r) == 0:
        raise ValueError("building footprint: no rectangles")
    yaw = float(r[0, 4])
    dyaw = (r[:, 4] - yaw + np.pi) % (2 * np.pi) - np.pi
    if np.abs(dyaw).max() > 1e-6:
        raise ValueError(f"building footprint: rectangles of one building must share one yaw, got {r[:, 4].tolist()}")
    origin = r[0, :2].copy()
    c, s = np.cos(yaw), np.sin(yaw)
    d = r[:, :2] - origin
    u, v = d[:, 0] * c + d[:, 1] * s, -d[:, 0] * s + d[:, 1] * c
    return origin, yaw, np.column_stack([u - r[:, 2], u + r[:, 2], v - r[:, 3], v + r[:, 3]])


def footprint_grid(rects, grow: tuple[float, ...] = (0.0,)) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """The footprint's cell grid in the building frame, and which cells each grown union fills.

    Args:
        rects: (R, 5) rows (cx, cy, half_u, half_v, yaw), world metres / radians, one yaw.
        grow: margins, metres: one mask per margin, of the union of the rectangles grown by it
            (a square margin distributes over the union, so this is the grown union).

    Returns:
        (us (NU,), vs (NV,), masks): grid lines in the building frame (metres from the first
        rectangle's centre) and, per margin, a (NU - 1, NV - 1) bool mask of filled cells.
    """
    _, _, b = _frame(rects)
    bounds = [b + np.array([-g, g, -g, g]) for g in grow]
    us = _snap(np.concatenate([x[:, :2].ravel() for x in bounds]))
    vs = _snap(np.concatenate([x[:, 2:].ravel() for x in bounds]))
    cu, cv = (us[:-1] + us[1:]) / 2, (vs[:-1] + vs[1:]) / 2
    masks = []
    for x in bounds:
        inside = (
            (cu[None, :, None] > x[:, 0, None, None])
            & (cu[None, :, None] < x[:, 1, None, None])
            & (cv[None, None, :] > x[:, 2, None, None])
            & (cv[None, None, :] < x[:, 3, None, None])
        )
        masks.append(inside.any(axis=0))
    return us, vs, masks


def _layer_faces(masks: list[np.ndarray], nu: int, nv: int) -> list[list[tuple[int, int, int, int]]]:
    """Quads (grid-vertex ids, counter-clockwise from outside) per layer of a stack of cell masks.

    Layer k spans grid levels k..k+1; vertex id = (k * nu + i) * nv + j for grid point (us[i], vs[j], level k).
    """

    def vid(k: int, i: int, j: int) -> int:
        return (k * nu + i) * nv + j

    n = len(masks)
    out: list[list[tuple[int, int, int, int]]] = []
    for k, m in enumerate(masks):
        pad = np.pad(m, 1)  # cell (i, j) of m is pad[i + 1, j + 1]
        below = masks[k - 1] if k > 0 else np.zeros_like(m)
        above = masks[k + 1] if k + 1 < n else np.zeros_like(m)
        quads = []
        for i, j in zip(*np.nonzero(m & ~above), strict=True):
            quads.append((vid(k + 1, i, j), vid(k + 1, i + 1, j), vid(k + 1, i + 1, j + 1), vid(k + 1, i, j + 1)))
        for i, j in zip(*np.nonzero(m & ~below), strict=True):
            quads.append((vid(k, i, j), vid(k, i, j + 1), vid(k, i + 1, j + 1), vid(k, i + 1, j)))
        # Walls between a filled cell and an empty neighbour, facing the empty one.
        for i, j in zip(*np.nonzero(m & ~pad[2:, 1:-1]), strict=True):  # +u side, at us[i + 1]
            quads.append((vid(k, i + 1, j), vid(k, i + 1, j + 1), vid(k + 1, i + 1, j + 1), vid(k + 1, i + 1, j)))
        for i, j in zip(*np.nonzero(m & ~pad[:-2, 1:-1]), strict=True):  # -u side, at us[i]
            quads.append((vid(k, i, j + 1), vid(k, i, j), vid(k + 1, i, j), vid(k + 1, i, j + 1)))
        for i, j in zip(*np.nonzero(m & ~pad[1:-1, 2:]), strict=True):  # +v side, at vs[j + 1]
            quads.append((vid(k, i + 1, j + 1), vid(k, i, j + 1), vid(k + 1, i, j + 1), vid(k + 1, i + 1, j + 1)))
        for i, j in zip(*np.nonzero(m & ~pad[1:-1, :-2]), strict=True):  # -v side, at vs[j]
            quads.append((vid(k, i, j), vid(k, i + 1, j), vid(k + 1, i + 1, j), vid(k + 1, i, j)))
        out.append(quads)
    return out


def _mesh(quads, us, vs, levels, origin, yaw) -> Mesh:
    """World-frame mesh of grid quads (each split in two triangles), unused grid vertices dropped."""
    if not quads:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    q = np.array(quads, dtype=np.int64)
    tri = np.vstack([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])
    tri = tri.reshape(2, -1, 3).transpose(1, 0, 2).reshape(-1, 3)  # quad by quad
    ids, faces = np.unique(tri, return_inverse=True)
    nu, nv = len(us), len(vs)
    k, rest = np.divmod(ids, nu * nv)
    i, j = np.divmod(rest, nv)
    c, s = np.cos(yaw), np.sin(yaw)
    u, v = us[i], vs[j]
    verts = np.column_stack([origin[0] + u * c - v * s, origin[1] + u * s + v * c, np.asarray(levels)[k]])
    return verts, faces.reshape(-1, 3).astype(np.int64)


def building_solid(rects, height: float, roof: str, roof_height: float, overhang: float = 0.15) -> tuple[Mesh, Mesh]:
    """Walls and roof of one building, together one closed surface.

    Args:
        rects: (R, 5) rows (cx, cy, half_u, half_v, yaw) of the footprint, world metres, one yaw.
        height: wall height, metres.
        roof: ``"flat"`` (a slab of ``roof_height`` overhanging the walls by ``overhang``) or
            ``"gabled"`` (ridge ``roof_height`` above the walls, along the longer side; one rectangle).
        roof_height: slab thickness or ridge rise, metres.
        overhang: slab overhang, metres (flat roofs).

    Returns:
        (walls, roof) meshes, world metres; faces counter-clockwise seen from outside. The walls
        include the bottom at z = 0 (facing down).

    Raises:
        ValueError: no rectangles, rectangles of different yaws, or an unknown roof.
    """
    origin, yaw, _ = _frame(rects)
    if roof == "flat":
        us, vs, masks = footprint_grid(rects, (0.0, overhang))
        levels = (0.0, height, height + roof_height)
        wall_q, roof_q = _layer_faces(masks, len(us), len(vs))
        return _mesh(wall_q, us, vs, levels, origin, yaw), _mesh(roof_q, us, vs, levels, origin, yaw)
    if roof != "gabled":
        raise ValueError(f"building roof: expected 'flat' or 'gabled', got {roof!r}")
    us, vs, masks = footprint_grid(rects)
    wall_q = _layer_faces(masks, len(us), len(vs))[0]
    r = np.asarray(rects, dtype=np.float64).reshape(-1, 5)
    if len(r) == 1:
        # The gable closes the walls' top: drop the top quads (they face up at z = height).
        top = {(q[0], q[1], q[2], q[3]) for q in _layer_faces(masks, len(us), len(vs))[0][: int(masks[0].sum())]}
        wall_q = [q for q in wall_q if q not in top]
    roofs = []
    for cx, cy, ha, hb, ry in r:
        along = ha >= hb
        roofs.append(
            gable(
                cx, cy, ha if along else hb, hb if along else ha, ry if along else ry + np.pi / 2, height, roof_height
            )
        )
    rv = np.vstack([m[0] for m in roofs])
    rf = np.vstack([m[1] + 6 * n for n, m in enumerate(roofs)])
    return _mesh(wall_q, us, vs, (0.0, height), origin, yaw), (rv, rf)
