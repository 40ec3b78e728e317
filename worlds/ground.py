"""The exact top-down raster of the flat ground: carriageways, sidewalks, lawn and patches."""

from __future__ import annotations

import cv2
import numpy as np

from common.seeds import factor_rng
from worlds.appearance import GROUND_MATERIALS, ground_palette, session_look, sky_rgb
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


def _smooth(rng: np.random.Generator, shape: tuple[int, int], cell: float) -> np.ndarray:
    """(H, W) float32 smooth noise, about unit std, correlated over ``cell`` raster cells."""
    cell = max(float(cell), 1.0)
    gh, gw = int(np.ceil(shape[0] / cell)) + 2, int(np.ceil(shape[1] / cell)) + 2
    grid = rng.standard_normal((gh, gw)).astype(np.float32)
    big = cv2.resize(grid, (int(round(gw * cell)), int(round(gh * cell))), interpolation=cv2.INTER_LINEAR)
    big = big[: shape[0], : shape[1]]
    return big / max(float(big[::4, ::4].std()), 1e-6)


def _cover(noise: np.ndarray, frac: float, softness: float = 3.0) -> np.ndarray:
    """(H, W) float32 in [0, 1]: soft-edged patches over about ``frac`` of the cells where ``noise`` is highest."""
    if frac <= 0:
        return np.zeros(noise.shape, np.float32)
    thr = float(np.quantile(noise[::5, ::5], 1.0 - min(frac, 1.0)))
    return np.clip((noise - thr) * softness + 0.5, 0.0, 1.0)


#: Fraction of each ground material snow covers at full snow (ploughed roads stay mostly clear).
_SNOW_COVER = {"asphalt": 0.25, "marking": 0.25, "concrete": 0.65, "gravel": 0.85}
_LEAVES = np.array([[170, 100, 40], [190, 140, 50], [140, 60, 30], [120, 85, 45]], dtype=np.float32)
_LITTER = {"grass": 0.35, "concrete": 0.1, "asphalt": 0.01, "dirt": 0.3, "gravel": 0.2}


def _detail(rgb: np.ndarray, mat: np.ndarray, spec, sky) -> np.ndarray:
    """(H, W, 3) float32: ``rgb`` with per-cell detail (wear, cracks, grass variation, snow, leaves, wet asphalt)."""
    look = session_look(spec)
    rng = factor_rng(spec.appearance_seed, "ground")
    shape = mat.shape
    idx = {m: mat == GROUND_MATERIALS.index(m) for m in GROUND_MATERIALS}
    coarse, mid, fine = _smooth(rng, shape, 14.0), _smooth(rng, shape, 4.0), _smooth(rng, shape, 1.5)
    road = idx["asphalt"] | idx["marking"]
    # Asphalt: wear blotches, lighter worn tracks and dark crack lines (zero crossings of a noise field).
    tone = 1 + 0.07 * coarse + 0.05 * mid
    crack = (np.abs(_smooth(rng, shape, 10.0)) < 0.05) & (coarse > 0.3)
    tone = np.where(road & crack, 0.75, tone)
    # Grass: darker clumps, lighter dry patches; dirt and gravel: grit.
    soft = idx["grass"] | idx["flowerbed"]
    tone = np.where(soft, 1 + 0.16 * mid + 0.1 * fine, tone)
    tone = np.where(idx["dirt"] | idx["gravel"], 1 + 0.06 * mid + 0.1 * fine, tone)
    tone = np.where(idx["concrete"], 1 + 0.05 * coarse + 0.04 * fine, tone)
    rgb *= tone[..., None]
    dry = _cover(coarse, 0.2) * soft
    rgb += dry[..., None] * (np.array([150, 140, 80], np.float32) - rgb) * 0.5
    if spec.snow > 0:
        full = ground_palette(spec.replace(snow=1.0)).astype(np.float32)[mat]
        snow_noise = 0.7 * coarse + 0.5 * mid + 0.3 * fine
        cover = np.zeros(shape, np.float32)
        for m in GROUND_MATERIALS:
            frac = spec.snow * _SNOW_COVER.get(m, 1.0 - look.snow_patchiness)
            cover = np.where(idx[m], _cover(snow_noise, frac), cover)
        # Bare patches of winter lawn are dormant, not green.
        rgb = np.where((soft & (spec.season == "winter"))[..., None], 0.5 * rgb + 0.5 * np.float32([120, 112, 80]), rgb)
        rgb += cover[..., None] * (full * (1 + 0.03 * fine[..., None]) - rgb)
    if spec.season == "autumn":
        density = _cover(coarse, 0.6, softness=0.6)
        u = rng.random(shape, dtype=np.float32)
        litter = np.zeros(shape, bool)
        for m, p in _LITTER.items():
            litter |= idx[m] & (u < p * density)
        rgb[litter] = _LEAVES[rng.integers(0, len(_LEAVES), size=int(litter.sum()))]
    if look.wet > 0:
        wet = look.wet * np.where(road, 1.0, np.where(idx["concrete"], 0.5, 0.0)).astype(np.float32)
        rgb *= (1 - 0.35 * wet)[..., None]
        puddle = _cover(mid + 0.5 * coarse, 0.08) * road * look.wet
        rgb += puddle[..., None] * (0.55 * np.asarray(sky, np.float32) - rgb) * 0.6
    return rgb


def ground_map(world, spec) -> GroundMap:
    """The session's :class:`GroundMap`: labels from the layout, colours from the session's look.

    Per-cell detail (asphalt wear and cracks, grass variation, patchy snow, autumn leaf
    litter, wet asphalt and puddles) is drawn from the session's ``appearance_seed``;
    the trainIds are the layout's, whatever the appearance.
    """
    tid, mat = ground_layers(world)
    pal = ground_palette(spec)
    rgb = _detail(pal[mat].astype(np.float32), mat, spec, sky_rgb(spec))
    noise = factor_rng(spec.appearance_seed, "ground_grain").integers(-6, 7, size=tid.shape, dtype=np.int16)
    rgb = np.clip(np.round(rgb) + noise[..., None], 0, 255).astype(np.uint8)
    raster = ground_raster(world)
    return GroundMap(
        np.array([raster.x0, raster.y0]),
        float(raster.res),
        tid,
        rgb,
        outside_train_id=TERRAIN,
        outside_rgb=pal[GROUND_MATERIALS.index("grass")].copy(),
    )
