"""Work units: chunks of consecutive frames of one session, rendered by any process.

:func:`render_chunk` is a picklable, pure-ish task: given a :class:`ChunkTask` it
renders the chunk's missing frames and writes each file atomically, so it can run
in a multiprocessing pool, under Dask, or twice without harm. A process keeps the
scene of its last session loaded (building a campus scene in pybullet takes a
while), keyed by the world's content hash, session, camera, step and renderer.
Levels of detail are picked once per block of :data:`LOD_BLOCK_FRAMES` frames of the
route (:func:`lod_block`), from all its frames, so a frame's bytes depend neither on
the worker count, the chunk size, nor on which frames a resumed run renders.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.files import atomic_write_bytes
from render.camera import CameraPose, CameraSpec
from render.files import frame_path
from render.nclt import frame_utimes, session_start_utime, world_to_ned
from render.png import encode_png
from render.renderer import RenderedFrame, SceneRenderer

__all__ = [
    "ChunkTask",
    "ChunkResult",
    "SessionFrames",
    "session_frames",
    "render_chunk",
    "frame_files",
    "load_world",
    "encode_depth_mm",
    "lod_block",
    "LOD_BLOCK_FRAMES",
]


@dataclass(frozen=True)
class ChunkTask:
    """Frames ``start:stop`` of one session, to be written under ``root``.

    Attributes:
        root: dataset folder (holds ``world.json``).
        world_sha256: hash of ``root/world.json`` (cache key; guards against a changed world).
        session: session name.
        start: first frame index (inclusive).
        stop: last frame index (exclusive).
        camera: intrinsics and mounting.
        step: frame spacing along the route, metres.
        depth: also write 16-bit depth PNGs.
        egl: render with the EGL plugin instead of TinyRenderer.
        utimes: the chunk's frame times, microseconds (so that complete chunks need no scene).
        rig: the rig's folder (:func:`common.layout.rig_folder`; ``lb3`` for NCLT's Ladybug3).
        camera_name: the camera's folder, ``Cam<k>``.
        yaw_offset: the camera's yaw, radians, counter-clockwise of the robot's heading.
        lod: level of detail (:class:`~render.renderer.SceneRenderer`), picked once per block of
            the route (:func:`lod_block`); False draws every part at full detail.
    """

    root: str
    world_sha256: str
    session: str
    start: int
    stop: int
    camera: CameraSpec
    step: float
    depth: bool = False
    egl: bool = False
    utimes: tuple[int, ...] = ()
    rig: str = "lb3"
    camera_name: str = "Cam5"
    yaw_offset: float = 0.0
    lod: bool = True


@dataclass(frozen=True)
class ChunkResult:
    """What :func:`render_chunk` did: frames rendered, and frames already complete."""

    session: str
    start: int
    stop: int
    rendered: int
    skipped: int


@dataclass(frozen=True, eq=False)
class SessionFrames:
    """The frames of one session: times, camera poses and their NCLT rows.

    Attributes:
        utimes: (N,) int64 microseconds.
        poses: N camera poses (world frame).
        ned: (N, 6) float64 NCLT ground-truth rows x, y, z, roll, pitch, yaw.
    """

    utimes: np.ndarray
    poses: tuple[CameraPose, ...]
    ned: np.ndarray


def session_frames(world, session: str, step: float, camera: CameraSpec, yaw_offset: float = 0.0) -> SessionFrames:
    """Frames of ``session`` at ``step`` metres, with the camera's height/pitch overrides.

    ``yaw_offset`` (radians, left of the heading) turns the camera poses; the NCLT rows
    stay the robot's (its heading, the camera's height and pitch), as in NCLT, where one
    ground truth serves all Ladybug cameras.
    """
    import worlds

    spec = world.session(session)
    track = worlds.session_track(world, session, step=step)
    n = len(track.along_m)
    height = np.full(n, camera.mount_height) if camera.mount_height is not None else np.asarray(track.height)
    pitch = np.full(n, camera.mount_pitch) if camera.mount_pitch is not None else np.asarray(track.pitch)
    xy = np.asarray(track.xy, dtype=np.float64)
    heading = np.asarray(track.heading, dtype=np.float64)
    yaw = heading + yaw_offset if yaw_offset else heading
    poses = tuple(
        CameraPose(float(xy[i, 0]), float(xy[i, 1]), float(height[i]), float(yaw[i]), float(pitch[i])) for i in range(n)
    )
    utimes = frame_utimes(session_start_utime(spec.date), track.along_m)
    return SessionFrames(utimes, poses, world_to_ned(xy, height, heading, pitch))


def load_world(path: Path):
    """Read and validate a ``world.json`` (bad JSON raises ``worlds.WorldError`` naming the file)."""
    import worlds

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise worlds.WorldError(f"{path}: not a UTF-8 text file") from None
    return worlds.World.from_json(text, source=str(path))


def frame_files(
    root: Path, session: str, utime: int, depth: bool, rig: str = "lb3", camera: str = "Cam5"
) -> list[Path]:
    """The files one frame of one camera writes (images, depth if asked, labels)."""
    kinds = ("images", "depth", "labels") if depth else ("images", "labels")
    return [frame_path(root, k, session, utime, rig, camera) for k in kinds]


def encode_depth_mm(depth_m: np.ndarray) -> np.ndarray:
    """(H, W) float32 metres -> (H, W) uint16 millimetres; 0 = no return (sky), saturates at 65535."""
    return np.clip(np.round(depth_m.astype(np.float64) * 1000.0), 0, 65535).astype(np.uint16)


def write_frame(
    root: Path, session: str, utime: int, frame: RenderedFrame, depth: bool, rig: str = "lb3", camera: str = "Cam5"
) -> None:
    """Write one frame's PNGs atomically; labels last."""
    paths = frame_files(root, session, utime, depth, rig, camera)
    atomic_write_bytes(paths[0], encode_png(frame.rgb), fsync=False)
    if depth:
        atomic_write_bytes(paths[1], encode_png(encode_depth_mm(frame.depth)), fsync=False)
    atomic_write_bytes(paths[-1], encode_png(frame.train_id), fsync=False)


#: Frames of a session that share one set of levels of detail: ``[k * LOD_BLOCK_FRAMES, (k + 1) * ...)``.
LOD_BLOCK_FRAMES = 16


def lod_block(i: int) -> slice:
    """The frames whose poses pick the levels of detail of frame ``i`` (its block of the route).

    Blocks are fixed stretches of the route, so a frame's levels (and bytes) depend neither on
    how the frames are cut into chunks nor on which of them a run renders.
    """
    k = i // LOD_BLOCK_FRAMES
    return slice(k * LOD_BLOCK_FRAMES, (k + 1) * LOD_BLOCK_FRAMES)


# Process-local cache: (key, renderer, frames). One session's scene at a time.
_STATE: dict[str, object] = {}


def _session_state(task: ChunkTask) -> tuple[SceneRenderer, SessionFrames]:
    key = (task.root, task.world_sha256, task.session, task.camera, task.egl, task.lod)
    if _STATE.get("key") != key:
        close_cached_renderer()
        import worlds

        world = load_world(Path(task.root) / "world.json")
        scene = worlds.build_scene(world, task.session)
        _STATE.update(key=key, world=world, renderer=SceneRenderer(scene, task.camera, egl=task.egl, lod=task.lod))
    # The cameras of one rig share the scene and differ only in their poses.
    frames_key = (task.step, task.yaw_offset)
    if _STATE.get("frames_key") != frames_key:
        frames = session_frames(_STATE["world"], task.session, task.step, task.camera, task.yaw_offset)
        _STATE.update(frames_key=frames_key, frames=frames)
    return _STATE["renderer"], _STATE["frames"]  # type: ignore[return-value]


def close_cached_renderer() -> None:
    """Close this process's cached renderer, if any (e.g. before exiting)."""
    r = _STATE.pop("renderer", None)
    if r is not None:
        r.close()
    _STATE.clear()


def render_chunk(task: ChunkTask) -> ChunkResult:
    """Render and write the frames of ``task`` that are not complete on disk yet.

    A frame is complete when all its files exist; since every file is written
    atomically an existing file is whole. Re-running a chunk is a no-op.
    """
    root = Path(task.root)
    if len(task.utimes) != task.stop - task.start:
        raise ValueError(f"chunk {task.session}[{task.start}:{task.stop}]: {len(task.utimes)} utimes given")
    pending = [
        i
        for i, ut in zip(range(task.start, task.stop), task.utimes, strict=True)
        if not all(p.is_file() for p in frame_files(root, task.session, ut, task.depth, task.rig, task.camera_name))
    ]
    if pending:
        renderer, frames = _session_state(task)
        if [int(frames.utimes[i]) for i in range(task.start, task.stop)] != list(task.utimes):
            raise ValueError(f"chunk {task.session}[{task.start}:{task.stop}]: frame times differ from the world's")
        block = None
        for i in pending:
            if task.lod and lod_block(i) != block:
                # Levels of detail from all the block's frames, not the pending ones: a resumed chunk matches.
                block = lod_block(i)
                renderer.select_lod(frames.poses[block])
            frame = renderer.render(frames.poses[i], want_depth=task.depth)
            write_frame(root, task.session, int(frames.utimes[i]), frame, task.depth, task.rig, task.camera_name)
    return ChunkResult(task.session, task.start, task.stop, len(pending), task.stop - task.start - len(pending))
