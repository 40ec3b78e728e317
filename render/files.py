"""The dataset's on-disk paths: the one convention of :mod:`common.layout`, which ``s3g.datasets`` reads.

Files are written with :mod:`common.files` (a temporary sibling, then
``os.replace``), so a killed run leaves either no file or a whole one; its
leftover temporary files are swept with :func:`common.files.sweep_temp_files`.
"""

from __future__ import annotations

from common.layout import camera_subdir, frame_path

__all__ = ["CAMERA_SUBDIR", "frame_path"]

CAMERA_SUBDIR = camera_subdir()  # lb3/Cam5: NCLT's forward camera, the default rig's
