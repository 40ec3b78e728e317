"""One loader for real NCLT and synthetic sessions in the NCLT layout.

Layout under a dataset root::

    ground_truth/groundtruth_<session>.csv   # no header: utime,x,y,z,roll,pitch,yaw (NED, m, rad)
    images/<session>/lb3/Cam5/<utime>.png|.tiff
    labels/<session>/lb3/Cam5/<utime>.png    # Cityscapes trainIds (synthetic)

For real NCLT the labels are the user's segmenter output, in a separate folder
that mirrors ``images/``: ``LABEL_ROOT/<session>/lb3/Cam5/<utime>.png``.

Any camera of any rig loads the same way (:mod:`common.layout` is the one path
convention, which the renderer writes): ``camera="Cam0"`` reads NCLT's
``lb3/Cam0``, and ``rig="car-forward", camera="Cam0"`` reads
``<kind>/<session>/car-forward/Cam0/`` with the rig's own
``ground_truth/car-forward/groundtruth_<session>.csv``.

Example:
    >>> import numpy as np
    >>> parse_groundtruth_lines(["1,0,0,0,0,0,0", "2,nan,nan,nan,nan,nan,nan"])[2]
    1
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.layout import camera_subdir, frame_path, rig_meta_dir
from s3g.errors import DatasetError

__all__ = [
    "Frame",
    "SessionData",
    "CAMERA_SUBDIR",
    "camera_subdir",
    "frame_path",
    "groundtruth_path",
    "parse_groundtruth_lines",
    "read_groundtruth",
    "load_session",
]

CAMERA_SUBDIR = camera_subdir()  # lb3/Cam5: NCLT's forward camera
_IMAGE_EXTS = (".png", ".tiff", ".tif")
_COLUMNS = ("utime", "x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class Frame:
    """One camera frame of a session.

    Attributes:
        utime: capture time, int microseconds.
        pose: (6,) float64 ground-truth pose nearest in time: x, y, z, roll, pitch, yaw
            (metres, radians; x north, y east, z down).
        label_path: trainId PNG of this frame.
        image_path: RGB image of this frame, or None when the dataset has none.
    """

    utime: int
    pose: np.ndarray
    label_path: Path
    image_path: Path | None

    @property
    def xy(self) -> np.ndarray:
        """(2,) float64 planar position (x north, y east), metres."""
        return self.pose[:2]


@dataclass(frozen=True)
class SessionData:
    """The frames of one session, in time order.

    Attributes:
        name: session name, e.g. ``"2012-01-22"`` or ``"WI"``.
        frames: frames sorted by utime.
        skipped_nan_rows: ground-truth rows dropped because they held NaN.
        skipped_unmatched: frames dropped because no ground truth lay within ``max_dt_us``.
    """

    name: str
    frames: tuple[Frame, ...]
    skipped_nan_rows: int = 0
    skipped_unmatched: int = 0

    def __len__(self) -> int:
        return len(self.frames)

    def __iter__(self) -> Iterator[Frame]:
        return iter(self.frames)

    @property
    def utimes(self) -> np.ndarray:
        """(N,) int64 frame times, microseconds."""
        return np.array([f.utime for f in self.frames], dtype=np.int64)

    @property
    def poses(self) -> np.ndarray:
        """(N, 6) float64 frame poses."""
        return np.array([f.pose for f in self.frames], dtype=np.float64).reshape(-1, 6)


def groundtruth_path(root: str | Path, session: str, rig: str | None = None) -> Path:
    """Path of a session's ground-truth CSV under ``root``: ``ground_truth/[<rig>/]groundtruth_<session>.csv``."""
    return rig_meta_dir(Path(root) / "ground_truth", rig) / f"groundtruth_{session}.csv"


def parse_groundtruth_lines(lines: Iterable[str], source: str = "<lines>") -> tuple[np.ndarray, np.ndarray, int]:
    """Parse NCLT ground-truth CSV lines.

    Returns:
        ``(utime, poses, n_nan)``: (M,) int64 microseconds, sorted; (M, 6) float64
        x, y, z, roll, pitch, yaw; and the number of rows skipped because all six
        pose fields are NaN (how NCLT marks a gap).

    Raises:
        DatasetError: a row with other than 7 fields, a non-numeric field, or a
            NaN or infinite value in a row that is not a gap, naming the source,
            row (line number) and column.
    """
    utimes: list[int] = []
    rows: list[list[float]] = []
    n_nan = 0
    for lineno, line in enumerate(lines, start=1):
        line = line.strip()
        if not line:
            continue
        parts = line.split(",")
        if len(parts) != 7:
            raise DatasetError(f"{source}:{lineno}: expected 7 comma-separated fields, got {len(parts)}")
        try:
            t = float(parts[0])
            vals = [float(p) for p in parts[1:]]
        except ValueError:
            raise DatasetError(f"{source}:{lineno}: non-numeric field in {line[:60]!r}") from None
        if all(math.isnan(v) for v in vals) and math.isfinite(t):  # NCLT's marker of a gap in the solution
            n_nan += 1
            continue
        for col, v in zip(_COLUMNS, (t, *vals), strict=True):
            if not math.isfinite(v):
                raise DatasetError(f"{source}: row {lineno}, column {col}: expected a finite number, got {v}")
        utimes.append(int(round(t)))
        rows.append(vals)
    ut = np.array(utimes, dtype=np.int64)
    poses = np.array(rows, dtype=np.float64).reshape(-1, 6)
    order = np.argsort(ut, kind="stable")
    return ut[order], poses[order], n_nan


def read_groundtruth(path: str | Path) -> tuple[np.ndarray, np.ndarray, int]:
    """Read a ground-truth CSV; see :func:`parse_groundtruth_lines`."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: ground-truth file not found")
    with path.open("r", encoding="ascii", errors="replace") as fh:
        return parse_groundtruth_lines(fh, source=str(path))


def _utime_files(folder: Path, exts: tuple[str, ...]) -> dict[int, Path]:
    out: dict[int, Path] = {}
    for p in folder.iterdir():
        if p.suffix.lower() in exts and p.stem.isdigit():
            out[int(p.stem)] = p
    return out


def load_session(
    root: str | Path,
    session: str,
    *,
    labels_root: str | Path | None = None,
    max_dt_us: int = 500_000,
    require_images: bool = False,
    rig: str | None = None,
    camera: str | int = "Cam5",
) -> SessionData:
    """Load one session's frames in time order.

    Args:
        root: dataset root (NCLT layout).
        session: session name; its CSV is ``ground_truth/groundtruth_<session>.csv``.
        labels_root: folder mirroring ``images/`` with trainId PNGs; default ``root/labels``.
        max_dt_us: frames farther than this from every ground-truth row are dropped.
        require_images: raise when a labelled frame has no RGB image.
        rig: the rig's name or folder (None: NCLT's Ladybug3, ``lb3``; see :mod:`common.layout`).
        camera: ``Cam<k>`` or k (default Cam5, NCLT's forward camera).

    Raises:
        DatasetError: missing session, ground truth, label folder or images,
            naming the path; a malformed rig or camera name.
    """
    root = Path(root)
    try:
        sub = camera_subdir(rig, camera)
    except ValueError as exc:
        raise DatasetError(f"session {session!r}: {exc}") from None
    labels_dir = (Path(labels_root) if labels_root is not None else root / "labels") / session / sub
    images_dir = root / "images" / session / sub
    gt_file = groundtruth_path(root, session, rig)
    if not gt_file.is_file():
        raise DatasetError(f"session {session!r}: ground truth {gt_file} not found")
    if not labels_dir.is_dir():
        raise DatasetError(f"session {session!r}: label folder {labels_dir} not found")
    gt_t, gt_pose, n_nan = read_groundtruth(gt_file)
    if gt_t.size == 0:
        raise DatasetError(f"{gt_file}: no valid ground-truth rows")
    labels = _utime_files(labels_dir, (".png",))
    if not labels:
        raise DatasetError(f"session {session!r}: no label PNGs in {labels_dir}")
    images = _utime_files(images_dir, _IMAGE_EXTS) if images_dir.is_dir() else {}
    ts = np.array(sorted(labels), dtype=np.int64)
    if require_images:
        missing = [t for t in ts if int(t) not in images]
        if missing:
            raise DatasetError(f"session {session!r}: image for utime {missing[0]} not found in {images_dir}")
    # Nearest ground-truth row per frame.
    j = np.clip(np.searchsorted(gt_t, ts), 1, max(gt_t.size - 1, 1))
    if gt_t.size == 1:
        nearest = np.zeros_like(ts)
    else:
        left, right = gt_t[j - 1], gt_t[j]
        nearest = np.where(np.abs(ts - left) <= np.abs(right - ts), j - 1, j)
    dt = np.abs(gt_t[nearest] - ts)
    frames = tuple(
        Frame(int(t), gt_pose[k].copy(), labels[int(t)], images.get(int(t)))
        for t, k, d in zip(ts, nearest, dt, strict=True)
        if d <= max_dt_us
    )
    return SessionData(session, frames, skipped_nan_rows=n_nan, skipped_unmatched=int((dt > max_dt_us).sum()))
