"""PyBullet ground-truth semantic rendering of worlds into NCLT-layout datasets.

Data flows worlds -> render -> disk -> s3g: this package reads `worlds` scenes,
owns pybullet, and writes label PNGs plus NCLT pose CSVs; it never imports `s3g`.
"""

from render.camera import CameraError, CameraPose, CameraSpec
from render.chunks import ChunkResult, ChunkTask, render_chunk
from render.dataset import DatasetError, DatasetSummary, render_dataset
from render.renderer import SKY_TRAIN_ID, RenderedFrame, RenderError, SceneRenderer, egl_available


def pixel_code_digest() -> str:
    """16 hex digits over the source of every module of ``worlds`` and ``render``: the code that
    turns a world into pixels. Caches of rendered frames key on it, so a renderer change (say,
    a new rasterizer) re-renders instead of mixing old and new frames."""
    import importlib
    import pkgutil

    from common.source_hash import source_digest

    names = []
    for package in ("worlds", "render"):
        pkg = importlib.import_module(package)
        names += [package] + sorted(f"{package}.{m.name}" for m in pkgutil.iter_modules(pkg.__path__))
    return source_digest(*names)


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
    "pixel_code_digest",
]
