"""Shareable maps: a session's scene-graph descriptors and poses in one file (``.s3gm``).

Container (little-endian; varints as in :mod:`s3g.codec`)::

    b"S3GM" | version (1) | flags | varint M | M x (varint L | L bytes: one s3g.codec descriptor)
            | M x (int64 utime, x, y, yaw) | CRC-32 of everything before it

``flags`` bit 0: poses stored as float32 (else float64); bit 1: edges dropped
(descriptors hold node codes only, coded as :data:`s3g.codec.NODES_ONLY`: no
topology bits; older maps with version-2 descriptors still decode). With float64 the stored x, y, yaw are the
session's values exactly; with float32 they are those values rounded to float32
and round-trip exactly as such. Each descriptor keeps its own CRC too, so a
corrupt file raises :class:`~s3g.errors.CodecError` naming the file and frame.
z, roll and pitch are not stored (a ground robot's map is planar): an imported
map's (M, 6) poses hold 0 there.

The imported :class:`MapData` items are observations for the classifiers
(:class:`~s3g.baselines.KNNClassifier`, :class:`~s3g.baselines.NBNNClassifier`
read only node codes) and carry poses for a place grid and a
:class:`~s3g.particle_filter.RouteMap` (:func:`route_map`).

Example:
    >>> import numpy as np
    >>> from s3g.graph import build_scene_graph
    >>> g = build_scene_graph(np.full((30, 40), 10, dtype=np.uint8))
    >>> m = decode_map(encode_map([g], np.array([5]), np.zeros((1, 6))))
    >>> m.utimes.tolist(), m.graphs[0].code.tolist() == g.code.tolist()
    ([5], True)
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_open
from s3g.codec import NODES_ONLY, GraphDescriptor, _read_varint, _varint, decode, encode
from s3g.errors import CodecError

__all__ = ["MAP_MAGIC", "MapItem", "MapData", "encode_map", "decode_map", "save_map", "load_map", "route_map"]

MAP_MAGIC = b"S3GM"
MAP_VERSION = 1
_F32, _NO_EDGES = 1, 2


@dataclass(frozen=True, eq=False)
class MapItem:
    """One map frame as an observation: ``graph`` is a :class:`GraphDescriptor`; no regions."""

    utime: int
    pose: np.ndarray
    graph: GraphDescriptor
    regions: None = None


@dataclass(frozen=True, eq=False)
class MapData:
    """An imported map: descriptors, (M,) int64 utimes and (M, 6) float64 poses."""

    graphs: tuple[GraphDescriptor, ...]
    utimes: np.ndarray
    poses: np.ndarray
    pose_precision: str = "float64"
    edges: bool = True

    @property
    def items(self) -> tuple[MapItem, ...]:
        return tuple(MapItem(int(t), p, g) for t, p, g in zip(self.utimes, self.poses, self.graphs, strict=True))

    def __len__(self) -> int:
        return len(self.graphs)

    def __iter__(self):
        return iter(self.items)

    def __getitem__(self, i):
        return self.items[i]


def _drop_edges(g) -> GraphDescriptor:
    d = GraphDescriptor.from_graph(g)
    return GraphDescriptor(d.width, d.height, d.code, np.zeros((2, 0), np.int64), np.zeros(0, np.int64))


def encode_map(
    graphs, utimes: np.ndarray, poses: np.ndarray, *, pose_precision: str = "float64", edges: bool = True
) -> bytes:
    """The ``.s3gm`` bytes of ``graphs`` with (M,) utimes and (M, >=6) or (M, 3) x, y, yaw poses.

    Raises:
        ValueError: mismatched lengths or an unknown ``pose_precision``.
        CodecError: a graph the codec rejects.
    """
    if pose_precision not in ("float64", "float32"):
        raise ValueError(f"encode_map: pose_precision must be 'float64' or 'float32', got {pose_precision!r}")
    graphs = list(graphs)
    utimes = np.asarray(utimes, dtype=np.int64).reshape(-1)
    poses = np.asarray(poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] not in (3, 6) or not len(graphs) == utimes.size == poses.shape[0]:
        raise ValueError(
            f"encode_map: {len(graphs)} graphs, {utimes.size} utimes and poses of shape {poses.shape} do not match"
        )
    xyyaw = poses if poses.shape[1] == 3 else poses[:, [0, 1, 5]]
    flags = (_F32 if pose_precision == "float32" else 0) | (0 if edges else _NO_EDGES)
    out = bytearray(MAP_MAGIC + bytes([MAP_VERSION, flags]) + _varint(len(graphs)))
    for g in graphs:
        blob = encode(g) if edges else encode(_drop_edges(g), NODES_ONLY)
        out += _varint(len(blob)) + blob
    fdt = "<f4" if flags & _F32 else "<f8"
    rec = np.zeros(len(graphs), dtype=[("utime", "<i8"), ("x", fdt), ("y", fdt), ("yaw", fdt)])
    rec["utime"], rec["x"], rec["y"], rec["yaw"] = utimes, xyyaw[:, 0], xyyaw[:, 1], xyyaw[:, 2]
    out += rec.tobytes()
    return bytes(out) + struct.pack("<I", zlib.crc32(out))


def decode_map(data: bytes, source: str = "<bytes>") -> MapData:
    """Decode ``.s3gm`` bytes.

    Raises:
        CodecError: wrong magic or version, truncated, CRC mismatch or a corrupt
            descriptor (naming ``source`` and the frame).
    """
    data = bytes(data)
    if len(data) < 4 or data[:4] != MAP_MAGIC:
        raise CodecError(f"{source}: not an s3g map (magic {data[:4]!r}, expected {MAP_MAGIC!r})")
    if len(data) < 4 + 2 + 1 + 4:
        raise CodecError(f"{source}: truncated map ({len(data)} bytes)")
    if data[4] != MAP_VERSION or data[5] > 3:
        raise CodecError(f"{source}: unsupported map version {data[4]} / flags 0x{data[5]:02x}")
    if zlib.crc32(data[:-4]) != struct.unpack("<I", data[-4:])[0]:
        raise CodecError(f"{source}: corrupt or truncated map (CRC-32 mismatch)")
    flags = data[5]
    try:
        m, pos = _read_varint(data, 6)
        graphs = []
        for k in range(m):
            length, pos = _read_varint(data, pos)
            if pos + length > len(data) - 4:
                raise CodecError(f"frame {k} runs past the end")
            graphs.append(decode(data[pos : pos + length]))
            pos += length
    except CodecError as exc:
        raise CodecError(f"{source}: corrupt map: {exc}") from None
    fdt = "<f4" if flags & _F32 else "<f8"
    dt = np.dtype([("utime", "<i8"), ("x", fdt), ("y", fdt), ("yaw", fdt)])
    if len(data) - 4 - pos != m * dt.itemsize:
        raise CodecError(f"{source}: corrupt map: pose block of {len(data) - 4 - pos} bytes for {m} frames")
    rec = np.frombuffer(data[pos:-4], dtype=dt)
    poses = np.zeros((m, 6), dtype=np.float64)
    poses[:, 0], poses[:, 1], poses[:, 5] = rec["x"], rec["y"], rec["yaw"]
    return MapData(
        graphs=tuple(graphs),
        utimes=rec["utime"].astype(np.int64),
        poses=poses,
        pose_precision="float32" if flags & _F32 else "float64",
        edges=not flags & _NO_EDGES,
    )


def save_map(path: str | Path, dataset, *, every: int = 1, pose_precision: str = "float64", edges: bool = True) -> int:
    """Write every ``every``-th frame of a graph dataset (items with graph, utime, pose) to ``path``; bytes."""
    if every < 1:
        raise ValueError(f"save_map: every must be >= 1, got {every}")
    items = list(dataset)[::every]
    data = encode_map(
        [it.graph for it in items],
        np.array([it.utime for it in items], dtype=np.int64),
        np.array([it.pose for it in items], dtype=np.float64).reshape(-1, 6),
        pose_precision=pose_precision,
        edges=edges,
    )
    with atomic_open(Path(path)) as fh:
        fh.write(data)
    return len(data)


def load_map(path: str | Path) -> MapData:
    """Read a ``.s3gm`` file; ``graphs, utimes, poses`` are its fields.

    Raises:
        CodecError: a bad file (naming it); OSError: an unreadable one.
    """
    return decode_map(Path(path).read_bytes(), str(path))


def route_map(data: MapData, place: np.ndarray, num_classes: int):
    """A :class:`~s3g.particle_filter.RouteMap` over the map's frames (along-track distance from x, y)."""
    from s3g.particle_filter import RouteMap

    xy = data.poses[:, :2]
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))]) if len(xy) else np.zeros(0)
    return RouteMap(along, np.asarray(place, dtype=np.int64), num_classes)
