"""The sky behind every frame: one colour, or a panorama looked up by each pixel's ray.

Sky pixels are packed like the renderer's frames, one uint32 per pixel holding R, G, B and
the sky's trainId, so compositing moves colour and class together.
"""

from __future__ import annotations

import math

import numpy as np

from render.camera import CameraPose, CameraSpec

__all__ = ["Sky", "SKY_TRAIN_ID"]

SKY_TRAIN_ID = 10


class Sky:
    """The sky of one scene through one camera.

    Args:
        camera: the camera (its ray slopes give each pixel's azimuth and elevation).
        rgb: (3,) uint8 flat sky colour, used when there is no panorama.
        panorama: optional (Hs, Ws, 3) uint8 equirectangular upper hemisphere: row 0 at the
            horizon, row Hs at the zenith; column 0 at heading 0, counter-clockwise.
        tone: optional (256, 3) uint8 tone curve applied to the colours once, here.

    Raises:
        ValueError: ``panorama`` is not (Hs, Ws, 3).
    """

    def __init__(
        self, camera: CameraSpec, rgb: np.ndarray, panorama: np.ndarray | None = None, tone: np.ndarray | None = None
    ) -> None:
        if panorama is not None and (
            np.ndim(panorama) != 3 or np.shape(panorama)[2] != 3 or min(np.shape(panorama)[:2]) < 1
        ):
            raise ValueError(f"scene.sky_texture: expected (Hs, Ws, 3) uint8, got shape {np.shape(panorama)}")
        sky = np.asarray(rgb, dtype=np.uint8)
        if tone is not None:
            sky = tone[sky, np.arange(3)]
        self._flat = np.array([[*sky, SKY_TRAIN_ID]], np.uint8).view(np.uint32)[0, 0]
        self._pano = None
        if panorama is not None:
            pano = np.asarray(panorama, dtype=np.uint8)
            pano = tone[pano, np.arange(3)] if tone is not None else pano
            tid = np.full(pano.shape[:2] + (1,), SKY_TRAIN_ID, np.uint8)
            self._pano = np.ascontiguousarray(np.concatenate([pano, tid], axis=2)).view(np.uint32)[..., 0]
            a, b = camera.ray_slopes()
            self._az, self._el = np.arctan(a), np.arctan(b)

    def pixels(self, pose: CameraPose, rows: int) -> np.ndarray:
        """Packed sky of the first ``rows`` image rows at ``pose``: a uint32 scalar (flat sky) or (rows, W)."""
        if self._pano is None:
            return self._flat
        # The panorama row of each image row's elevation, the column of each image column's azimuth.
        hs, ws = self._pano.shape
        el = (pose.pitch - self._el[:rows]) * (2 * hs / math.pi)
        az = (pose.heading - self._az) * (ws / (2 * math.pi))
        r = np.clip(el, 0, hs - 1).astype(np.intp)
        return np.take(np.take(self._pano, np.floor(az).astype(np.intp) % ws, axis=1), r, axis=0)
