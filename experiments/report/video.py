"""A session as a video: RGB | colour labels | S2G overlay side by side, with a progress bar.

GIF is written with Pillow (a matplotlib dependency); MP4 needs the ``[video]``
extra (imageio with its ffmpeg plugin).
"""

from __future__ import annotations

import io
from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes
from common.progress import progress_bar
from experiments.report.overlay import draw_overlay
from s3g.datasets import load_session
from s3g.graph import build_scene_graph
from s3g.label_io import read_label_png
from s3g.labels import colorize_train_ids

__all__ = ["video_frame", "write_video", "BAR_ROWS"]

BAR_ROWS = 4  #: height of the progress bar under the panels, px


def video_frame(rgb: np.ndarray | None, train_ids: np.ndarray, k: int, n: int) -> np.ndarray:
    """One (H + BAR_ROWS, 3W, 3) uint8 RGB frame: the panels and a bar filled to (k + 1) / n."""
    h, w = train_ids.shape
    if rgb is None:
        rgb = np.zeros((h, w, 3), np.uint8)
    panels = np.concatenate(
        [rgb, colorize_train_ids(train_ids), draw_overlay(train_ids, build_scene_graph(train_ids))], 1
    )
    bar = np.full((BAR_ROWS, 3 * w, 3), 40, np.uint8)
    bar[:, : round(3 * w * (k + 1) / n)] = (255, 200, 0)
    return np.concatenate([panels, bar], 0)


def _frames(data: Path, session: str, every: int, progress: bool):
    frames = load_session(data, session).frames[::every]
    for k, f in enumerate(progress_bar(frames, desc=f"video {session}", unit="frame", disable=not progress)):
        rgb = None
        if f.image_path is not None:
            bgr = cv2.imread(str(f.image_path), cv2.IMREAD_COLOR)
            rgb = None if bgr is None else bgr[:, :, ::-1]
        yield video_frame(rgb, read_label_png(f.label_path), k, len(frames))


def write_video(
    data: str | Path, session: str, out: str | Path, *, fps: float = 5.0, every: int = 1, progress: bool = True
) -> int:
    """Write ``session`` of ``data`` to ``out`` (.gif or .mp4); returns the number of video frames.

    Raises:
        ValueError: another extension, or .mp4 without imageio[ffmpeg].
    """
    out = Path(out)
    ext = out.suffix.lower()
    if ext not in (".gif", ".mp4"):
        raise ValueError(f"--out {out}: expected a .gif or .mp4 file")
    if not fps > 0 or every < 1:
        raise ValueError(f"video: fps must be > 0 and every >= 1, got {fps}, {every}")
    if ext == ".mp4":
        try:
            import imageio.v2 as imageio
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ValueError(
                f"--out {out}: .mp4 needs imageio[ffmpeg] (pip install 's3g-testbed[video]'); or write a .gif"
            ) from None
        frames = list(_frames(Path(data), session, every, progress))
        tmp = out.with_name(f".{out.name}.part.mp4")
        imageio.mimwrite(tmp, frames, fps=fps, macro_block_size=1)
        tmp.replace(out)
        return len(frames)
    from PIL import Image

    images = [Image.fromarray(f) for f in _frames(Path(data), session, every, progress)]
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
    atomic_write_bytes(out, buf.getvalue())
    return len(images)
