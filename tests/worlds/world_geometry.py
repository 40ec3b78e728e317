"""Independent geometric checks (no rasters): rectangle overlap and distances to polylines."""

from __future__ import annotations

import numpy as np


def rect_corners(cx, cy, ha, hb, yaw) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    loc = np.array([[-ha, -hb], [ha, -hb], [ha, hb], [-ha, hb]])
    return loc @ np.array([[c, s], [-s, c]]) + (cx, cy)


def convex_overlap(p: np.ndarray, q: np.ndarray, gap: float = 0.0) -> bool:
    """Separating-axis test: do convex polygons p, q come closer than ``gap``?"""
    for poly in (p, q):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([-e[1], e[0]]) / np.hypot(*e)
            a, b = p @ n, q @ n
            if a.max() + gap <= b.min() or b.max() + gap <= a.min():
                return False
    return True


def point_polyline_distance(pts: np.ndarray, line: np.ndarray) -> np.ndarray:
    """(N,) distance from points (N, 2) to a polyline (K, 2)."""
    best = np.full(len(pts), np.inf)
    for a, b in zip(line[:-1], line[1:], strict=True):
        d = b - a
        t = np.clip(((pts - a) @ d) / (d @ d), 0, 1)
        best = np.minimum(best, np.hypot(*(pts - (a + t[:, None] * d)).T))
    return best


def segments_distance(a0, a1, b0, b1) -> float:
    """Distance between two 2-D segments."""

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    d1, d2 = cross(b0, b1, a0), cross(b0, b1, a1)
    d3, d4 = cross(a0, a1, b0), cross(a0, a1, b1)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return 0.0
    pts = [(a0, b0, b1), (a1, b0, b1), (b0, a0, a1), (b1, a0, a1)]
    return min(float(point_polyline_distance(np.array([p]), np.array([u, v]))[0]) for p, u, v in pts)


def rect_polyline_distance(corners: np.ndarray, line: np.ndarray) -> float:
    """Distance from a convex polygon to a polyline (0 if they touch or the line is inside)."""
    best = np.inf
    for i in range(len(corners)):
        e0, e1 = corners[i], corners[(i + 1) % len(corners)]
        for a, b in zip(line[:-1], line[1:], strict=True):
            best = min(best, segments_distance(e0, e1, a, b))
    # Polyline vertex inside the polygon.
    c = corners.mean(axis=0)
    for p in line:
        if not convex_overlap(corners, np.array([p, p + 1e-6, p + [0, 1e-6]])):
            continue
        if np.all(
            [
                np.cross(corners[(i + 1) % 4] - corners[i], p - corners[i])
                * np.cross(corners[(i + 1) % 4] - corners[i], c - corners[i])
                >= 0
                for i in range(4)
            ]
        ):
            return 0.0
    return best
