"""The dataset's on-disk paths.

Files are written with :mod:`common.files` (a temporary sibling, then
``os.replace``), so a killed run leaves either no file or a whole one; its
leftover temporary files are swept with :func:`common.files.sweep_temp_files`.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["CAMERA_SUBDIR", "frame_path"]

CAMERA_SUBDIR = Path("lb3") / "Cam5"


def frame_path(root: Path, kind: str, session: str, utime: int) -> Path:
    """``root/<kind>/<session>/lb3/Cam5/<utime>.png`` for kind images, labels or depth."""
    return Path(root) / kind / session / CAMERA_SUBDIR / f"{int(utime)}.png"
