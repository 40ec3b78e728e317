"""PyBullet ground-truth semantic rendering of worlds into NCLT-layout datasets.

Data flows worlds -> render -> disk -> s3g: this package reads `worlds` scenes,
owns pybullet, and writes label PNGs plus NCLT pose CSVs; it never imports `s3g`.
"""

from render.camera import CameraError, CameraPose, CameraSpec
from render.chunks import ChunkResult, ChunkTask, render_chunk
from render.dataset import DatasetError, DatasetSummary, render_dataset
from render.renderer import SKY_TRAIN_ID, RenderedFrame, RenderError, SceneRenderer, egl_available

__all__ = [
    "CameraError",
    "CameraPose",
    "CameraSpec",
    "ChunkResult",
    "ChunkTask",
    "render_chunk",
    "DatasetError",
    "DatasetSummary",
    "render_dataset",
    "SKY_TRAIN_ID",
    "RenderedFrame",
    "RenderError",
    "SceneRenderer",
    "egl_available",
]
