"""Exact ground-plane pixels by ray casting, instead of rasterizing the ground.

Rasterizing a flat ground that covers half the frame is the costliest part of a
TinyRenderer frame (``benchmarks/bench_render.py`` breaks frame time down by part).
The ground is the plane z = 0 with a top-down class and colour raster
(:class:`worlds.scene.GroundMap`), so each pixel's ground hit has a closed form.
With no camera roll the ray of pixel (r, c) is
``d = forward + a[c] * right + b[r] * down`` and its height rate
``d_z = sin(pitch) - b[r] cos(pitch)`` depends on the row only; the hit distance
``t[r] = h / -d_z`` is also the pixel's z-depth. The ground point is
``C + t[r] * ((cos p + b[r] sin p) e_heading - a[c] * left)``, an affine function
of ``a[c]`` per row, so a frame's raster indices cost two broadcast
multiply-adds over the ground band.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from render.camera import CameraPose, CameraSpec
from worlds.scene import GroundMap

__all__ = ["GroundBand", "GroundCaster", "shade"]


def shade(rgb: np.ndarray, normal_dot_light: float, ambient: float, diffuse: float) -> np.ndarray:
    """TinyRenderer's Lambert shading of albedo ``rgb`` (uint8), truncated like it does."""
    k = ambient + diffuse * max(0.0, normal_dot_light)
    return np.minimum(np.asarray(rgb, dtype=np.float32) * np.float32(k), 255).astype(np.uint8)


@dataclass(frozen=True, eq=False)
class GroundBand:
    """Ground hits for the rows ``row0:`` of a frame (rows above see no ground).

    Attributes:
        row0: first image row whose ray points below the horizon.
        packed: (H - row0, W, 4) uint8 per pixel: shaded ground R, G, B and trainId.
        depth: (H - row0,) float64 z-depth of the ground per row, metres.
    """

    row0: int
    packed: np.ndarray
    depth: np.ndarray

    @property
    def train_id(self) -> np.ndarray:
        """(H - row0, W) uint8 ground trainIds."""
        return self.packed[..., 3]

    @property
    def rgb(self) -> np.ndarray:
        """(H - row0, W, 3) uint8 shaded ground colours."""
        return self.packed[..., :3]


class GroundCaster:
    """Ray-casts one camera against one :class:`GroundMap`.

    The raster is packed as (rows, cols, 4) uint8 ``[R, G, B, trainId]`` so that one
    ``cv2.remap`` gathers colour and class at once; the maps handed to it hold whole
    cell indices (``floor`` of the exact hit), so its nearest-neighbour lookup is an
    exact gather and out-of-raster hits take the ``outside`` values.

    Args:
        camera: the camera (its ray slopes are precomputed).
        ground: the ground raster of the scene.
        light_dir: (3,) unit vector towards the light (for shading).
        ambient: TinyRenderer ambient coefficient.
        diffuse: TinyRenderer diffuse coefficient.
        tone: optional (256, 3) uint8 per-channel tone curve applied after shading
            (:meth:`worlds.scene.Lighting.tone_lut`), or None.
    """

    def __init__(
        self,
        camera: CameraSpec,
        ground: GroundMap,
        light_dir: np.ndarray,
        ambient: float,
        diffuse: float,
        tone: np.ndarray | None = None,
    ) -> None:
        self.camera = camera
        a, self._b = camera.ray_slopes()
        self._a32 = a.astype(np.float32)
        tid = np.asarray(ground.train_id, dtype=np.uint8)
        rgb = np.asarray(ground.rgb, dtype=np.uint8)
        if tid.ndim != 2 or rgb.shape != tid.shape + (3,):
            raise ValueError(f"ground map: train_id {tid.shape} and rgb {rgb.shape} do not match")
        if max(tid.shape) >= 32767:
            raise ValueError(f"ground map: raster {tid.shape} too large (cv2.remap limit 32767 cells)")
        lz = float(np.asarray(light_dir, dtype=np.float64)[2] / np.linalg.norm(light_dir))
        shaded = shade(rgb, lz, ambient, diffuse)
        out_rgb = shade(np.asarray(ground.outside_rgb, dtype=np.uint8), lz, ambient, diffuse)
        if tone is not None:
            tone = np.asarray(tone, dtype=np.uint8)
            if tone.shape != (256, 3):
                raise ValueError(f"ground caster: tone curve of shape {tone.shape}, expected (256, 3)")
            shaded, out_rgb = tone[shaded, np.arange(3)], tone[out_rgb, np.arange(3)]
        self._raster = np.ascontiguousarray(np.dstack([shaded, tid]))
        self._border = tuple(int(v) for v in out_rgb) + (int(ground.outside_train_id),)
        self._x0, self._y0 = (float(v) for v in np.asarray(ground.origin, dtype=np.float64))
        self._res = float(ground.resolution)

    def cast(self, pose: CameraPose) -> GroundBand:
        """Ground colours, labels and depth for the rows below the horizon of ``pose``."""
        b = self._b
        cp, sp = math.cos(pose.pitch), math.sin(pose.pitch)
        dz = sp - b * cp
        below = np.flatnonzero(dz < 0)
        w = self.camera.width
        if below.size == 0:
            return GroundBand(self.camera.height, np.zeros((0, w, 4), np.uint8), np.zeros(0))
        row0 = int(below[0])  # dz decreases with the row: the band is contiguous
        t = pose.height / -dz[row0:]
        fwd = t * (cp + b[row0:] * sp)
        ch, sh = math.cos(pose.heading), math.sin(pose.heading)
        inv = 1.0 / self._res
        # Hit = C + fwd * (ch, sh) + t * a * (sh, -ch): raster row from x, column from y.
        a = self._a32[None, :]
        rows = np.floor(
            ((((pose.x - self._x0) + fwd * ch) * inv).astype(np.float32))[:, None]
            + ((t * sh) * inv).astype(np.float32)[:, None] * a
        )
        cols = np.floor(
            ((((pose.y - self._y0) + fwd * sh) * inv).astype(np.float32))[:, None]
            + ((-t * ch) * inv).astype(np.float32)[:, None] * a
        )
        # Far beyond the raster the float maps would overflow remap's int16 range: clamp
        # to one cell outside, which is still outside.
        np.clip(rows, -1, self._raster.shape[0], out=rows)
        np.clip(cols, -1, self._raster.shape[1], out=cols)
        packed = cv2.remap(
            self._raster, cols, rows, cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=self._border
        )
        return GroundBand(row0, packed, t)
