"""The one path convention of a dataset in the NCLT layout, shared by the renderer and the loader.

NCLT stores its Ladybug3 frames as ``images/<session>/lb3/Cam<k>/<utime>.tiff``. A dataset of
this project extends that with one folder per rig, beside ``lb3``::

    images|labels|depth/<session>/<rig folder>/<camera>/<utime>.png
    ground_truth/[<rig folder>/]groundtruth_<session>.csv
    camera/[<rig folder>/]<camera>.json|.yaml

The rig folder is ``lb3`` for NCLT's own Ladybug3 (no rig, ``"lb3"``, or any rig named ``nclt-*``:
those rigs are cameras of the one Ladybug3, so they share its folder and its ground truth), and the
rig's name for every other rig. The ``lb3`` rig keeps NCLT's flat ``ground_truth/`` and ``camera/``;
another rig's pose and intrinsics files go one folder down, under its name.

Example:
    >>> camera_subdir("car-forward", 0).as_posix()
    'car-forward/Cam0'
    >>> frame_path("D", "labels", "WI", 5).as_posix()
    'D/labels/WI/lb3/Cam5/5.png'
    >>> rig_folder("nclt-ladybug"), rig_folder(None), rig_meta_dir("D", "ground-robot").as_posix()
    ('lb3', 'lb3', 'D/ground-robot')
"""

from __future__ import annotations

import re
from pathlib import Path

__all__ = [
    "NCLT_RIG_FOLDER",
    "DEFAULT_CAMERA",
    "rig_folder",
    "camera_name",
    "camera_subdir",
    "frame_path",
    "rig_meta_dir",
]

NCLT_RIG_FOLDER = "lb3"
DEFAULT_CAMERA = "Cam5"
_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*")
_CAMERA = re.compile(r"Cam\d+")


def rig_folder(rig: str | None = None) -> str:
    """The folder of ``rig`` under ``<kind>/<session>/``: ``lb3`` for None, ``lb3`` and ``nclt-*``.

    Raises:
        ValueError: a name that is not lower-case letters, digits, ``-`` and ``_``.
    """
    if rig is None or rig == NCLT_RIG_FOLDER or str(rig).startswith("nclt-"):
        return NCLT_RIG_FOLDER
    if not _NAME.fullmatch(str(rig)):
        raise ValueError(f"rig: expected a name of lower-case letters, digits, '-' and '_', got {rig!r}")
    return str(rig)


def camera_name(camera: str | int = DEFAULT_CAMERA) -> str:
    """``5`` or ``"Cam5"`` -> ``"Cam5"``.

    Raises:
        ValueError: anything else.
    """
    name = f"Cam{camera}" if isinstance(camera, int) and not isinstance(camera, bool) and camera >= 0 else camera
    if not isinstance(name, str) or not _CAMERA.fullmatch(name):
        raise ValueError(f"camera: expected Cam<k> or an index k >= 0, got {camera!r}")
    return name


def camera_subdir(rig: str | None = None, camera: str | int = DEFAULT_CAMERA) -> Path:
    """``<rig folder>/<camera>``, e.g. ``lb3/Cam5`` (the default) or ``car-forward/Cam0``."""
    return Path(rig_folder(rig)) / camera_name(camera)


def frame_path(
    root: str | Path, kind: str, session: str, utime: int, rig: str | None = None, camera: str | int = DEFAULT_CAMERA
) -> Path:
    """``root/<kind>/<session>/<rig folder>/<camera>/<utime>.png`` for kind images, labels or depth."""
    return Path(root) / kind / session / camera_subdir(rig, camera) / f"{int(utime)}.png"


def rig_meta_dir(base: str | Path, rig: str | None = None) -> Path:
    """Where a rig's per-rig files go under ``base`` (``ground_truth/``, ``camera/``): ``base`` for lb3."""
    folder = rig_folder(rig)
    return Path(base) if folder == NCLT_RIG_FOLDER else Path(base) / folder
