"""Occupancy bookkeeping for placing objects: distance-to-road fields and taken cells.

Objects are placed one by one; each checks that its footprint keeps its
clearance from the carriageway and sidewalks and touches no cell already taken,
then marks its cells. The fields live on a 0.5 m raster used only while generating.
"""

from __future__ import annotations

import numpy as np

from worlds.fields import Raster, band_field, disk_indices, rect_mask_indices
from worlds.layout import Node, Road

__all__ = ["SitePlan", "walk_polyline"]

_RES = 0.5
_CUTOFF = 16.0


class SitePlan:
    """Mutable placement state over the world (used only inside layout generation).

    Attributes:
        raster: the 0.5 m placement raster.
        kerb: (H, W) float32 signed distance to the nearest carriageway edge, metres.
        outer: (H, W) float32 signed distance beyond the nearest sidewalk's outer edge.
        taken: (H, W) bool cells occupied by a placed object.
        built: (H, W) bool cells inside a building.
    """

    def __init__(self, size_x: float, size_y: float, nodes: tuple[Node, ...], roads: tuple[Road, ...]):
        self.size = (size_x, size_y)
        self.raster = Raster.covering(size_x, size_y, _RES)
        lines = [(np.asarray(r.points), r.width / 2) for r in roads]
        disks = [(n.x, n.y, n.turn_radius) for n in nodes if n.kind == "dead_end"]
        self.kerb = band_field(self.raster, lines, disks, _CUTOFF)
        sw = {n: 0.0 for n in range(len(nodes))}
        for r in roads:
            sw[r.end] = max(sw[r.end], r.sidewalk_width)
        outer_lines = [(np.asarray(r.points), r.width / 2 + r.sidewalk_width) for r in roads]
        outer_disks = [(n.x, n.y, n.turn_radius + sw[i]) for i, n in enumerate(nodes) if n.kind == "dead_end"]
        self.outer = band_field(self.raster, outer_lines, outer_disks, _CUTOFF)
        self.taken = np.zeros(self.raster.shape, dtype=bool)
        self.built = np.zeros(self.raster.shape, dtype=bool)

    def inside(self, x: float, y: float, margin: float = 0.0) -> bool:
        return margin <= x <= self.size[0] - margin and margin <= y <= self.size[1] - margin

    def kerb_at(self, x: float, y: float) -> float:
        r, c = self.raster.index(x, y)
        return float(self.kerb[r, c])

    def outer_at(self, x: float, y: float) -> float:
        r, c = self.raster.index(x, y)
        return float(self.outer[r, c])

    def disk_ok(
        self,
        x: float,
        y: float,
        r: float,
        min_outer: float | None = None,
        min_kerb: float | None = None,
        avoid_built: float = 0.0,
    ) -> bool:
        """Whether a disc of radius ``r`` is inside the world, free, and clear of the roads."""
        if not self.inside(x, y, r):
            return False
        rs, cs, m = disk_indices(self.raster, x, y, max(r, _RES * 0.5))
        if np.any(self.taken[rs, cs][m]):
            return False
        if min_outer is not None and np.any(self.outer[rs, cs][m] < min_outer):
            return False
        if min_kerb is not None and np.any(self.kerb[rs, cs][m] < min_kerb):
            return False
        if avoid_built > 0:
            rs, cs, m = disk_indices(self.raster, x, y, avoid_built)
            if np.any(self.built[rs, cs][m]):
                return False
        return True

    def mark_disk(self, x: float, y: float, r: float) -> None:
        rs, cs, m = disk_indices(self.raster, x, y, max(r, _RES * 0.5))
        self.taken[rs, cs] |= m

    def rects_ok(self, rects: list[tuple[float, float, float, float, float]], min_outer: float, gap: float) -> bool:
        """Whether rectangles (grown by ``gap``) are free and keep ``min_outer`` beyond the sidewalks."""
        for cx, cy, ha, hb, yaw in rects:
            c, s = abs(np.cos(yaw)), abs(np.sin(yaw))
            ex, ey = ha * c + hb * s, ha * s + hb * c
            if not (self.inside(cx - ex, cy - ey, 1.0) and self.inside(cx + ex, cy + ey, 1.0)):
                return False
            rs, cs, m = rect_mask_indices(self.raster, cx, cy, ha + _RES, hb + _RES, yaw)
            if np.any(self.outer[rs, cs][m] < min_outer + _RES):
                return False
            rs, cs, m = rect_mask_indices(self.raster, cx, cy, ha + gap, hb + gap, yaw)
            if np.any(self.taken[rs, cs][m]):
                return False
        return True

    def mark_rects(self, rects, building: bool = False) -> None:
        for cx, cy, ha, hb, yaw in rects:
            rs, cs, m = rect_mask_indices(self.raster, cx, cy, ha + _RES, hb + _RES, yaw)
            self.taken[rs, cs] |= m
            if building:
                self.built[rs, cs] |= m

    def line_ok(self, pts: np.ndarray, half: float, min_outer: float) -> bool:
        """Whether a thin band along ``pts`` is free and beyond the sidewalks by ``min_outer``."""
        for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:], strict=True):
            n = max(int(np.hypot(bx - ax, by - ay) / (_RES * 0.5)), 1)
            for t in np.linspace(0, 1, n + 1):
                x, y = ax + t * (bx - ax), ay + t * (by - ay)
                if not self.disk_ok(x, y, half, min_outer=min_outer):
                    return False
        return True

    def mark_line(self, pts: np.ndarray, half: float) -> None:
        for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:], strict=True):
            n = max(int(np.hypot(bx - ax, by - ay) / (_RES * 0.5)), 1)
            for t in np.linspace(0, 1, n + 1):
                self.mark_disk(ax + t * (bx - ax), ay + t * (by - ay), half)


def walk_polyline(pts: np.ndarray, spacing: float, start: float, end_margin: float, first: float | None = None):
    """Points every ``spacing`` metres along a polyline.

    Yields:
        (s, point (2,), unit tangent (2,), unit left normal (2,)).
    """
    seg = np.diff(pts, axis=0)
    ll = np.hypot(seg[:, 0], seg[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(ll)])
    total = cum[-1]
    s = start if first is None else first
    while s <= total - end_margin:
        k = min(int(np.searchsorted(cum, s, side="right") - 1), len(ll) - 1)
        t = seg[k] / ll[k]
        p = pts[k] + t * (s - cum[k])
        yield s, p, t, np.array([-t[1], t[0]])
        s += spacing
