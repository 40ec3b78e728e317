"""Standard metadata next to a rendered dataset: camera intrinsics, TUM poses, colour label companions.

Intrinsics and TUM poses are written by :func:`render.render_dataset`, colour companions by
``s3g render --color-labels``; none of it enters the manifest's content hash::

    camera/Cam5.json                              # K (OpenCV pixel convention), zero distortion
    camera/Cam5.yaml                              # the same as an OpenCV FileStorage YAML
    ground_truth/<session>.tum                    # timestamp tx ty tz qx qy qz qw (s, m; NED)
    labels_color/<session>/lb3/Cam5/<utime>_color.png   # Cityscapes palette (--color-labels)

A rig other than NCLT's Ladybug3 (:mod:`render.rigs`, :func:`common.layout.rig_meta_dir`) writes
``camera/<rig>/Cam<k>.json|.yaml`` and ``ground_truth/<rig>/<session>.tum``; its JSON, and that
of a Ladybug camera turned from the heading, also holds a ``mount`` block (height, pitch, yaw offset).

The colour companions live in their own folder so that ``labels/`` keeps only trainId PNGs.
K follows OpenCV (pixel centres at integer coordinates): ``cx = W/2 - 0.5``, one half
pixel less than :meth:`render.camera.CameraSpec.intrinsics`, which puts centres at c + 0.5.
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes, atomic_write_text
from common.layout import camera_subdir, rig_meta_dir
from common.trainids import CITYSCAPES_PALETTE
from render.camera import CameraSpec

__all__ = ["write_intrinsics", "write_tum", "write_color_labels", "tum_lines", "CAMERA_NAME"]

CAMERA_NAME = "Cam5"


def write_intrinsics(
    out: str | Path, camera: CameraSpec, name: str = CAMERA_NAME, rig: str | None = None, mount: dict | None = None
) -> tuple[Path, Path]:
    """Write ``camera/[<rig>/]<name>.json`` and ``.yaml``; returns both paths. ``mount`` joins the JSON."""
    folder = rig_meta_dir(Path(out) / "camera", rig)
    folder.mkdir(parents=True, exist_ok=True)
    k = camera.intrinsics()
    k[0, 2] -= 0.5
    k[1, 2] -= 0.5
    dist = np.zeros((1, 5))
    doc = {
        "camera": name,
        "model": "pinhole",
        "width": camera.width,
        "height": camera.height,
        "K": k.tolist(),
        "distortion_model": "plumb_bob",
        "D": dist[0].tolist(),
        "pixel_convention": "opencv: pixel centres at integer coordinates",
    }
    if mount is not None:
        doc["mount"] = mount
    pj = atomic_write_text(folder / f"{name}.json", json.dumps(doc, indent=2) + "\n")
    fs = cv2.FileStorage(".yaml", cv2.FILE_STORAGE_WRITE | cv2.FILE_STORAGE_MEMORY)
    fs.write("image_width", camera.width)
    fs.write("image_height", camera.height)
    fs.write("camera_matrix", k)
    fs.write("distortion_coefficients", dist)
    py = atomic_write_text(folder / f"{name}.yaml", fs.releaseAndGetString())
    return pj, py


def _quaternion(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """(N, 4) qx, qy, qz, qw of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=1,
    )


def tum_lines(utimes: np.ndarray, poses: np.ndarray) -> str:
    """TUM trajectory text of (N,) int64 microseconds and (N, 6) x, y, z, roll, pitch, yaw (NED, m, rad)."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 6)
    q = _quaternion(poses[:, 3], poses[:, 4], poses[:, 5])
    head = "# timestamp tx ty tz qx qy qz qw (seconds, metres; NED x north, y east, z down)\n"
    rows = [
        f"{int(t) // 1_000_000}.{int(t) % 1_000_000:06d} {p[0]:.6f} {p[1]:.6f} {p[2]:.6f} "
        f"{r[0]:.9f} {r[1]:.9f} {r[2]:.9f} {r[3]:.9f}"
        for t, p, r in zip(utimes, poses, q, strict=True)
    ]
    return head + "".join(r + "\n" for r in rows)


def write_tum(out: str | Path, session: str, utimes: np.ndarray, poses: np.ndarray, rig: str | None = None) -> Path:
    """Write ``ground_truth/[<rig>/]<session>.tum``."""
    folder = rig_meta_dir(Path(out) / "ground_truth", rig)
    folder.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(folder / f"{session}.tum", tum_lines(utimes, poses))


def write_color_labels(out: str | Path, session: str, rig: str | None = None, camera: str = CAMERA_NAME) -> int:
    """Write a Cityscapes-palette ``<utime>_color.png`` for every label PNG of ``session``; returns the count."""
    src = Path(out) / "labels" / session / camera_subdir(rig, camera)
    dst = Path(out) / "labels_color" / session / camera_subdir(rig, camera)
    dst.mkdir(parents=True, exist_ok=True)
    n = 0
    for p in sorted(src.glob("*.png")):
        if not p.stem.isdigit():
            continue
        lab = cv2.imread(str(p), cv2.IMREAD_UNCHANGED)
        if lab is None or lab.ndim != 2:
            raise ValueError(f"{p}: not a single-channel label PNG")
        ok, buf = cv2.imencode(".png", CITYSCAPES_PALETTE[lab][:, :, ::-1])
        atomic_write_bytes(dst / f"{p.stem}_color.png", buf.tobytes(), fsync=False)
        n += 1
    return n
