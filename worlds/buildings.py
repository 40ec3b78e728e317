"""Building placement: footprints along streets with setbacks, plus their entrance paths."""

from __future__ import annotations

import numpy as np

from worlds.config import WorldConfig
from worlds.layout import Building, Road, Sidewalk
from worlds.siteplan import SitePlan, walk_polyline

__all__ = ["place_buildings"]


def _r3(v) -> float:
    return round(float(v), 3)


def _footprint(kind: str, w: float, d: float, rng: np.random.Generator):
    """Rectangles (u, v, half_u, half_v) in the frame u along the street, v away from it.

    The footprint's front edge sits at v = 0.
    """
    if kind == "courtyard":
        b = min(rng.uniform(7.0, 10.0), d / 3, w / 3)
        return [
            (0.0, b / 2, w / 2, b / 2),
            (0.0, d - b / 2, w / 2, b / 2),
            (-(w - b) / 2, d / 2, b / 2, d / 2 - b),
            ((w - b) / 2, d / 2, b / 2, d / 2 - b),
        ]
    main = [(0.0, d / 2, w / 2, d / 2)]
    if kind == "l_shape":
        w2 = rng.uniform(0.35, 0.55) * w
        d2 = rng.uniform(0.5, 1.0) * d
        sgn = rng.choice([-1.0, 1.0])
        main.append((sgn * (w - w2) / 2, d + d2 / 2, w2 / 2, d2 / 2))
    return main


def place_buildings(
    roads: tuple[Road, ...], plan: SitePlan, config: WorldConfig, rng: np.random.Generator
) -> tuple[list[Building], list[Sidewalk]]:
    """Place buildings facing the streets; each gets a paved entrance path to its sidewalk.

    Returns:
        (buildings, entrance footpaths).
    """
    buildings: list[Building] = []
    paths: list[Sidewalk] = []
    order = rng.permutation(len(roads))
    for ri in order:
        road = roads[ri]
        if road.kind == "dead_end":
            continue
        pts = np.asarray(road.points)
        for side in (1.0, -1.0):
            s = rng.uniform(2.0, 8.0)
            for _, p, t, n in walk_polyline(pts, 1.0, 0.0, 6.0, first=s):
                if _ < s:
                    continue
                m = n * side
                roll = rng.random()
                kind = (
                    "courtyard"
                    if roll < config.courtyard_fraction
                    else "l_shape"
                    if roll < config.courtyard_fraction + config.l_shape_fraction
                    else "rect"
                )
                w = rng.uniform(config.building_min_frontage, config.building_max_frontage)
                d = rng.uniform(config.building_min_depth, config.building_max_depth)
                if kind == "courtyard":
                    w, d = max(w, 28.0), max(d * 1.6, 24.0)
                setback = rng.uniform(config.building_min_setback, config.building_max_setback)
                yaw = float(np.arctan2(t[1], t[0]))
                shape = _footprint(kind, w, d, rng)
                # Shrink a footprint that does not fit (keeping its shape) before giving up on this spot.
                ok = False
                for _try in range(3):
                    front = road.width / 2 + road.sidewalk_width + setback
                    centre_u = p + t * (w / 2)
                    rects = []
                    for u, v, hu, hv in shape:
                        c = centre_u + t * u + m * (front + v)
                        rects.append((float(c[0]), float(c[1]), hu, hv, yaw))
                    if plan.rects_ok(rects, config.building_min_setback, config.building_gap):
                        ok = True
                        break
                    k = 0.75
                    if w * k < config.building_min_frontage or d * k < config.building_min_depth:
                        break
                    w, d = w * k, d * k
                    setback = config.building_min_setback + (setback - config.building_min_setback) * 0.5
                    shape = [(u * k, v * k, hu * k, hv * k) for u, v, hu, hv in shape]
                if ok:
                    plan.mark_rects(rects, building=True)
                    h = config.building_min_height + (
                        config.building_max_height - config.building_min_height
                    ) * rng.beta(1.6, 4.0)
                    gabled = kind == "rect" and h < 15.0 and rng.random() < config.gabled_fraction
                    roof_h = min(w, d) * rng.uniform(0.2, 0.35) if gabled else 0.4
                    buildings.append(
                        Building(
                            tuple(tuple(_r3(v) for v in r) for r in rects),
                            _r3(h),
                            "gabled" if gabled else "flat",
                            _r3(roof_h),
                            int(rng.integers(4)),
                        )
                    )
                    door = centre_u + m * (road.width / 2 + road.sidewalk_width - 0.2)
                    entry = centre_u + m * front
                    path = np.array([door, entry])
                    paths.append(Sidewalk(tuple((_r3(a), _r3(b)) for a, b in path), 2.0))
                    plan.mark_line(path, 1.0)
                    s = _ + w + rng.uniform(config.building_gap, 3 * config.building_gap)
                else:
                    s = _ + rng.uniform(2.0, 5.0)
    return buildings, paths
