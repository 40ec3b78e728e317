"""Placement of trees, poles, signs, walls, fences, benches and terrain patches.

Everything here stands off the carriageway: each object checks its clearance
against the site plan's kerb distance field before it is placed.
"""

from __future__ import annotations

import numpy as np

from worlds.config import WorldConfig
from worlds.layout import Barrier, Bench, Node, Pole, Road, Sign, TerrainPatch, Tree
from worlds.siteplan import SitePlan, walk_polyline

__all__ = ["place_trees", "place_poles", "place_signs", "place_barriers", "place_benches", "place_patches"]


def _r3(v) -> float:
    return round(float(v), 3)


def _tree(x, y, kind: str, rng: np.random.Generator) -> Tree:
    if kind == "deciduous":
        h, cr = rng.uniform(7.0, 13.0), rng.uniform(2.2, 3.6)
    else:
        h, cr = rng.uniform(6.0, 12.0), rng.uniform(1.6, 2.6)
    return Tree(_r3(x), _r3(y), kind, _r3(h), _r3(rng.uniform(0.15, 0.28)), _r3(cr), int(rng.integers(1 << 31)))


def place_trees(roads: tuple[Road, ...], plan: SitePlan, config: WorldConfig, rng: np.random.Generator) -> list[Tree]:
    """Rows of street trees in the verges, and clusters in parks and quads."""
    trees: list[Tree] = []
    for road in roads:
        pts = np.asarray(road.points)
        for side in (1.0, -1.0):
            if rng.random() >= config.tree_row_fraction:
                continue
            kind = "evergreen" if rng.random() < config.evergreen_fraction else "deciduous"
            off = road.width / 2 + road.sidewalk_width + rng.uniform(1.3, 2.0)
            for _, p, _t, n in walk_polyline(pts, config.tree_spacing * rng.uniform(0.9, 1.1), 6.0, 6.0):
                q = p + side * n * off
                if plan.disk_ok(q[0], q[1], 0.8, min_outer=0.5, avoid_built=2.0):
                    trees.append(_tree(q[0], q[1], kind, rng))
                    plan.mark_disk(q[0], q[1], 1.2)
    area_ha = plan.size[0] * plan.size[1] / 1e4
    n_clusters = int(rng.poisson(config.park_clusters_per_hectare * area_ha))
    tries = 0
    while n_clusters > 0 and tries < 40 * (n_clusters + 1):
        tries += 1
        c = rng.uniform((5.0, 5.0), (plan.size[0] - 5.0, plan.size[1] - 5.0))
        if plan.outer_at(*c) < 6.0 or not plan.disk_ok(c[0], c[1], 4.0):
            continue
        n_clusters -= 1
        kind_bias = rng.uniform(0.0, 1.0)
        for _ in range(int(rng.integers(4, 12))):
            q = c + rng.normal(0.0, 5.0, 2)
            if plan.disk_ok(q[0], q[1], 1.0, min_outer=1.5, avoid_built=2.0):
                kind = "evergreen" if rng.random() < kind_bias * config.evergreen_fraction * 2 else "deciduous"
                trees.append(_tree(q[0], q[1], kind, rng))
                plan.mark_disk(q[0], q[1], 1.8)
    return trees


def place_poles(roads: tuple[Road, ...], plan: SitePlan, config: WorldConfig, rng: np.random.Generator) -> list[Pole]:
    """Street lights at the kerb (arm over the road) and utility poles behind the sidewalk."""
    poles: list[Pole] = []
    for road in roads:
        pts = np.asarray(road.points)
        side = 1.0 if rng.random() < 0.5 else -1.0
        for _, p, _t, n in walk_polyline(pts, config.street_light_spacing, rng.uniform(6.0, 14.0), 6.0):
            m = side * n
            q = p + m * (road.width / 2 + 0.45)
            if plan.disk_ok(q[0], q[1], 0.3, min_kerb=0.2):
                poles.append(
                    Pole(
                        _r3(q[0]),
                        _r3(q[1]),
                        "street_light",
                        _r3(rng.uniform(6.5, 8.0)),
                        0.1,
                        _r3(np.arctan2(-m[1], -m[0])),
                    )
                )
                plan.mark_disk(q[0], q[1], 0.4)
            side = -side
        if road.kind == "main":
            for _, p, _t, n in walk_polyline(pts, config.utility_pole_spacing, rng.uniform(5.0, 20.0), 5.0):
                q = p - n * (road.width / 2 + road.sidewalk_width + 0.7)
                if plan.disk_ok(q[0], q[1], 0.35, min_outer=0.2, avoid_built=1.0):
                    poles.append(
                        Pole(
                            _r3(q[0]),
                            _r3(q[1]),
                            "utility",
                            _r3(rng.uniform(9.0, 11.0)),
                            0.14,
                            _r3(np.arctan2(n[1], n[0])),
                        )
                    )
                    plan.mark_disk(q[0], q[1], 0.5)
    return poles


def place_signs(
    nodes: tuple[Node, ...], roads: tuple[Road, ...], plan: SitePlan, rng: np.random.Generator
) -> list[Sign]:
    """Traffic lights or stop/yield signs on the approaches to junctions, plus a few mid-block signs."""
    signs: list[Sign] = []
    incident: dict[int, list[tuple[Road, bool]]] = {}
    for road in roads:
        incident.setdefault(road.start, []).append((road, True))
        incident.setdefault(road.end, []).append((road, False))
    for ni, _node in enumerate(nodes):
        inc = incident.get(ni, [])
        if len(inc) < 3:
            continue
        lights = any(r.kind == "main" for r, _ in inc) and rng.random() < 0.6
        hw = max(r.width / 2 for r, _ in inc)
        for road, from_start in inc:
            pts = np.asarray(road.points)
            if not from_start:
                pts = pts[::-1]
            # Walk out of the junction along this road; the approach comes back in, its kerb on the right.
            for _, p, t, n in walk_polyline(pts, 1.0, hw + road.sidewalk_width + 1.5, 0.0):
                right_of_approach = n  # approach direction is -t, whose right-hand side is +n
                q = p + right_of_approach * (road.width / 2 + 0.5)
                kind = "traffic_light" if lights else ("stop" if rng.random() < 0.7 else "yield")
                if kind == "traffic_light" or rng.random() < 0.8:
                    if plan.disk_ok(q[0], q[1], 0.3, min_kerb=0.2):
                        yaw = float(np.arctan2(t[1], t[0]))  # faces the oncoming traffic
                        signs.append(
                            Sign(
                                _r3(q[0]),
                                _r3(q[1]),
                                kind,
                                _r3(3.4 if kind == "traffic_light" else 2.4),
                                _r3(0.75 if kind == "stop" else 0.8),
                                _r3(yaw),
                                "traffic light" if kind == "traffic_light" else "traffic sign",
                            )
                        )
                        plan.mark_disk(q[0], q[1], 0.4)
                break
    for road in roads:
        pts = np.asarray(road.points)
        for _, p, t, n in walk_polyline(pts, 60.0, rng.uniform(15.0, 40.0), 15.0):
            if rng.random() < 0.5:
                continue
            q = p - n * (road.width / 2 + 0.5)
            if plan.disk_ok(q[0], q[1], 0.3, min_kerb=0.2):
                kind = "speed" if rng.random() < 0.5 else "info"
                signs.append(
                    Sign(
                        _r3(q[0]),
                        _r3(q[1]),
                        kind,
                        2.3,
                        _r3(0.6 if kind == "speed" else 0.9),
                        _r3(np.arctan2(-t[1], -t[0])),
                    )
                )
                plan.mark_disk(q[0], q[1], 0.4)
    return signs


def place_barriers(
    roads: tuple[Road, ...], plan: SitePlan, config: WorldConfig, rng: np.random.Generator
) -> tuple[list[Barrier], list[Barrier]]:
    """Low walls and fences behind the sidewalks, and stretches of boundary fence."""
    walls: list[Barrier] = []
    fences: list[Barrier] = []
    for road in roads:
        pts = np.asarray(road.points)
        for side in (1.0, -1.0):
            roll = rng.random()
            if roll >= config.wall_fraction + config.fence_fraction:
                continue
            is_wall = roll < config.wall_fraction
            off = road.width / 2 + road.sidewalk_width + (0.4 if is_wall else 0.9)
            run: list[np.ndarray] = []
            for _, p, _t, n in walk_polyline(pts, 2.0, 10.0, 10.0):
                q = p + side * n * off
                if plan.disk_ok(q[0], q[1], 0.3, min_outer=0.1) and len(run) < 15:
                    run.append(q)
                    continue
                _flush(run, is_wall, plan, walls, fences, rng)
                run = []
            _flush(run, is_wall, plan, walls, fences, rng)
    # Boundary fence stretches along the world's edges.
    sx, sy = plan.size
    for a, b in (
        ((1.5, 1.5), (sx - 1.5, 1.5)),
        ((1.5, sy - 1.5), (sx - 1.5, sy - 1.5)),
        ((1.5, 1.5), (1.5, sy - 1.5)),
        ((sx - 1.5, 1.5), (sx - 1.5, sy - 1.5)),
    ):
        if rng.random() >= 2 * config.fence_fraction:
            continue
        pts = np.array([a, b], dtype=float)
        run = []
        for _, q, _t, _n in walk_polyline(pts, 2.0, 2.0, 2.0):
            if plan.disk_ok(q[0], q[1], 0.3, min_outer=0.5) and len(run) < 20:
                run.append(q)
                continue
            _flush(run, False, plan, walls, fences, rng)
            run = []
        _flush(run, False, plan, walls, fences, rng)
    return walls, fences


def _flush(run, is_wall, plan, walls, fences, rng) -> None:
    if len(run) < 4:
        return
    pts = np.array(run)
    plan.mark_line(pts, 0.4)
    pts_t = tuple((_r3(x), _r3(y)) for x, y in pts)
    if is_wall:
        walls.append(Barrier(pts_t, _r3(rng.uniform(0.8, 1.4)), 0.3, "wall", "wall"))
    else:
        fences.append(Barrier(pts_t, _r3(rng.uniform(1.2, 2.0)), 0.05, "fence", "fence"))


def place_benches(
    roads: tuple[Road, ...], plan: SitePlan, config: WorldConfig, rng: np.random.Generator
) -> list[Bench]:
    """Benches just behind the sidewalks, facing the street."""
    benches: list[Bench] = []
    spacing = 100.0 / max(config.benches_per_100m, 1e-6)
    for road in roads:
        pts = np.asarray(road.points)
        side = 1.0 if rng.random() < 0.5 else -1.0
        for _, p, _t, n in walk_polyline(pts, spacing * rng.uniform(0.7, 1.3), rng.uniform(8.0, spacing), 8.0):
            m = side * n
            q = p + m * (road.width / 2 + road.sidewalk_width + 1.2)
            if plan.disk_ok(q[0], q[1], 0.9, min_outer=0.1, avoid_built=1.5):
                benches.append(Bench(_r3(q[0]), _r3(q[1]), _r3(np.arctan2(-m[1], -m[0])), _r3(rng.uniform(1.5, 2.0))))
                plan.mark_disk(q[0], q[1], 1.1)
            side = -side
    return benches


def place_patches(plan: SitePlan, config: WorldConfig, rng: np.random.Generator) -> list[TerrainPatch]:
    """Flat patches of dirt, gravel and flower beds on open lawn."""
    patches: list[TerrainPatch] = []
    n = int(rng.poisson(config.terrain_patches_per_hectare * plan.size[0] * plan.size[1] / 1e4))
    for _ in range(30 * n):
        if len(patches) >= n:
            break
        c = rng.uniform((3.0, 3.0), (plan.size[0] - 3.0, plan.size[1] - 3.0))
        a, b = rng.uniform(1.5, 5.0), rng.uniform(1.0, 3.0)
        if plan.disk_ok(c[0], c[1], a, min_outer=0.5, avoid_built=a + 0.5):
            patches.append(
                TerrainPatch(
                    _r3(c[0]),
                    _r3(c[1]),
                    _r3(a),
                    _r3(b),
                    _r3(rng.uniform(0, np.pi)),
                    str(rng.choice(["dirt", "gravel", "flowerbed"])),
                )
            )
    return patches
