"""Raster distance fields over the ground plane, shared by placement and the ground map.

Raster convention (as :class:`worlds.scene.GroundMap`): cell (row, col) has its
centre at x = x0 + (row + 0.5) * res, y = y0 + (col + 0.5) * res.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

__all__ = ["Raster", "segment_distance", "band_field", "rect_mask_indices", "disk_indices"]


@dataclass(frozen=True, eq=False)
class Raster:
    """A raster frame: ``shape`` (H, W) cells of ``res`` metres from corner (x0, y0)."""

    x0: float
    y0: float
    res: float
    shape: tuple[int, int]

    @staticmethod
    def covering(size_x: float, size_y: float, res: float) -> Raster:
        return Raster(0.0, 0.0, res, (int(np.ceil(size_x / res)), int(np.ceil(size_y / res))))

    def index(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Clipped (row, col) int arrays of the cells holding points (x, y)."""
        r = np.clip(((np.asarray(x) - self.x0) / self.res).astype(np.int64), 0, self.shape[0] - 1)
        c = np.clip(((np.asarray(y) - self.y0) / self.res).astype(np.int64), 0, self.shape[1] - 1)
        return r, c

    def window(self, xmin: float, xmax: float, ymin: float, ymax: float):
        """Row/col slices and cell-centre coordinate grids of the cells overlapping a box."""
        r0 = max(int(np.floor((xmin - self.x0) / self.res)), 0)
        r1 = min(int(np.ceil((xmax - self.x0) / self.res)), self.shape[0])
        c0 = max(int(np.floor((ymin - self.y0) / self.res)), 0)
        c1 = min(int(np.ceil((ymax - self.y0) / self.res)), self.shape[1])
        xs = self.x0 + (np.arange(r0, max(r1, r0)) + 0.5) * self.res
        ys = self.y0 + (np.arange(c0, max(c1, c0)) + 0.5) * self.res
        return slice(r0, max(r1, r0)), slice(c0, max(c1, c0)), xs[:, None], ys[None, :]


def segment_distance(px, py, ax: float, ay: float, bx: float, by: float) -> np.ndarray:
    """Euclidean distance from points (px, py) to the segment a-b (broadcasting arrays)."""
    dx, dy = bx - ax, by - ay
    ll = dx * dx + dy * dy
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / ll, 0.0, 1.0) if ll > 0 else 0.0
    return np.hypot(px - (ax + t * dx), py - (ay + t * dy))


def band_field(
    raster: Raster,
    polylines: Iterable[tuple[np.ndarray, float]],
    disks: Iterable[tuple[float, float, float]] = (),
    cutoff: float = 10.0,
) -> np.ndarray:
    """Signed distance to the nearest band edge, clipped to ``cutoff``.

    Args:
        raster: frame of the result.
        polylines: (points (K, 2) float64, half_width) pairs; each band is all points
            within half_width of the polyline.
        disks: (x, y, radius) discs.
        cutoff: distances above this are reported as ``cutoff``.

    Returns:
        (H, W) float32: min over bands of (distance to centre - half width);
        negative inside a band.
    """
    out = np.full(raster.shape, cutoff, dtype=np.float32)
    for pts, hw in polylines:
        pad = hw + cutoff
        for (ax, ay), (bx, by) in zip(pts[:-1], pts[1:], strict=True):
            rs, cs, xs, ys = raster.window(min(ax, bx) - pad, max(ax, bx) + pad, min(ay, by) - pad, max(ay, by) + pad)
            if xs.size == 0 or ys.size == 0:
                continue
            d = segment_distance(xs, ys, ax, ay, bx, by) - hw
            np.minimum(out[rs, cs], d, out=out[rs, cs])
    for x, y, r in disks:
        pad = r + cutoff
        rs, cs, xs, ys = raster.window(x - pad, x + pad, y - pad, y + pad)
        if xs.size and ys.size:
            np.minimum(out[rs, cs], np.hypot(xs - x, ys - y) - r, out=out[rs, cs])
    return out


def rect_mask_indices(raster: Raster, cx: float, cy: float, ha: float, hb: float, yaw: float):
    """(row slice, col slice, bool mask) of the cells whose centres lie in a rotated rectangle."""
    c, s = np.cos(yaw), np.sin(yaw)
    ex, ey = abs(ha * c) + abs(hb * s), abs(ha * s) + abs(hb * c)
    rs, cs, xs, ys = raster.window(cx - ex, cx + ex, cy - ey, cy + ey)
    u = (xs - cx) * c + (ys - cy) * s
    v = -(xs - cx) * s + (ys - cy) * c
    return rs, cs, (np.abs(u) <= ha) & (np.abs(v) <= hb)


def disk_indices(raster: Raster, x: float, y: float, r: float):
    """(row slice, col slice, bool mask) of the cells whose centres lie within ``r`` of (x, y)."""
    rs, cs, xs, ys = raster.window(x - r, x + r, y - r, y + r)
    return rs, cs, np.hypot(xs - x, ys - y) <= r
