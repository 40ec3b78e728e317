"""Level-of-detail choices of :class:`render.renderer.SceneRenderer`, as pure functions on arrays.

Two things decide what a frame draws beyond the view frustum:

* each part's level of detail (:func:`lod_levels`): its coarsest mesh whose error
  (``MeshLod.error_m``) spans at most :data:`LOD_TOLERANCE_PX` pixels at the part's nearest
  point, and nothing when the whole part spans under :data:`SUBPIXEL_PX` pixels;
* back faces (:func:`facing_groups`, :func:`back_facing`): TinyRenderer draws no back face
  (``tests/render/test_raster.py``) but still spends time on each, and a closed solid's back
  faces are always behind its front faces. A building part is split into groups of faces by
  the axis its normals point along; a group whose every face turns its back on every pose of
  a block is left out (a roof seen from below, the far walls), which changes no pixel.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "LOD_TOLERANCE_PX",
    "SUBPIXEL_PX",
    "lod_levels",
    "facing_groups",
    "face_planes",
    "back_facing",
    "outside_view",
]

#: A part's coarser mesh is drawn where its error spans at most this many pixels.
LOD_TOLERANCE_PX = 1.0
#: A part whose bounding sphere spans fewer pixels than this is not drawn.
SUBPIXEL_PX = 1.0


def lod_levels(
    centres: np.ndarray, radii: np.ndarray, errors: np.ndarray, eyes: np.ndarray, focal_px: float, near: float
) -> np.ndarray:
    """Level of detail of each part for a set of camera positions.

    Args:
        centres: (P, 3) float64 bounding-sphere centres, metres.
        radii: (P,) float64 bounding-sphere radii, metres.
        errors: (P, L) float64 error of each level, metres (level 0 = 0; inf where a part has none).
        eyes: (N, 3) float64 camera positions, metres.
        focal_px: focal length, pixels.
        near: near clip plane, metres (the nearest distance counted).

    Returns:
        (P,) int64: the coarsest level whose error spans at most :data:`LOD_TOLERANCE_PX` pixels at
        the part's nearest point from any eye; -1 where the part spans under :data:`SUBPIXEL_PX`
        pixels from every eye.

    Example:
        >>> errs = np.array([[0.0, 0.1, 0.5]] * 3)
        >>> c = np.array([[10.0, 0, 0], [100.0, 0, 0], [3000.0, 0, 0]])
        >>> lod_levels(c, np.ones(3), errs, np.zeros((1, 3)), 400.0, 0.05).tolist()
        [0, 1, -1]
    """
    if not len(radii):
        return np.zeros(0, dtype=np.int64)
    dist = np.linalg.norm(centres[None, :, :] - np.asarray(eyes, np.float64).reshape(-1, 1, 3), axis=2).min(axis=0)
    nearest = np.maximum(dist - radii, near)
    ok = errors * focal_px <= LOD_TOLERANCE_PX * nearest[:, None]
    levels = (ok.shape[1] - 1 - np.argmax(ok[:, ::-1], axis=1)).astype(np.int64)  # the last allowed level
    levels[2 * radii * focal_px < SUBPIXEL_PX * dist] = -1
    return levels


def face_planes(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 4) float64 planes (unit normal, offset) of a mesh's faces; a point p is in front if n.p > offset."""
    t = np.asarray(vertices, np.float64)[np.asarray(faces)]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    norm = np.linalg.norm(n, axis=1)
    n = n / np.where(norm > 0, norm, 1.0)[:, None]
    return np.column_stack([n, np.einsum("ij,ij->i", n, t[:, 0])])


def facing_groups(vertices: np.ndarray, faces: np.ndarray) -> list[np.ndarray]:
    """Face indices grouped by the signed axis their normal points along most (+x, -x, ..., -z).

    Returns the non-empty groups, in axis order, each (F_g,) int64 ascending.
    """
    n = face_planes(vertices, faces)[:, :3]
    axis = np.argmax(np.abs(n), axis=1)
    key = 2 * axis + (n[np.arange(len(n)), axis] < 0)
    return [np.flatnonzero(key == k) for k in range(6) if np.any(key == k)]


def back_facing(planes: np.ndarray, eyes: np.ndarray, margin: float = 1e-3) -> bool:
    """Whether every face of ``planes`` ((F, 4), :func:`face_planes`) turns its back on every eye.

    ``margin`` (metres) keeps faces seen edge-on (the eye within it of their plane) drawn.
    """
    eyes = np.asarray(eyes, np.float64).reshape(-1, 3)
    return bool(np.all(eyes @ planes[:, :3].T - planes[:, 3] < -margin))


def outside_view(centres: np.ndarray, radii: np.ndarray, camera, pose) -> np.ndarray:
    """(B,) bool: bounding spheres wholly outside the view frustum of ``camera`` at ``pose``.

    Args:
        centres: (B, 3) float64 sphere centres, metres.
        radii: (B,) float64 sphere radii, metres.
        camera: the :class:`render.camera.CameraSpec` (side planes get a pixel of margin).
        pose: the :class:`render.camera.CameraPose`.
    """
    forward, right, down = pose.axes()
    rel = centres - np.array([pose.x, pose.y, pose.height])
    z, x, y = rel @ forward, rel @ right, rel @ down
    r = radii
    # Side planes through the eye, |x| <= z * hx etc. (a pixel of margin), as signed distances.
    hx, hy = (camera.width / 2 + 1) / camera.focal_px, (camera.height / 2 + 1) / camera.focal_px
    nx, ny = 1 / math.hypot(1, hx), 1 / math.hypot(1, hy)
    return (
        (z + r < camera.near)
        | (z - r > camera.far)
        | ((x - hx * z) * nx > r)
        | ((-x - hx * z) * nx > r)
        | ((y - hy * z) * ny > r)
        | ((-y - hy * z) * ny > r)
    )
