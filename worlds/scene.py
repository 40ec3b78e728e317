"""Renderer-agnostic scene description: the contract between `worlds` and `render`.

A :class:`Scene` is what one session of a world looks like, as plain arrays: the
meshes standing on the ground (each with its Cityscapes trainId and colour), an
exact top-down raster of the flat ground (z = 0), sky colour and light. The
renderer needs nothing else from `worlds`.

Frames: world coordinates are right-handed, metres, z up; x points north and
y points west. (NCLT's NED frame is x north, y east, z down; `render` converts.)
Headings are radians, counter-clockwise from +x about +z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from worlds.errors import WorldError

__all__ = ["MeshLod", "MeshPart", "GroundMap", "Lighting", "Scene", "Track"]


@dataclass(frozen=True, eq=False)
class MeshLod:
    """A coarser mesh of a :class:`MeshPart` (one level of detail).

    Attributes:
        vertices: (V, 3) float32, world metres.
        faces: (F, 3) int32, counter-clockwise seen from outside.
        error_m: largest distance of its surface from the full-detail one, metres.
    """

    vertices: np.ndarray
    faces: np.ndarray
    error_m: float


@dataclass(frozen=True, eq=False)
class MeshPart:
    """One triangle mesh of a single class and colour.

    Attributes:
        name: unique, stable identifier (used e.g. as a mesh cache key).
        train_id: Cityscapes trainId the renderer emits for its pixels.
        vertices: (V, 3) float32, world metres.
        faces: (F, 3) int32 vertex indices, counter-clockwise seen from outside.
        rgba: (4,) float32 in 0..1, this session's appearance.
        texture: optional (h, w, 3) uint8 texture tiled over the part, or None.
        lods: coarser meshes of the part, level 1, 2, ... (errors growing); empty for most parts.
        closed: its faces bound closed solids standing on the ground (buildings), so no
            viewpoint above the ground sees a back face; a renderer may skip those.
    """

    name: str
    train_id: int
    vertices: np.ndarray
    faces: np.ndarray
    rgba: np.ndarray
    texture: np.ndarray | None = None
    lods: tuple[MeshLod, ...] = ()
    closed: bool = False


@dataclass(frozen=True, eq=False)
class GroundMap:
    """Exact top-down raster of the flat ground plane z = 0.

    Pixel (row, col) covers world x in [x0 + row*res, x0 + (row+1)*res) and
    y in [y0 + col*res, y0 + (col+1)*res). Outside the raster the ground is
    ``outside_train_id`` / ``outside_rgb``.

    Attributes:
        origin: (2,) float64 world (x0, y0) of the raster's corner, metres.
        resolution: metres per raster pixel.
        train_id: (H, W) uint8 Cityscapes trainId per cell (road 0, sidewalk 1, terrain 9, ...).
        rgb: (H, W, 3) uint8 colour per cell for this session.
        outside_train_id: trainId beyond the raster.
        outside_rgb: (3,) uint8 colour beyond the raster.
    """

    origin: np.ndarray
    resolution: float
    train_id: np.ndarray
    rgb: np.ndarray
    outside_train_id: int = 9
    outside_rgb: np.ndarray = field(default_factory=lambda: np.array([90, 120, 60], dtype=np.uint8))


@dataclass(frozen=True)
class Lighting:
    """How a session is lit and exposed (RGB only: no label depends on it).

    ``ambient`` and ``diffuse`` are TinyRenderer's Lambert coefficients (a pixel is
    ``albedo * (ambient + diffuse * max(0, n . l))``); the ray-cast ground uses the same
    formula. ``exposure``, ``white_balance`` and ``gamma`` are a per-frame tone curve applied
    to the finished RGB, ``out = 255 * min(1, exposure * wb_c * in / 255) ** gamma`` per
    channel (:meth:`tone_lut`).

    Attributes:
        ambient: in [0, 1].
        diffuse: sun intensity in [0, 1] (low when overcast).
        exposure: > 0, overall gain.
        white_balance: (3,) per-channel gains, each > 0.
        gamma: > 0 (1 = linear; above 1 darkens mid-tones, below 1 lifts them).

    Raises:
        WorldError: a value out of range, naming the field.
    """

    ambient: float = 0.6
    diffuse: float = 0.4
    exposure: float = 1.0
    white_balance: tuple[float, float, float] = (1.0, 1.0, 1.0)
    gamma: float = 1.0

    def __post_init__(self) -> None:
        for name in ("ambient", "diffuse", "exposure", "gamma"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise WorldError(f"lighting.{name}: must be a finite number, got {v!r}")
        for name in ("ambient", "diffuse"):
            if not 0 <= getattr(self, name) <= 1:
                raise WorldError(f"lighting.{name}: must be in [0, 1], got {getattr(self, name)!r}")
        for name in ("exposure", "gamma"):
            if getattr(self, name) <= 0:
                raise WorldError(f"lighting.{name}: must be > 0, got {getattr(self, name)!r}")
        wb = self.white_balance
        ok = isinstance(wb, tuple) and len(wb) == 3
        if not ok or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in wb):
            raise WorldError(f"lighting.white_balance: expected a tuple of 3 numbers, got {wb!r}")
        if not all(math.isfinite(v) and v > 0 for v in wb):
            raise WorldError(f"lighting.white_balance: every gain must be finite and > 0, got {wb!r}")

    @property
    def identity_tone(self) -> bool:
        """Whether the tone curve leaves every value as it is."""
        return self.exposure == 1 and self.gamma == 1 and all(v == 1 for v in self.white_balance)

    def tone_lut(self) -> np.ndarray:
        """(256, 3) uint8: the tone curve per channel (R, G, B), indexed by the input value."""
        v = np.arange(256, dtype=np.float64)[:, None] / 255.0
        g = self.exposure * np.asarray(self.white_balance, dtype=np.float64)[None, :]
        return np.round(255.0 * np.minimum(1.0, v * g) ** self.gamma).astype(np.uint8)


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything visible in one session of a world.

    Attributes:
        parts: meshes standing on (or above) the ground plane.
        ground: the flat ground raster.
        sky_rgb: (3,) uint8 background colour.
        light_dir: (3,) float64 unit vector pointing towards the light.
        lighting: ambient and sun intensity, exposure and white balance (default: flat, neutral).
        sky_texture: optional (Hs, Ws, 3) uint8 sky panorama (gradient and clouds) drawn instead of
            the flat ``sky_rgb``: row ``i`` at elevation ``(i + 0.5) / Hs * 90`` degrees, column ``j`` at
            azimuth ``(j + 0.5) / Ws * 360`` degrees counter-clockwise from +x; or None.
    """

    parts: tuple[MeshPart, ...]
    ground: GroundMap
    sky_rgb: np.ndarray
    light_dir: np.ndarray
    lighting: Lighting = field(default_factory=Lighting)
    sky_texture: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Track:
    """The camera trajectory of one session, one row per frame.

    Attributes:
        along_m: (N,) float64 nominal along-route distance, metres (0, step, 2*step, ...).
        xy: (N, 2) float64 camera position, world metres (with the session's drift).
        heading: (N,) float64 camera yaw, radians.
        height: (N,) float64 camera height above ground, metres.
        pitch: (N,) float64 camera pitch, radians, positive looking up.
    """

    along_m: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    height: np.ndarray
    pitch: np.ndarray
