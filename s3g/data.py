"""PyTorch adapters: frames and scene graphs as ``torch.utils.data.Dataset``s, with their collate functions.

:class:`FrameDataset` serves the frames of one session (RGB, trainId labels,
depth when the dataset has it, pose and place class); :class:`TorchGraphDataset`
serves a :class:`~s3g.graph_dataset.GraphDataset`'s scene graphs as PyG-style
tensors. Both hold only paths and arrays (no open files), so they pickle and work
with ``DataLoader(num_workers=N)``. The default ``collate_fn`` of torch cannot
batch :class:`~s3g.datasets.Frame` or :class:`~s3g.graph_dataset.GraphItem`
objects; pass :func:`collate_frames` / :func:`collate_graphs`::

    loader = DataLoader(FrameDataset(DATA, "WI"), batch_size=8, num_workers=2, collate_fn=collate_frames)
    loader = DataLoader(TorchGraphDataset(build_graph_dataset(DATA, "WI")), batch_size=32,
                        num_workers=2, collate_fn=collate_graphs)

For PyTorch Geometric use :meth:`s3g.graph.SceneGraph.to_pyg` and PyG's own loader.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import torch
from torch.utils.data import Dataset

from s3g.datasets import CAMERA_SUBDIR, load_session
from s3g.errors import ImageError
from s3g.graph_dataset import GraphDataset
from s3g.label_io import read_label_png
from s3g.places import PlaceGrid

__all__ = ["FrameDataset", "TorchGraphDataset", "collate_frames", "collate_graphs"]


def _read_rgb(path: str) -> torch.Tensor:
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise ImageError(f"{path}: not a readable image")
    return torch.from_numpy(np.ascontiguousarray(img[:, :, ::-1].transpose(2, 0, 1)))


def _read_depth(path: str) -> torch.Tensor:
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if img is None or img.dtype != np.uint16 or img.ndim != 2:
        raise ImageError(f"{path}: expected a 16-bit single-channel depth PNG (millimetres)")
    return torch.from_numpy(img.astype(np.float32) / 1000.0)


class FrameDataset(Dataset):
    """The frames of one session, one dict per frame.

    An item holds:

    - ``utime``: int microseconds;
    - ``pose``: (6,) float64 x, y, z, roll, pitch, yaw (metres, radians; NED);
    - ``labels``: (H, W) uint8 trainIds;
    - ``rgb``: (3, H, W) uint8 RGB, or None when the dataset has no image;
    - ``depth``: (H, W) float32 metres (0 = sky), or None without a depth PNG;
    - ``place_class``: int, the frame's place class under ``grid``.

    Args:
        root: dataset root (NCLT layout, see :mod:`s3g.datasets`).
        session: session name.
        labels_root: label folder mirroring ``images/`` (default ``root/labels``).
        grid: place grid; default the 10x10 grid over this session's poses (pass
            the training grid for a test session).
        depth_root: depth folder mirroring ``images/`` (default ``root/depth``).
    """

    def __init__(
        self,
        root: str | Path,
        session: str,
        *,
        labels_root: str | Path | None = None,
        grid: PlaceGrid | None = None,
        depth_root: str | Path | None = None,
    ) -> None:
        data = load_session(root, session, labels_root=labels_root)
        depth_dir = (Path(depth_root) if depth_root is not None else Path(root) / "depth") / session / CAMERA_SUBDIR
        self.session = session
        self.grid = grid if grid is not None else PlaceGrid.from_poses(data.poses[:, :2])
        self.utimes = data.utimes
        self.poses = data.poses
        self.place_classes = self.grid.classify(self.poses[:, :2]).astype(np.int64)
        # Plain strings: cheap to pickle into each worker.
        self.label_paths = [str(f.label_path) for f in data.frames]
        self.image_paths = [None if f.image_path is None else str(f.image_path) for f in data.frames]
        self.depth_paths = [str(p) if (p := depth_dir / f"{f.utime}.png").is_file() else None for f in data.frames]

    def __len__(self) -> int:
        return len(self.label_paths)

    def __getitem__(self, i: int) -> dict:
        if not -len(self) <= i < len(self):
            raise IndexError(f"FrameDataset {self.session!r}: index {i} out of range 0..{len(self) - 1}")
        img, dep = self.image_paths[i], self.depth_paths[i]
        return {
            "utime": int(self.utimes[i]),
            "pose": torch.from_numpy(self.poses[i].copy()),
            "labels": torch.from_numpy(read_label_png(self.label_paths[i])),
            "rgb": None if img is None else _read_rgb(img),
            "depth": None if dep is None else _read_depth(dep),
            "place_class": int(self.place_classes[i]),
        }


def collate_frames(items: list[dict]) -> dict:
    """Batch :class:`FrameDataset` items: tensors stacked along a new first axis.

    ``rgb`` / ``depth`` are None in the batch when any item lacks them; frames of
    different sizes raise ``ValueError``.

    Returns:
        ``utime`` (B,) int64, ``pose`` (B, 6) float64, ``labels`` (B, H, W) uint8,
        ``rgb`` (B, 3, H, W) uint8 or None, ``depth`` (B, H, W) float32 or None,
        ``place_class`` (B,) int64.
    """
    if not items:
        raise ValueError("collate_frames: empty batch")
    shapes = {tuple(it["labels"].shape) for it in items}
    if len(shapes) > 1:
        raise ValueError(f"collate_frames: frames of different sizes {sorted(shapes)}")
    out = {
        "utime": torch.tensor([it["utime"] for it in items], dtype=torch.int64),
        "pose": torch.stack([it["pose"] for it in items]),
        "labels": torch.stack([it["labels"] for it in items]),
        "place_class": torch.tensor([it["place_class"] for it in items], dtype=torch.int64),
    }
    for key in ("rgb", "depth"):
        vals = [it[key] for it in items]
        out[key] = None if any(v is None for v in vals) else torch.stack(vals)
    return out


class TorchGraphDataset(Dataset):
    """The scene graphs of a :class:`~s3g.graph_dataset.GraphDataset`, one dict of tensors per frame.

    An item holds PyG-named tensors: ``x`` (N,) int64 node codes (0..188),
    ``category`` (N,) int64, ``edge_index`` (2, 2E) int64 and ``edge_attr`` (2E,)
    int64 in both directions (see :meth:`s3g.graph.SceneGraph.directed_edges`),
    ``regions`` (3, 7) float32, ``pose`` (6,) float64, ``y`` int (place class) and
    ``utime`` int.

    Args:
        graphs: the session's graph dataset (:func:`s3g.graph_dataset.build_graph_dataset`).
        grid: place grid; default the 10x10 grid over the session's poses.
    """

    def __init__(self, graphs: GraphDataset, grid: PlaceGrid | None = None) -> None:
        self.session = graphs.session
        self.grid = grid if grid is not None else PlaceGrid.from_poses(graphs.poses[:, :2])
        self.items = graphs.items
        self.place_classes = graphs.labels(self.grid).astype(np.int64)

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, i: int) -> dict:
        it = self.items[i]
        edge_index, edge_attr = it.graph.directed_edges()
        return {
            "x": torch.from_numpy(it.graph.code.copy()),
            "category": torch.from_numpy(it.graph.category.copy()),
            "edge_index": torch.from_numpy(edge_index),
            "edge_attr": torch.from_numpy(edge_attr),
            "regions": torch.from_numpy(np.asarray(it.regions, dtype=np.float32).copy()),
            "pose": torch.from_numpy(it.pose.copy()),
            "y": int(self.place_classes[i]),
            "utime": int(it.utime),
        }


def collate_graphs(items: list[dict]) -> dict:
    """Batch :class:`TorchGraphDataset` items into one disjoint graph, PyG's ``Batch`` layout.

    Node tensors are concatenated, ``edge_index`` is offset by each graph's first
    node, and ``batch`` (N_total,) int64 gives each node's graph; ``ptr`` (B + 1,)
    holds the node offsets. ``regions`` (B, 3, 7), ``pose`` (B, 6), ``y`` (B,) and
    ``utime`` (B,) are stacked.
    """
    if not items:
        raise ValueError("collate_graphs: empty batch")
    sizes = torch.tensor([it["x"].shape[0] for it in items], dtype=torch.int64)
    ptr = torch.zeros(len(items) + 1, dtype=torch.int64)
    ptr[1:] = torch.cumsum(sizes, 0)
    return {
        "x": torch.cat([it["x"] for it in items]),
        "category": torch.cat([it["category"] for it in items]),
        "edge_index": torch.cat([it["edge_index"] + ptr[k] for k, it in enumerate(items)], dim=1),
        "edge_attr": torch.cat([it["edge_attr"] for it in items]),
        "batch": torch.repeat_interleave(torch.arange(len(items)), sizes),
        "ptr": ptr,
        "regions": torch.stack([it["regions"] for it in items]),
        "pose": torch.stack([it["pose"] for it in items]),
        "y": torch.tensor([it["y"] for it in items], dtype=torch.int64),
        "utime": torch.tensor([it["utime"] for it in items], dtype=torch.int64),
    }
