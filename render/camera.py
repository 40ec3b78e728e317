"""The pinhole camera: intrinsics, pose, and the exact pybullet matrices.

Defaults follow NCLT's forward camera, Ladybug3 Cam5. NCLT ships Cam5 frames at
1616 x 1232 (landscape); after the usual 90 degree clockwise rotation they are
1232 wide x 1616 high with fx = fy ~ 399.4 px (NCLT ``cam_params``, K_cam5).
Our default is the half-scale version: 616 x 808 portrait, f = 199.7 px, the
principal point at the image centre, the camera 1.5 m above the ground (the
height of the Ladybug on the Segway) looking level.

Pixel convention: pixel (row r, col c) covers ``[c, c+1) x [r, r+1)`` in image
coordinates and is sampled at its centre ``(c + 0.5, r + 0.5)``. TinyRenderer
samples at integer screen coordinates of a bottom-up frame buffer, i.e. at image
point ``(c, r + 1)``; :meth:`CameraSpec.projection_matrix` shifts the principal
point by half a pixel to compensate, so pybullet's pixels and the ray cast of
:mod:`render.ground` sample exactly the same rays (checked in the tests).

Camera frame: x right, y down, z forward (OpenCV). World: x north, y west, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["CameraSpec", "CameraPose", "CameraError", "NCLT_CAM5_FOCAL_HALF", "MAX_IMAGE_SIDE", "MAX_IMAGE_PIXELS"]

#: Largest image width or height, px (pybullet allocates the whole buffer; far beyond this it crashes).
MAX_IMAGE_SIDE = 8192
#: Largest width x height, pixels (16 Mi: 4096 x 4096).
MAX_IMAGE_PIXELS = 1 << 24

NCLT_CAM5_FOCAL_HALF = 199.7  # px: NCLT Cam5 fx = fy ~ 399.4 px at 1232 x 1616, halved.


class CameraError(ValueError):
    """Invalid camera parameters (size, focal length, clip planes)."""


@dataclass(frozen=True)
class CameraSpec:
    """Intrinsics and mounting of the forward camera.

    Attributes:
        width: image width, px (default 616, portrait like rotated NCLT Cam5).
        height: image height, px (default 808).
        focal_px: focal length fx = fy, px (default 199.7 = NCLT Cam5 at half scale).
        mount_height: camera height above ground, metres, overriding the track's
            per-frame height; None keeps the track's (1.5 m in `worlds`).
        mount_pitch: pitch, radians, positive up, overriding the track's; None keeps it.
        near: near clip plane, metres.
        far: far clip plane, metres; standing objects beyond it are not drawn
            (the flat ground itself extends to the horizon).
    """

    width: int = 616
    height: int = 808
    focal_px: float = NCLT_CAM5_FOCAL_HALF
    mount_height: float | None = None
    mount_pitch: float | None = None
    near: float = 0.05
    far: float = 250.0

    def __post_init__(self) -> None:
        if int(self.width) != self.width or int(self.height) != self.height or self.width < 2 or self.height < 2:
            raise CameraError(f"camera size: expected integers >= 2, got {self.width}x{self.height}")
        if max(self.width, self.height) > MAX_IMAGE_SIDE or self.width * self.height > MAX_IMAGE_PIXELS:
            raise CameraError(
                f"camera size: {self.width}x{self.height} exceeds the limit "
                f"({MAX_IMAGE_SIDE} px a side, {MAX_IMAGE_PIXELS} pixels)"
            )
        if not (self.focal_px > 0 and math.isfinite(self.focal_px)):
            raise CameraError(f"camera focal_px: expected > 0, got {self.focal_px}")
        if not (0 < self.near < self.far and math.isfinite(self.far)):
            raise CameraError(f"camera clip planes: expected 0 < near < far, got {self.near}, {self.far}")
        if self.mount_height is not None and not self.mount_height > 0:
            raise CameraError(f"camera mount_height: expected > 0 metres, got {self.mount_height}")

    @classmethod
    def from_fov(cls, width: int, height: int, vertical_fov_deg: float, **kwargs) -> CameraSpec:
        """Camera whose focal length gives ``vertical_fov_deg`` over ``height`` pixels."""
        if not 0 < vertical_fov_deg < 180:
            raise CameraError(f"camera vertical FOV: expected 0..180 degrees, got {vertical_fov_deg}")
        f = (height / 2) / math.tan(math.radians(vertical_fov_deg) / 2)
        return cls(width=width, height=height, focal_px=f, **kwargs)

    @property
    def cx(self) -> float:
        """Principal point x, px (image centre)."""
        return self.width / 2

    @property
    def cy(self) -> float:
        """Principal point y, px (image centre)."""
        return self.height / 2

    @property
    def vertical_fov_deg(self) -> float:
        """Vertical field of view, degrees."""
        return math.degrees(2 * math.atan(self.height / 2 / self.focal_px))

    def intrinsics(self) -> np.ndarray:
        """(3, 3) float64 K in the pixel-centre convention (centre of pixel c is c + 0.5)."""
        return np.array([[self.focal_px, 0, self.cx], [0, self.focal_px, self.cy], [0, 0, 1.0]])

    def ray_slopes(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-pixel ray slopes in the camera frame, ray = (a[c], b[r], 1).

        Returns:
            ``(a, b)``: (W,) and (H,) float64, a = (c + 0.5 - cx) / f (right),
            b = (r + 0.5 - cy) / f (down).
        """
        a = (np.arange(self.width) + 0.5 - self.cx) / self.focal_px
        b = (np.arange(self.height) + 0.5 - self.cy) / self.focal_px
        return a, b

    def projection_matrix(self, tiny_renderer: bool = True) -> list[float]:
        """The OpenGL projection for pybullet, column-major (16 floats), built from K.

        TinyRenderer samples image point (c, r + 1) for pixel (r, c); for it the
        principal point handed to OpenGL is shifted to (cx - 0.5, cy + 0.5) so that
        pixel (r, c) sees the ray through its centre. Real OpenGL (the EGL plugin)
        samples pixel centres itself: ``tiny_renderer=False`` gives the plain K.
        """
        w, h, f, n, fa = self.width, self.height, self.focal_px, self.near, self.far
        px, py = (self.cx - 0.5, self.cy + 0.5) if tiny_renderer else (self.cx, self.cy)
        p = np.array(
            [
                [2 * f / w, 0.0, 1 - 2 * px / w, 0.0],
                [0.0, 2 * f / h, 2 * py / h - 1, 0.0],
                [0.0, 0.0, -(fa + n) / (fa - n), -2 * fa * n / (fa - n)],
                [0.0, 0.0, -1.0, 0.0],
            ]
        )
        return p.T.ravel().tolist()

    def zbuffer_to_depth(self, zbuf: np.ndarray) -> np.ndarray:
        """OpenGL depth-buffer values in [0, 1] -> metric z-depth along the optical axis.

        Args:
            zbuf: (H, W) float32 as returned by ``getCameraImage``.

        Returns:
            (H, W) float32 metres; 1.0 (nothing drawn) maps to ``far``.
        """
        n, fa = self.near, self.far
        return (fa * n / (fa - (fa - n) * zbuf.astype(np.float64))).astype(np.float32)


@dataclass(frozen=True)
class CameraPose:
    """Where the camera is in one frame (world frame: x north, y west, z up).

    Attributes:
        x: metres.
        y: metres.
        height: metres above the ground plane z = 0.
        heading: yaw, radians, counter-clockwise from +x about +z.
        pitch: radians, positive looking up.
    """

    x: float
    y: float
    height: float
    heading: float
    pitch: float = 0.0

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(forward, right, down) unit vectors, each (3,) float64, world frame (no roll)."""
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        ch, sh = math.cos(self.heading), math.sin(self.heading)
        forward = np.array([cp * ch, cp * sh, sp])
        right = np.array([sh, -ch, 0.0])
        down = np.array([sp * ch, sp * sh, -cp])
        return forward, right, down

    def view_matrix(self) -> list[float]:
        """pybullet view matrix (column-major, 16 floats): OpenGL eye looking down -z."""
        forward, right, down = self.axes()
        up = -down
        eye = np.array([self.x, self.y, self.height])
        rot = np.stack([right, up, -forward])  # rows: eye-frame axes in world coordinates
        m = np.eye(4)
        m[:3, :3] = rot
        m[:3, 3] = -rot @ eye
        return m.T.ravel().tolist()
