"""Exact per-frame occlusion: the fraction of static-landmark pixels hidden by occluders.

A frame is rendered twice from the same pose: once with the occluder bodies
(people, cars, bicycles, ...) and once without them. A pixel is a *landmark
pixel* when the occluder-free render shows a static landmark class there
(building, wall, fence, pole, traffic light, traffic sign, vegetation), and it
is *hidden* when the full render shows an occluder there. Occluder classes never
belong to static geometry, so the count is exact, not estimated::

    ratio = hidden_px / landmark_px        (0 when the frame shows no landmark)

:func:`render_session` writes a session rendered from explicit poses (with the
measure, if asked) in the NCLT layout, and logs ``stress/occlusion_<session>.csv``
(``utime,ratio,landmark_px,hidden_px``, one row per frame) next to the frames.

Example:
    >>> import numpy as np
    >>> clean = np.array([[2, 2, 10, 8]], np.uint8)
    >>> full = np.array([[13, 2, 11, 11]], np.uint8)
    >>> occlusion_counts(clean, full)
    (3, 2)
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from common.files import atomic_write_text
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from render.camera import CameraPose, CameraSpec
from render.chunks import lod_block, write_frame
from render.files import CAMERA_SUBDIR
from render.nclt import groundtruth_csv, world_to_ned
from render.png import read_png
from render.renderer import RenderedFrame, SceneRenderer
from worlds.scene import Scene

__all__ = [
    "OCCLUDER_TRAIN_IDS",
    "LANDMARK_TRAIN_IDS",
    "OcclusionError",
    "without_occluders",
    "occlusion_counts",
    "occlusion_csv_path",
    "write_occlusion_csv",
    "read_occlusion_csv",
    "render_session",
    "composite_follow",
]

#: Dynamic classes: person, rider, car, truck, bus, train, motorcycle, bicycle.
OCCLUDER_TRAIN_IDS: frozenset[int] = frozenset(range(11, 19))
#: Static landmarks: building, wall, fence, pole, traffic light, traffic sign, vegetation.
LANDMARK_TRAIN_IDS: frozenset[int] = frozenset(range(2, 9))


class OcclusionError(ValueError):
    """A malformed occlusion log or mismatched inputs (shapes, poses vs times)."""


def _lut(ids: frozenset[int]) -> np.ndarray:
    lut = np.zeros(256, dtype=bool)
    lut[list(ids)] = True
    return lut


def without_occluders(scene: Scene, occluders: frozenset[int] = OCCLUDER_TRAIN_IDS) -> Scene:
    """``scene`` minus every part whose trainId is an occluder class (ground, sky, light kept)."""
    return dataclasses.replace(scene, parts=tuple(p for p in scene.parts if int(p.train_id) not in occluders))


def occlusion_counts(
    clean: np.ndarray,
    full: np.ndarray,
    landmarks: frozenset[int] = LANDMARK_TRAIN_IDS,
    occluders: frozenset[int] = OCCLUDER_TRAIN_IDS,
) -> tuple[int, int]:
    """(landmark_px, hidden_px) of one frame.

    Args:
        clean: (H, W) uint8 trainIds rendered without the occluders.
        full: (H, W) uint8 trainIds rendered with them, same pose.
        landmarks: static-landmark trainIds.
        occluders: occluder trainIds.
    """
    clean, full = np.asarray(clean), np.asarray(full)
    if clean.shape != full.shape or clean.ndim != 2:
        raise OcclusionError(f"occlusion: label images differ in shape ({clean.shape} vs {full.shape})")
    lm = _lut(landmarks)[clean]
    return int(lm.sum()), int((lm & _lut(occluders)[full]).sum())


def occlusion_csv_path(root: str | Path, session: str) -> Path:
    """``root/stress/occlusion_<session>.csv``."""
    return Path(root) / "stress" / f"occlusion_{session}.csv"


def write_occlusion_csv(
    path: str | Path, utimes: Sequence[int], landmark_px: Sequence[int], hidden_px: Sequence[int]
) -> Path:
    """Write the log atomically: header ``utime,ratio,landmark_px,hidden_px``, one row per frame."""
    if not len(utimes) == len(landmark_px) == len(hidden_px):
        raise OcclusionError("occlusion log: utimes, landmark_px and hidden_px differ in length")
    rows = ["utime,ratio,landmark_px,hidden_px"]
    for t, n, k in zip(utimes, landmark_px, hidden_px, strict=True):
        rows.append(f"{int(t)},{(k / n if n else 0.0):.6f},{int(n)},{int(k)}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, "\n".join(rows) + "\n")
    return path


def read_occlusion_csv(path: str | Path) -> dict[str, np.ndarray]:
    """The log as arrays: ``utime`` (N,) int64, ``ratio`` (N,) float64, ``landmark_px``/``hidden_px`` (N,) int64.

    Raises:
        OcclusionError: wrong header or a malformed row, naming the file and line.
        OSError: the file cannot be read.
    """
    path = Path(path)
    lines = path.read_text().splitlines()
    if not lines or lines[0].strip() != "utime,ratio,landmark_px,hidden_px":
        raise OcclusionError(f"{path}: line 1: expected header utime,ratio,landmark_px,hidden_px")
    cols: list[list[float]] = [[], [], [], []]
    for i, line in enumerate(lines[1:], start=2):
        parts = line.split(",")
        try:
            if len(parts) != 4:
                raise ValueError
            vals = [int(parts[0]), float(parts[1]), int(parts[2]), int(parts[3])]
        except ValueError:
            raise OcclusionError(
                f"{path}: line {i}: expected utime,ratio,landmark_px,hidden_px, got {line!r}"
            ) from None
        for c, v in zip(cols, vals, strict=True):
            c.append(v)
    return {
        "utime": np.array(cols[0], np.int64),
        "ratio": np.array(cols[1], np.float64),
        "landmark_px": np.array(cols[2], np.int64),
        "hidden_px": np.array(cols[3], np.int64),
    }


def composite_follow(
    frame: RenderedFrame, near: RenderedFrame, occluders: frozenset[int] = OCCLUDER_TRAIN_IDS
) -> RenderedFrame:
    """``frame`` with the occluder pixels of ``near`` that lie in front of it (both rendered with depth)."""
    tid = near.train_id
    mask = _lut(occluders)[tid] & ((frame.depth <= 0) | (near.depth < frame.depth))
    packed = frame.packed.copy()
    packed[mask] = near.packed[mask]
    return RenderedFrame(packed, np.where(mask, near.depth, frame.depth).astype(np.float32))


def render_session(
    root: str | Path,
    session: str,
    scene: Scene,
    poses: Sequence[CameraPose],
    utimes: Sequence[int],
    camera: CameraSpec,
    *,
    measure_occlusion: bool = False,
    clean_labels: str | Path | None = None,
    follow: Scene | None = None,
    progress: bool = True,
    lod_poses: Sequence[CameraPose] | None = None,
    lod: bool = False,
) -> np.ndarray | None:
    """Render one session from explicit poses into ``root`` (NCLT layout), optionally measuring occlusion.

    Writes ``ground_truth/groundtruth_<session>.csv``, ``images/`` and ``labels/`` PNGs (atomically,
    labels last) and, with ``measure_occlusion``, ``stress/occlusion_<session>.csv``.

    Args:
        root: dataset folder.
        session: session folder name.
        scene: the scene with its occluders.
        poses: N camera poses (world frame).
        utimes: (N,) frame times, microseconds.
        camera: intrinsics.
        measure_occlusion: also render each frame without the occluders and log the ratio.
        clean_labels: optional folder of ``<utime>.png`` trainIds already rendered from the same
            poses without these occluders (e.g. the occluder-free level of a sweep); frames found
            there are not rendered twice. Only valid when ``scene`` minus its occluders is that
            folder's scene.
        follow: occluders that move with the camera (e.g. a vehicle driving just ahead), in the
            camera's ground frame: x forward along the heading, y left, z up from the ground. Each
            frame renders them from the camera's height and pitch and composites them by depth.
        progress: tqdm bar on stderr.
        lod_poses: the whole route whose first ``len(poses)`` frames ``poses`` are (default
            ``poses``): each frame's levels of detail come from its block of this route
            (:func:`render.chunks.lod_block`), as the dataset writer picks them, so that a capped
            render of a session draws the same labels as the session's full render.
        lod: level of detail (:class:`render.renderer.SceneRenderer`); match the dataset's renders.

    Returns:
        (N,) float64 occlusion ratios when measured, else None.
    """
    if len(poses) != len(utimes):
        raise OcclusionError(f"session {session}: {len(poses)} poses but {len(utimes)} utimes")
    root = Path(root)
    for kind in ("images", "labels"):
        (root / kind / session / CAMERA_SUBDIR).mkdir(parents=True, exist_ok=True)
    p = np.array([[q.x, q.y, q.height, q.heading, q.pitch] for q in poses], dtype=np.float64).reshape(-1, 5)
    ned = world_to_ned(p[:, :2], p[:, 2], p[:, 3], p[:, 4])
    gt = root / "ground_truth" / f"groundtruth_{session}.csv"
    gt.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(gt, groundtruth_csv([int(t) for t in utimes], ned))
    clean_scene = without_occluders(scene) if measure_occlusion else None
    n_lm, n_hid = [], []
    bar = tqdm(
        total=len(poses),
        desc=f"render {session}",
        unit="frame",
        disable=not progress,
        file=sys.stderr,
        dynamic_ncols=True,
        leave=False,
    )
    static_clean = clean_scene is not None and len(clean_scene.parts) == len(scene.parts)
    clean_r: SceneRenderer | None = None  # built on first need: loading a campus takes seconds
    follow_r = SceneRenderer(follow, camera) if follow is not None else None
    route = list(poses) if lod_poses is None else list(lod_poses)
    if len(route) < len(poses):
        raise OcclusionError(
            f"session {session}: lod_poses has {len(route)} poses, fewer than the {len(poses)} rendered"
        )
    block = None
    with SceneRenderer(scene, camera, lod=lod) as full_r:
        try:
            for k, (pose, t) in enumerate(zip(poses, utimes, strict=True)):
                if lod_block(k) != block:
                    block = lod_block(k)
                    full_r.select_lod(route[block])
                    if clean_r is not None:
                        clean_r.select_lod(route[block])
                static = full_r.render(pose, want_depth=follow_r is not None)
                frame = static
                if follow_r is not None:
                    near = follow_r.render(CameraPose(0.0, 0.0, pose.height, 0.0, pose.pitch))
                    frame = composite_follow(static, near)
                if measure_occlusion:
                    cached = Path(clean_labels) / f"{int(t)}.png" if clean_labels is not None else None
                    if static_clean:  # no occluder in the scene itself: its render is the clean frame
                        clean = static.train_id
                    elif cached is not None and cached.is_file():
                        clean = read_png(cached)
                    else:
                        if clean_r is None:
                            clean_r = SceneRenderer(clean_scene, camera, lod=lod)
                            clean_r.select_lod(route[block])
                        clean = clean_r.render(pose, want_depth=False).train_id
                    a, b = occlusion_counts(clean, frame.train_id)
                    n_lm.append(a)
                    n_hid.append(b)
                write_frame(root, session, int(t), frame, depth=False)
                bar.update(1)
        finally:
            bar.close()
            for r in (clean_r, follow_r):
                if r is not None:
                    r.close()
    if not measure_occlusion:
        return None
    write_occlusion_csv(occlusion_csv_path(root, session), utimes, n_lm, n_hid)
    lm, hid = np.asarray(n_lm, np.float64), np.asarray(n_hid, np.float64)
    return np.divide(hid, lm, out=np.zeros_like(hid), where=lm > 0)
