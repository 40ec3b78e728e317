"""Drawing a scene graph over its colourised label image (the paper's S2G figure).

Regions are filled with the 7-category palette, edges are drawn as lines between
node centroids and nodes as discs at the centroids, filled with their category
colour, ringed in white and labelled with their node index.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from common.files import atomic_write_bytes
from s3g.graph import SceneGraph
from s3g.labels import CATEGORY_PALETTE, to_categories

__all__ = ["draw_overlay", "write_png"]


def draw_overlay(train_ids: np.ndarray, graph: SceneGraph) -> np.ndarray:
    """Draw ``graph`` over the category colours of ``train_ids``.

    Args:
        train_ids: (H, W) uint8 trainIds the graph was built from. Not modified.
        graph: its scene graph (only ``centroid``, ``category`` and ``edge_index``
            are read, so any merge mode works).

    Returns:
        (H, W, 3) uint8 RGB image; void pixels are black.
    """
    rgb = CATEGORY_PALETTE[to_categories(train_ids)].copy()
    h, w = train_ids.shape
    scale = max(1.0, min(h, w) / 256)
    thick = max(1, round(2 * scale))
    radius = max(3, round(6 * scale))
    pts = np.round(graph.centroid).astype(int) if graph.num_nodes else np.zeros((0, 2), int)
    for i, j in graph.edge_index.T.tolist():
        cv2.line(rgb, tuple(pts[i]), tuple(pts[j]), (255, 255, 255), thick + 2, cv2.LINE_AA)
        cv2.line(rgb, tuple(pts[i]), tuple(pts[j]), (255, 40, 40), thick, cv2.LINE_AA)
    for k, (x, y) in enumerate(pts.tolist()):
        colour = tuple(int(c) for c in CATEGORY_PALETTE[graph.category[k]])
        cv2.circle(rgb, (x, y), radius + thick, (255, 255, 255), -1, cv2.LINE_AA)
        cv2.circle(rgb, (x, y), radius, colour, -1, cv2.LINE_AA)
        cv2.putText(
            rgb,
            str(k),
            (x + radius + 2, y - radius),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.35 * scale,
            (255, 255, 255),
            max(1, thick // 2),
            cv2.LINE_AA,
        )
    return rgb


def write_png(path: str | Path, rgb: np.ndarray) -> None:
    """Write an (H, W, 3) uint8 RGB image (or (H, W) uint8 grey) to ``path`` atomically.

    The PNG is encoded in memory, written to a temporary file in the same folder
    and moved into place, so a killed run leaves the old file or the new one.

    Raises:
        ValueError: a wrong shape or dtype.
        OSError: the folder cannot be created or written; the message names ``path``.
    """
    path = Path(path)
    if rgb.dtype != np.uint8 or not (rgb.ndim == 2 or (rgb.ndim == 3 and rgb.shape[2] == 3)):
        raise ValueError(f"write_png {path}: expected (H, W, 3) or (H, W) uint8, got {rgb.shape} {rgb.dtype}")
    img = rgb if rgb.ndim == 2 else cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
    ok, buf = cv2.imencode(".png", img)
    if not ok:
        raise ValueError(f"write_png {path}: PNG encoding failed")
    atomic_write_bytes(path, buf.tobytes())
