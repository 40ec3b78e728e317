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

from dataclasses import dataclass, field

import numpy as np

__all__ = ["MeshLod", "MeshPart", "GroundMap", "Scene", "Track"]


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


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything visible in one session of a world.

    Attributes:
        parts: meshes standing on (or above) the ground plane.
        ground: the flat ground raster.
        sky_rgb: (3,) uint8 background colour.
        light_dir: (3,) float64 unit vector pointing towards the light.
    """

    parts: tuple[MeshPart, ...]
    ground: GroundMap
    sky_rgb: np.ndarray
    light_dir: np.ndarray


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
