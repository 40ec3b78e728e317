"""Camera intrinsics of a dataset's rig, read from its per-rig metadata (``camera/[<rig>/]Cam<k>.json``).

The renderer writes one JSON per camera (``render/metadata.py``; the layout is
:func:`common.layout.rig_meta_dir`): ``width``, ``height``, the 3x3 ``K`` in the OpenCV
pixel convention (pixel centres at integer coordinates, the convention of
:attr:`s3g.graph.SceneGraph.centroid`) and, for rigs other than NCLT's forward Cam5, a
``mount`` block whose ``pitch_deg`` is the camera's pitch (positive up; ``"track"``: the
session track's, nominally level). This module reads that file without importing the
renderer, so the rig-aware node code (:func:`s3g.encodings.rig_aware_graph`) works on any
dataset that ships it.

Example:
    >>> cam = CameraIntrinsics(width=80, height=60, fx=40.0, fy=40.0, cx=39.5, cy=29.5)
    >>> round(cam.hfov_deg, 1)
    90.0
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from common.layout import camera_name, rig_meta_dir
from s3g.errors import DatasetError

__all__ = ["CameraIntrinsics", "intrinsics_path", "read_intrinsics"]


@dataclass(frozen=True)
class CameraIntrinsics:
    """A pinhole camera: image size, focal lengths, principal point and pitch.

    Attributes:
        width: image width W, pixels.
        height: image height H, pixels.
        fx: horizontal focal length, pixels.
        fy: vertical focal length, pixels.
        cx: principal point x, pixels (OpenCV: pixel centres at integer coordinates).
        cy: principal point y, pixels (image rows grow downwards).
        pitch: camera pitch, radians, positive looking up (0: level).
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    pitch: float = 0.0

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1:
            raise ValueError(f"CameraIntrinsics: size must be >= 1 px, got {self.width}x{self.height}")
        for name in ("fx", "fy", "cx", "cy", "pitch"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"CameraIntrinsics.{name}: must be finite, got {getattr(self, name)!r}")
        if self.fx <= 0 or self.fy <= 0:
            raise ValueError(f"CameraIntrinsics: focal lengths must be > 0, got fx={self.fx}, fy={self.fy}")

    @property
    def hfov_deg(self) -> float:
        """Horizontal field of view, degrees."""
        return math.degrees(2.0 * math.atan(self.width / (2.0 * self.fx)))


def intrinsics_path(root: str | Path, rig: str | None = None, camera: str | int = "Cam5") -> Path:
    """``root/camera/[<rig>/]<camera>.json`` (``lb3`` rigs: ``root/camera/<camera>.json``)."""
    return rig_meta_dir(Path(root) / "camera", rig) / f"{camera_name(camera)}.json"


def read_intrinsics(root: str | Path, rig: str | None = None, camera: str | int = "Cam5") -> CameraIntrinsics:
    """The intrinsics of ``camera`` of ``rig`` in the dataset at ``root``.

    Raises:
        DatasetError: the file is missing or malformed, naming the file and the field.
    """
    try:
        path = intrinsics_path(root, rig, camera)
    except ValueError as exc:
        raise DatasetError(f"intrinsics of rig {rig!r}: {exc}") from None
    if not path.is_file():
        raise DatasetError(f"{path}: camera intrinsics not found (rendered datasets write them; see docs/rigs.md)")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise DatasetError(f"{path}: unreadable camera intrinsics ({exc})") from None
    if not isinstance(doc, dict):
        raise DatasetError(f"{path}: expected a JSON object, got {type(doc).__name__}")
    k = doc.get("K")
    if not (isinstance(k, list) and len(k) == 3 and all(isinstance(r, list) and len(r) == 3 for r in k)):
        raise DatasetError(f"{path}: K: expected a 3x3 matrix, got {k!r}")
    pitch_deg = (doc.get("mount") or {}).get("pitch_deg", "track")
    pitch = 0.0 if pitch_deg == "track" else pitch_deg
    try:
        return CameraIntrinsics(
            width=int(doc["width"]),
            height=int(doc["height"]),
            fx=float(k[0][0]),
            fy=float(k[1][1]),
            cx=float(k[0][2]),
            cy=float(k[1][2]),
            pitch=math.radians(float(pitch)),
        )
    except KeyError as exc:
        raise DatasetError(f"{path}: missing field {exc.args[0]!r}") from None
    except (TypeError, ValueError) as exc:
        raise DatasetError(f"{path}: bad camera intrinsics ({exc})") from None
