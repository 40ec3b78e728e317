"""The exact top-down raster of the flat ground: carriageways, sidewalks, lawn and patches."""

from __future__ import annotations

import numpy as np

from common.seeds import factor_rng
from worlds.appearance import GROUND_MATERIALS, ground_palette
from worlds.classes import ROAD, SIDEWALK, TERRAIN
from worlds.fields import Raster, band_field, rect_mask_indices
from worlds.scene import GroundMap

__all__ = ["ground_layers", "ground_map", "ground_raster"]

_CACHE: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}


def ground_raster(world) -> Raster:
    """The raster frame of a world's ground map (covers the whole world)."""
    c = world.config
    return Raster.covering(c.size_x, c.size_y, c.ground_resolution)


def ground_layers(world) -> tuple[np.ndarray, np.ndarray]:
    """(train_id (H, W) uint8, material (H, W) uint8 index into GROUND_MATERIALS) of the ground.

    Session independent; cached per world layout.
    """
    key = (world.seed, world.config, hash(world.layout))
    if key in _CACHE:
        return _CACHE[key]
    lay = world.layout
    raster = ground_raster(world)
    roads = [(np.asarray(r.points), r.width / 2) for r in lay.roads]
    ends = [(n.x, n.y, n.turn_radius) for n in lay.nodes if n.kind == "dead_end"]
    sw = max((r.sidewalk_width for r in lay.roads), default=0.0)
    kerb = band_field(raster, roads, ends, cutoff=1.0)
    outer = band_field(
        raster,
        [(np.asarray(r.points), r.width / 2 + r.sidewalk_width) for r in lay.roads],
        [(x, y, r + sw) for x, y, r in ends],
        cutoff=1.0,
    )
    paths = band_field(raster, [(np.asarray(p.points), p.width / 2) for p in lay.sidewalks], cutoff=1.0)
    mat = np.full(raster.shape, GROUND_MATERIALS.index("grass"), dtype=np.uint8)
    for p in lay.terrain_patches:
        rs, cs, m = _ellipse(raster, p)
        mat[rs, cs][m] = GROUND_MATERIALS.index(p.material)
    tid = np.full(raster.shape, TERRAIN, dtype=np.uint8)
    paved = (outer <= 0) | (paths <= 0)
    tid[paved] = SIDEWALK
    mat[paved] = GROUND_MATERIALS.index("concrete")
    tid[kerb <= 0] = ROAD
    mat[kerb <= 0] = GROUND_MATERIALS.index("asphalt")
    _paint_centre_lines(raster, lay, mat, tid)
    if len(_CACHE) > 4:
        _CACHE.clear()
    _CACHE[key] = (tid, mat)
    return tid, mat


def _paint_centre_lines(
    raster: Raster, lay, mat: np.ndarray, tid: np.ndarray, half: float = 0.075, dash: float = 3.0, gap: float = 3.0
) -> None:
    """Dashed centre lines (RGB only: the cells stay road) on streets, stopping short of junctions."""
    clear = max((r.width / 2 + r.sidewalk_width for r in lay.roads), default=0.0) + 1.0
    code = GROUND_MATERIALS.index("marking")
    for road in lay.roads:
        if road.kind == "dead_end":
            continue
        pts = np.asarray(road.points)
        seg = np.hypot(*np.diff(pts, axis=0).T)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        total = cum[-1]
        for k in range(len(seg)):
            (ax, ay), (bx, by) = pts[k], pts[k + 1]
            rs, cs, xs, ys = raster.window(min(ax, bx) - 1, max(ax, bx) + 1, min(ay, by) - 1, max(ay, by) + 1)
            if xs.size == 0 or ys.size == 0 or seg[k] <= 0:
                continue
            tx, ty = (bx - ax) / seg[k], (by - ay) / seg[k]
            u = (xs - ax) * tx + (ys - ay) * ty
            v = -(xs - ax) * ty + (ys - ay) * tx
            along_m = cum[k] + u
            on = (
                (np.abs(v) <= max(half, 0.55 * raster.res))
                & (u >= 0)
                & (u <= seg[k])
                & (along_m > clear)
                & (along_m < total - clear)
            )
            on &= np.mod(along_m - clear, dash + gap) < dash
            on &= tid[rs, cs] == ROAD
            mat[rs, cs][on] = code


def _ellipse(raster: Raster, p):
    rs, cs, _ = rect_mask_indices(raster, p.x, p.y, p.radius_a, p.radius_a, 0.0)
    xs = raster.x0 + (np.arange(rs.start, rs.stop) + 0.5) * raster.res
    ys = raster.y0 + (np.arange(cs.start, cs.stop) + 0.5) * raster.res
    dx, dy = xs[:, None] - p.x, ys[None, :] - p.y
    c, s = np.cos(p.yaw), np.sin(p.yaw)
    u, v = dx * c + dy * s, -dx * s + dy * c
    return rs, cs, (u / p.radius_a) ** 2 + (v / max(p.radius_b, 1e-6)) ** 2 <= 1.0


def ground_map(world, spec) -> GroundMap:
    """The session's :class:`GroundMap`: labels from the layout, colours from the season.

    A little per-cell colour noise (seeded by the season) keeps the RGB from being flat.
    """
    tid, mat = ground_layers(world)
    pal = ground_palette(spec)
    rgb = pal[mat].astype(np.int16)
    rng = factor_rng(spec.season_seed, "ground")
    noise = rng.integers(-6, 7, size=tid.shape, dtype=np.int16)
    rgb = np.clip(rgb + noise[..., None], 0, 255).astype(np.uint8)
    raster = ground_raster(world)
    return GroundMap(
        np.array([raster.x0, raster.y0]),
        float(raster.res),
        tid,
        rgb,
        outside_train_id=TERRAIN,
        outside_rgb=pal[GROUND_MATERIALS.index("grass")].copy(),
    )
