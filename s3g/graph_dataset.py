"""A session as scene graphs: label images on disk -> cached S2Gs with poses.

:func:`build_graph_dataset` reads a session through :func:`s3g.datasets.load_session`,
builds one :class:`~s3g.graph.SceneGraph` and the predefined-regions features
per frame and caches the result as one ``.npz`` (plain arrays, no pickle) under
``cache_dir``. The cache file name is a SHA-256 of everything the result
depends on: the session name, the label folder, the builder config (``merge``), a code version
(this module's format version plus the source text of the graph builder,
label maps and encodings), and per frame its utime, pose and the label file's name, size and
modification time. Any change there gives a new key, so a stale cache is never
reused. Cache files are written atomically (temp file + ``os.replace``).

With an ``executor`` the frames are built in chunks (:class:`GraphChunkTask`, run
by :func:`build_graph_chunk`) on its workers, which read the label PNGs from a
shared filesystem and send the graphs back; the result and the cache file are the
same as a serial build's. An executor is any object with
``map_unordered(fn, tasks) -> Iterator[(task_index, result)]``, such as those of
``experiments.executors`` (this package does not import them, nor dask).

Place labels are not cached: they come from a :class:`~s3g.places.PlaceGrid`
(``dataset.labels(grid)``), which belongs to the model, not the session.
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_open
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from common.source_hash import source_digest
from s3g.datasets import load_session
from s3g.encodings import predefined_regions
from s3g.errors import DatasetError
from s3g.file_checks import reject_non_finite, reject_unknown
from s3g.graph import SceneGraph, build_scene_graph
from s3g.label_io import read_label_png
from s3g.places import PlaceGrid

__all__ = [
    "GraphItem",
    "GraphDataset",
    "GraphChunkTask",
    "build_graph_dataset",
    "build_graph_chunk",
    "dataset_cache_key",
    "CACHE_FORMAT",
    "GRAPH_CHUNK_FRAMES",
]

CACHE_FORMAT = 1
#: Frames per executor task: at 616x808 a frame takes tens of ms, so a chunk is a second or more.
GRAPH_CHUNK_FRAMES = 64
# Modules whose source defines what a cached graph holds; editing one invalidates caches.
_BUILDER_MODULES = ("s3g.graph", "s3g.runs", "s3g.labels", "s3g.encodings", "s3g.label_io")
_NODE_FIELDS = ("category", "area", "bearing", "range", "code")


@dataclass(frozen=True, eq=False)
class GraphItem:
    """One frame of a graph dataset; an observation for :mod:`s3g.classifier`.

    Attributes:
        utime: capture time, int microseconds.
        pose: (6,) float64 x, y, z, roll, pitch, yaw (metres, radians).
        graph: the frame's scene graph.
        regions: (3, 7) float32 predefined-regions features of the label image.
    """

    utime: int
    pose: np.ndarray
    graph: SceneGraph
    regions: np.ndarray


@dataclass(frozen=True, eq=False)
class GraphDataset:
    """The frames of one session as scene graphs, in time order.

    Attributes:
        session: session name.
        merge: the builder's ``merge`` setting.
        items: one :class:`GraphItem` per frame.
        cache_path: the cache file read or written, or None.
    """

    session: str
    merge: bool | str
    items: tuple[GraphItem, ...]
    cache_path: Path | None = None

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, i):
        return self.items[i]

    def __iter__(self):
        return iter(self.items)

    @property
    def poses(self) -> np.ndarray:
        """(N, 6) float64 poses."""
        return np.array([it.pose for it in self.items], dtype=np.float64).reshape(-1, 6)

    @property
    def utimes(self) -> np.ndarray:
        """(N,) int64 frame times, microseconds."""
        return np.array([it.utime for it in self.items], dtype=np.int64)

    def labels(self, grid: PlaceGrid) -> np.ndarray:
        """(N,) int64 place class of each frame under ``grid``."""
        return grid.classify(self.poses[:, :2])


@dataclass(frozen=True)
class GraphChunkTask:
    """Label images to turn into scene graphs on a worker.

    Attributes:
        label_paths: absolute paths of trainId PNGs (seen by every worker).
        merge: passed to :func:`s3g.graph.build_scene_graph`.
    """

    label_paths: tuple[str, ...]
    merge: bool | str = True


def build_graph_chunk(task: GraphChunkTask) -> list[tuple[SceneGraph, np.ndarray]]:
    """Scene graph and (3, 7) float32 predefined-regions features of each label image of ``task``."""
    out = []
    for p in task.label_paths:
        ids = read_label_png(Path(p))
        out.append((build_scene_graph(ids, merge=task.merge), predefined_regions(ids)[0]))
    return out


def _build_items(frames, merge, executor, chunk_frames: int, bar) -> list[GraphItem]:
    if executor is None:
        items = []
        for f in frames:
            ((graph, regions),) = build_graph_chunk(GraphChunkTask((str(f.label_path),), merge))
            items.append(GraphItem(f.utime, f.pose, graph, regions))
            bar.update(1)
        return items
    if chunk_frames < 1:
        raise ValueError(f"chunk_frames: expected >= 1, got {chunk_frames}")
    starts = list(range(0, len(frames), chunk_frames))
    tasks = [
        GraphChunkTask(tuple(str(Path(f.label_path).resolve()) for f in frames[s : s + chunk_frames]), merge)
        for s in starts
    ]
    built: list = [None] * len(frames)
    for k, chunk in executor.map_unordered(build_graph_chunk, tasks):
        built[starts[k] : starts[k] + len(chunk)] = chunk
        bar.update(len(chunk))
    return [GraphItem(f.utime, f.pose, g, r) for f, (g, r) in zip(frames, built, strict=True)]


def _code_version() -> str:
    return source_digest(*_BUILDER_MODULES, salt=f"format={CACHE_FORMAT}")


def dataset_cache_key(session_data, merge: bool | str) -> str:
    """SHA-256 hex key of a loaded session's inputs plus the builder config and code version."""
    h = hashlib.sha256()
    folder = str(session_data.frames[0].label_path.parent.resolve()) if session_data.frames else ""
    h.update(
        json.dumps({"session": session_data.name, "merge": merge, "code": _code_version(), "labels": folder}).encode()
    )
    for f in session_data.frames:
        st = os.stat(f.label_path)
        h.update(f"{f.utime}|{f.label_path.name}|{st.st_size}|{st.st_mtime_ns}|".encode())
        h.update(np.ascontiguousarray(f.pose, dtype=np.float64).tobytes())
    return h.hexdigest()


def _pack(items: list[GraphItem]) -> dict[str, np.ndarray]:
    graphs = [it.graph for it in items]
    cat = lambda xs, shape, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(shape, dt)  # noqa: E731
    out = {
        "utime": np.array([it.utime for it in items], dtype=np.int64),
        "pose": np.array([it.pose for it in items], dtype=np.float64).reshape(-1, 6),
        "regions": np.array([it.regions for it in items], dtype=np.float32).reshape(-1, 3, 7),
        "size": np.array([[g.width, g.height] for g in graphs], dtype=np.int64).reshape(-1, 2),
        "n_nodes": np.array([g.num_nodes for g in graphs], dtype=np.int64),
        "n_edges": np.array([g.num_edges for g in graphs], dtype=np.int64),
        "centroid": cat([g.centroid for g in graphs], (0, 2), np.float64).reshape(-1, 2),
        "edge_index": cat([g.edge_index.T for g in graphs], (0, 2), np.int64).reshape(-1, 2),
        "edge_attr": cat([g.edge_attr for g in graphs], (0,), np.int64),
    }
    for name in _NODE_FIELDS:
        out[name] = cat([getattr(g, name) for g in graphs], (0,), np.int64)
    return out


def _unpack(z: dict[str, np.ndarray]) -> list[GraphItem]:
    n_ptr = np.concatenate([[0], np.cumsum(z["n_nodes"])])
    e_ptr = np.concatenate([[0], np.cumsum(z["n_edges"])])
    items = []
    for i in range(z["utime"].shape[0]):
        a, b, c, d = n_ptr[i], n_ptr[i + 1], e_ptr[i], e_ptr[i + 1]
        g = SceneGraph(
            width=int(z["size"][i, 0]),
            height=int(z["size"][i, 1]),
            centroid=z["centroid"][a:b],
            edge_index=np.ascontiguousarray(z["edge_index"][c:d].T),
            edge_attr=z["edge_attr"][c:d],
            **{name: z[name][a:b] for name in _NODE_FIELDS},
        )
        items.append(GraphItem(int(z["utime"][i]), z["pose"][i], g, z["regions"][i]))
    return items


_CACHE_KEYS = frozenset(
    {"utime", "pose", "regions", "size", "n_nodes", "n_edges", "centroid", "edge_index", "edge_attr", *_NODE_FIELDS}
)


def _check_cache(arrays: dict[str, np.ndarray], path: Path) -> None:
    """Raise DatasetError naming ``path`` for an unknown array or a non-finite float in the cache."""
    why = " in graph cache; delete it to rebuild"
    reject_unknown(arrays, _CACHE_KEYS, path, error=DatasetError)
    reject_non_finite(arrays, path, error=DatasetError, what=why)


def _write_atomic(path: Path, arrays: dict[str, np.ndarray]) -> None:
    with atomic_open(path) as fh:
        np.savez(fh, **arrays)


def build_graph_dataset(
    root: str | Path,
    session: str,
    *,
    merge: bool | str = True,
    labels_root: str | Path | None = None,
    cache_dir: str | Path | None = None,
    use_cache: bool = True,
    progress: bool = True,
    executor=None,
    chunk_frames: int = GRAPH_CHUNK_FRAMES,
    rig: str | None = None,
    camera: str | int = "Cam5",
) -> GraphDataset:
    """Build (or load from cache) the scene graphs of one session.

    Args:
        root: dataset root in NCLT layout.
        session: session name.
        merge: passed to :func:`s3g.graph.build_scene_graph`.
        labels_root: label folder mirroring ``images/`` (default ``root/labels``).
        cache_dir: cache folder; default ``root/cache/graphs``. An unwritable cache
            only warns: the dataset is still returned.
        use_cache: False builds from scratch and writes nothing.
        progress: show a tqdm bar (stderr) while building.
        executor: build chunks of frames on this executor's workers (see the module
            docstring); default: in this process, one frame after another.
        chunk_frames: frames per executor task.
        rig, camera: which rig's camera to read (:func:`s3g.datasets.load_session`; default lb3/Cam5).

    Raises:
        DatasetError: missing session pieces or a corrupt cache file.
        ImageError, LabelError: a bad label PNG (naming the file).
    """
    data = load_session(root, session, labels_root=labels_root, rig=rig, camera=camera)
    path = None
    if use_cache:
        cache = Path(cache_dir) if cache_dir is not None else Path(root) / "cache" / "graphs"
        path = cache / f"{session}-{dataset_cache_key(data, merge)[:32]}.npz"
        if path.is_file():
            try:
                with np.load(path, allow_pickle=False) as z:
                    arrays = {k: z[k] for k in z.files}  # each z[k] re-reads the file: read once
                _check_cache(arrays, path)
                return GraphDataset(session, merge, tuple(_unpack(arrays)), path)
            except (OSError, KeyError, ValueError) as exc:
                raise DatasetError(f"{path}: corrupt graph cache ({exc}); delete it to rebuild") from None
    with tqdm(total=len(data.frames), desc=f"graphs {session}", unit="img", disable=not progress, leave=False) as bar:
        items = _build_items(list(data.frames), merge, executor, chunk_frames, bar)
    if path is not None:
        try:
            _write_atomic(path, _pack(items))
        except OSError as exc:
            warnings.warn(f"graph cache {path} not written: {exc}", stacklevel=2)
            path = None
    return GraphDataset(session, merge, tuple(items), path)
