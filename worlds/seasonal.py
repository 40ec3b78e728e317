"""Geometry that changes with the season, and so changes the ground-truth labels.

* Deciduous crowns keep a ``foliage`` fraction of their blobs (summer all, winter
  none: trunk and branches only). Which blobs survive is drawn from the season seed.
* Snow banks along the kerbs in winter (terrain), with gaps at junctions and entrances.
* Seasonal objects: snow piles at junction corners (winter), leaf piles on the lawn
  (autumn), construction fences (spring and summer roadworks).
"""

from __future__ import annotations

import numpy as np

from common.seeds import factor_rng
from worlds.classes import FENCE, TERRAIN
from worlds.objects import Piece, crown_blobs, crown_pieces
from worlds.primitives import mound, place, prism
from worlds.siteplan import walk_polyline

__all__ = ["tree_season_pieces", "seasonal_pieces", "crown_keep"]

_BANK = np.array([[0.0, 0.0], [-1.1, 0.0], [-0.8, 0.45], [-0.2, 0.55]])  # (lateral, z); lateral < 0 = outwards


def crown_keep(world, spec) -> list[np.ndarray]:
    """Per tree, (K,) bool mask of the crown blobs present in session ``spec`` (all True for evergreens)."""
    rng = factor_rng(spec.season_seed, "foliage")
    out = []
    for t in world.layout.trees:
        k = len(crown_blobs(t)) if t.kind == "deciduous" else 0
        u = rng.random(k)
        keep = u < spec.foliage
        if spec.foliage > 0 and k and not keep.any() and spec.foliage >= 0.2:
            keep[int(np.argmin(u))] = True
        out.append(keep)
    return out


def tree_season_pieces(world, spec, lod: int = 0, per_tree: bool = False) -> list:
    """The deciduous crowns of session ``spec`` (trunks, branches and evergreens are static).

    ``lod`` > 0: their coarser stand-ins (:mod:`worlds.lod`); ``per_tree``: one list of pieces per tree.
    """
    out: list = []
    rng = factor_rng(spec.season_seed, "leaf_colour")
    for t, keep in zip(world.layout.trees, crown_keep(world, spec), strict=True):
        mat = "crown_b" if rng.random() < 0.4 else "crown"
        ps = crown_pieces(t, keep, crown_material=mat, lod=lod)
        out += [ps] if per_tree else ps
    return out


def snow_banks(world, spec) -> list[Piece]:
    """Snow banks on both kerbs of every street, broken at junctions and at random gaps."""
    if spec.snow <= 0:
        return []
    rng = factor_rng(spec.season_seed, "snow_banks")
    lay = world.layout
    scale = np.array([1.0, min(1.0, 0.3 + spec.snow)])
    out: list[Piece] = []
    for road in lay.roads:
        pts = np.asarray(road.points)
        hw = road.width / 2
        for side in (1.0, -1.0):
            prev = None
            for _, p, _t, n in walk_polyline(pts, 3.0, hw + road.sidewalk_width + 2.0, hw + road.sidewalk_width + 2.0):
                q = p + side * n * (hw + 0.05)
                if prev is not None and rng.random() > 0.12:
                    a, b = (prev, q) if side > 0 else (q, prev)
                    out.append(("snow", TERRAIN, prism(_BANK * scale, a, b)))
                prev = q
    return out


def seasonal_pieces(world, spec) -> list[Piece]:
    """Snow banks and the season's objects."""
    out = snow_banks(world, spec)
    rng = factor_rng(spec.season_seed, "objects")
    lay = world.layout
    sx, sy = world.config.size_x, world.config.size_y
    if spec.season == "winter" and spec.snow > 0:
        for node in lay.nodes:
            if node.kind != "junction" or rng.random() < 0.5:
                continue
            a = rng.uniform(0, 2 * np.pi)
            d = max(r.width / 2 + r.sidewalk_width for r in lay.roads) + 2.5
            x, y = node.x + np.cos(a) * d * 1.414, node.y + np.sin(a) * d * 1.414
            r = rng.uniform(1.2, 2.2)
            out.append(("snow", TERRAIN, mound(r, r * 1.3, r * 0.6, a, (x, y, 0.0))))
    elif spec.season == "autumn":
        for t in lay.trees:
            if t.kind == "deciduous" and rng.random() < 0.3:
                a = rng.uniform(0, 2 * np.pi)
                x, y = t.x + np.cos(a) * 1.5, t.y + np.sin(a) * 1.5
                r = rng.uniform(0.6, 1.1)
                out.append(("leaves", TERRAIN, mound(r, r, 0.35 * r, 0.0, (x, y, 0.0))))
    elif spec.season in ("spring", "summer"):
        # Roadworks: a construction fence along a stretch of sidewalk edge of a few streets.
        for road in lay.roads:
            if road.kind == "dead_end" or rng.random() > 0.15:
                continue
            pts = np.asarray(road.points)
            side = rng.choice([-1.0, 1.0])
            start = rng.uniform(8.0, 20.0)
            for k, (_, p, t, n) in enumerate(walk_polyline(pts, 2.5, start, 8.0)):
                if k >= 6:
                    break
                q = p + side * n * (road.width / 2 + road.sidewalk_width - 0.3)
                if not (0 < q[0] < sx and 0 < q[1] < sy):
                    continue
                yaw = float(np.arctan2(t[1], t[0]))
                out.append(("construction", FENCE, place("box", (2.4, 0.05, 1.0), yaw, (q[0], q[1], 0.1))))
    return out
