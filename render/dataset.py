"""Render sessions of a world into an NCLT-layout dataset: resumable, parallel, deterministic.

Layout under ``out`` (default rig ``nclt-cam5``; :mod:`common.layout` is the convention)::

    manifest.json                                # written last, with a content hash and the rigs
    world.json
    ground_truth/groundtruth_<session>.csv       # utime,x,y,z,roll,pitch,yaw (NED), no header
    images/<session>/lb3/Cam5/<utime>.png        # RGB
    labels/<session>/lb3/Cam5/<utime>.png        # Cityscapes trainIds
    depth/<session>/lb3/Cam5/<utime>.png         # optional, uint16 millimetres, 0 = sky

Another rig (:mod:`render.rigs`) on the same route adds its own folders beside ``lb3``:
``images|labels|depth/<session>/<rig>/Cam<k>/``, ``ground_truth/<rig>/groundtruth_<session>.csv``
and ``camera/<rig>/Cam<k>.json``; the ``nclt-*`` rigs are cameras of the one Ladybug3 and
write into ``lb3/`` (``nclt-ladybug`` adds Cam1-Cam4 beside Cam5).

Re-running checks every frame on disk (each PNG whole, of the camera's size and
kind: :func:`render.png.frame_png_ok`) and renders missing or damaged ones; every file is written atomically; and
since a frame depends only on the scene and its pose, the bytes do not depend on
the number of workers or on how often the run was interrupted.

The chunks (:class:`~render.chunks.ChunkTask`) run in worker processes of this
machine, or on any ``executor``: an object with ``map_unordered(fn, tasks) ->
Iterator[(task_index, result)]``, such as ``experiments.executors.DaskExecutor``
(this package imports neither experiments nor dask). Workers write the frames
straight into ``out`` (a shared filesystem on a cluster); this process writes the
manifest once every chunk has finished.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import multiprocessing as mp
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from common.files import atomic_write_text, sweep_temp_files
from common.layout import rig_meta_dir
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from render.camera import CameraSpec
from render.chunks import (
    ChunkTask,
    close_cached_renderer,
    frame_files,
    load_world,
    render_chunk,
    session_frames,
)
from render.manifest import (
    FORMAT,
    FORMAT_VERSION,
    content_sha256,
    label_map,
    manifest_rigs,
    rig_block,
    rig_conflict,
    session_block,
)
from render.metadata import write_intrinsics, write_tum
from render.nclt import ROBOT_SPEED_MPS, groundtruth_csv
from render.png import frame_png_ok
from render.rigs import DEFAULT_RIG, Rig, RigCamera, get_rig

__all__ = ["DatasetError", "DatasetSummary", "render_dataset", "CHUNK_FRAMES"]

CHUNK_FRAMES = 16


class DatasetError(ValueError):
    """The output folder cannot take this dataset (other world, other settings, unwritable)."""


@dataclass(frozen=True)
class DatasetSummary:
    """Result of :func:`render_dataset`.

    Attributes:
        root: the dataset folder.
        frames: frames per session.
        rendered: frames rendered by this call (the rest were already on disk).
        repaired: frames found on disk but damaged (truncated, corrupt, wrong size), re-rendered.
        content_sha256: the manifest's content hash.
    """

    root: Path
    frames: dict[str, int]
    rendered: int
    content_sha256: str
    repaired: int = 0


def _source(rig: Rig, camera: RigCamera) -> str:
    if rig.folder == "lb3":  # one Ladybug3, whichever nclt-* rig renders it
        return f"NCLT Ladybug3 {camera.name} at half scale (rotated 90 deg cw: 1232x1616, f 399.4 px)"
    return f"rig {rig.name}: {rig.description}"


def _settings(rig: Rig, step: float, depth: bool, egl: bool, lod: bool = True) -> dict:
    return {
        "rig": rig_block(rig, {c.name: _source(rig, c) for c in rig.cameras}),
        "render": {
            "step_m": float(step),
            "robot_speed_mps": ROBOT_SPEED_MPS,
            "depth": bool(depth),
            "depth_unit": "mm, z-depth along the optical axis, 0 = sky",
            # Level-of-detail frames come from render.raster (TinyRenderer's conventions), the rest from pybullet.
            "renderer": "egl" if egl else ("raster" if lod else "tinyrenderer"),
            "lod": "on" if lod and not egl else "off",
            "ground": "exact ray-plane intersection",
            "pose": "camera centre, NED (x north, y east, z down), yaw = -heading",
        },
    }


def _prepare_root(out: Path, world_text: str, settings: dict) -> dict:
    """Create ``out``; refuse a dataset of another world or other settings. Returns the old manifest."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise DatasetError(f"output folder {out}: cannot create it ({exc.strerror or exc})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise DatasetError(f"output folder {out}: not writable")
    wpath = out / "world.json"
    if wpath.is_file() and wpath.read_text(encoding="utf-8") != world_text:
        raise DatasetError(f"output folder {out}: holds a dataset of a different world ({wpath} differs)")
    old = {}
    mpath = out / "manifest.json"
    if mpath.is_file():
        try:
            old = json.loads(mpath.read_text(encoding="utf-8"))
        except ValueError:
            raise DatasetError(f"{mpath}: not valid JSON; delete it to re-create it") from None
        if old.get("render") != settings["render"]:
            raise DatasetError(
                f"output folder {out}: {mpath.name} was rendered with other render settings "
                f"({json.dumps(old.get('render'), sort_keys=True)[:120]})"
            )
        why = rig_conflict(manifest_rigs(old), settings["rig_name"], settings["rig"])
        if why:
            raise DatasetError(f"output folder {out}: {mpath.name}: {why}")
    try:
        atomic_write_text(wpath, world_text)
    except OSError as exc:
        raise DatasetError(f"output folder {out}: not writable ({exc.strerror or exc})") from None
    return old


def _results(tasks: list[ChunkTask], workers: int, executor):
    if executor is not None:
        for _, r in executor.map_unordered(render_chunk, tasks):
            yield r
    elif workers <= 1 or len(tasks) <= 1:
        try:
            yield from map(render_chunk, tasks)
        finally:
            close_cached_renderer()
    else:
        # spawn: every worker starts clean and builds its own pybullet client.
        with mp.get_context("spawn").Pool(workers, initializer=_init_worker) as pool:
            yield from pool.imap_unordered(render_chunk, tasks)


def _run(tasks: list[ChunkTask], workers: int, bar: tqdm, executor=None) -> int:
    """Run the chunks; the bar advances by a chunk's frames as each chunk finishes, wherever it ran."""
    rendered = 0
    for k, r in enumerate(_results(tasks, workers, executor), 1):
        rendered += r.rendered
        bar.update(r.rendered)
        bar.set_postfix_str(f"chunks {k}/{len(tasks)}", refresh=False)
    return rendered


def _init_worker() -> None:
    import cv2

    cv2.setNumThreads(1)


def render_dataset(
    world_path: str | Path,
    sessions: list[str] | tuple[str, ...],
    out: str | Path,
    *,
    camera: CameraSpec | None = None,
    rig: Rig | str | None = None,
    step: float = 1.0,
    workers: int | None = None,
    depth: bool = False,
    egl: bool = False,
    lod: bool = True,
    chunk_frames: int = CHUNK_FRAMES,
    progress: bool = True,
    executor=None,
) -> DatasetSummary:
    """Render ``sessions`` of the world in ``world_path`` into ``out`` (NCLT layout).

    Args:
        world_path: a ``world.json`` written by ``s3g world``.
        sessions: session names, e.g. ``["WI", "SP"]``.
        out: dataset folder; created if missing, resumed if it holds this world.
        camera: intrinsics/mounting of a one-camera ``nclt-cam5`` rig (lb3/Cam5), or None.
        rig: the rig (or preset name) whose cameras render; default ``nclt-cam5`` (NCLT Cam5 at
            half scale). Give ``camera`` or ``rig``, not both. A dataset holds any number of rigs.
        step: frame spacing along the route, metres.
        workers: worker processes (default: number of CPU cores); 1 renders in-process.
        depth: also write 16-bit depth PNGs in millimetres.
        egl: render with pybullet's EGL plugin (TinyRenderer stays the reference).
        lod: level of detail (coarser trees far away, sub-pixel parts left out), picked once per
            chunk; False renders every part at full detail. Recorded in the manifest (EGL: off).
        chunk_frames: consecutive frames per work unit.
        progress: show a tqdm bar (frames/s, ETA) on stderr.
        executor: run the chunks on this executor (e.g. a Dask cluster whose workers
            see ``out``) instead of local worker processes; ``workers`` is then unused.

    Raises:
        worlds.WorldError: bad world JSON or unknown session (both ValueErrors).
        DatasetError: the output folder is unwritable or holds another world / settings.
        render.CameraError: an unknown rig name.
    """
    if camera is not None and rig is not None:
        raise DatasetError("render_dataset: give camera or rig, not both")
    if camera is not None:
        rig = Rig(DEFAULT_RIG, (RigCamera("Cam5", camera),), get_rig(DEFAULT_RIG).description)
    elif not isinstance(rig, Rig):
        rig = get_rig(rig)
    if not (step > 0 and math.isfinite(step)):
        raise DatasetError(f"step: expected > 0 metres, got {step}")
    world_path = Path(world_path)
    if not world_path.is_file():
        raise DatasetError(f"world {world_path}: file not found")
    world = load_world(world_path)
    world_text = world.to_json()
    sessions = list(dict.fromkeys(sessions))
    if not sessions:
        raise DatasetError("sessions: none given")
    for name in sessions:
        world.session(name)  # raises WorldError naming the unknown session
    out = Path(out)
    settings = {**_settings(rig, step, depth, egl, lod), "rig_name": rig.name}
    cams = rig.cameras
    by_session = {  # a bad route fails here
        name: [session_frames(world, name, step, c.spec, c.yaw_offset) for c in cams] for name in sessions
    }
    old = _prepare_root(out, world_text, settings)
    digest = hashlib.sha256(world_text.encode()).hexdigest()
    sweep_temp_files(out)
    for c in cams:
        mount = None if rig.folder == "lb3" and not c.yaw_offset else _mount(c)
        write_intrinsics(out, c.spec, c.name, rig=rig.name, mount=mount)
    rigs = {**manifest_rigs(old), rig.name: settings["rig"]}

    blocks, tasks, all_frames, done, repaired = dict(old.get("sessions", {})), [], {}, 0, 0
    for name in sessions:
        frames = by_session[name][0]
        n = len(frames.utimes)
        gt = rig_meta_dir(out / "ground_truth", rig.name) / f"groundtruth_{name}.csv"
        gt.parent.mkdir(parents=True, exist_ok=True)
        text = groundtruth_csv(frames.utimes, frames.ned)  # the robot's pose: one for all cameras
        if not gt.is_file() or gt.read_text() != text:
            atomic_write_text(gt, text)
        write_tum(out, name, frames.utimes, frames.ned, rig=rig.name)  # the same poses in TUM format
        ut = [int(t) for t in frames.utimes]
        for c in cams:
            for kind in ("images", "labels") + (("depth",) if depth else ()):
                (out / kind / name / rig.folder / c.name).mkdir(parents=True, exist_ok=True)
            for s0 in range(0, n, chunk_frames):
                s1 = min(n, s0 + chunk_frames)
                whole = [_frame_whole(out, name, t, depth, c.spec, rig.folder, c.name) for t in ut[s0:s1]]
                repaired += sum(w is None for w in whole)
                missing = sum(not w for w in whole)
                done += (s1 - s0) - missing
                if missing:
                    task = ChunkTask(
                        str(out.resolve()), digest, name, s0, s1, c.spec, float(step), depth, egl, tuple(ut[s0:s1])
                    )
                    tasks.append(
                        dataclasses.replace(task, rig=rig.folder, camera_name=c.name, yaw_offset=c.yaw_offset, lod=lod)
                    )
        all_frames[name] = (n * len(cams), ut)
        held = blocks.get(name, {}).get("rigs", [DEFAULT_RIG] if name in blocks else [])
        blocks[name] = session_block(world.session(name), n, ut[0] if ut else 0, ut[-1] if ut else 0)
        blocks[name]["rigs"] = sorted({*held, rig.name})

    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    total = sum(n for n, _ in all_frames.values())
    with tqdm(
        total=total,
        initial=done,
        unit="frame",
        desc="render",
        disable=not progress,
        file=sys.stderr,
        dynamic_ncols=True,
        smoothing=0.1,
    ) as bar:
        rendered = _run(tasks, max(1, workers), bar, executor)
    sweep_temp_files(out)  # temp files of workers killed mid-write (their chunks ran again)

    files = {out / "world.json"}
    for name in sorted(blocks):
        for rname in blocks[name].get("rigs", [DEFAULT_RIG]):
            files.add(rig_meta_dir(out / "ground_truth", rname) / f"groundtruth_{name}.csv")
            folder = rigs[rname]["folder"]
            for cam in rigs[rname]["cameras"]:
                _, ut = all_frames.get(name, (0, None))
                if ut is None or rname != rig.name:  # an earlier run's: its frames are the label files on disk
                    ut = sorted(int(p.stem) for p in (out / "labels" / name / folder / cam).glob("*.png"))
                for t in ut:
                    files.update(frame_files(out, name, t, depth, folder, cam))
    digest_all = content_sha256(out, list(files))
    manifest = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "world": {
            "seed": int(world.seed),
            "preset": getattr(world.config, "name", None),
            "config": world.config.to_dict(),
            "world_json_sha256": digest,
        },
        "sessions": {k: blocks[k] for k in sorted(blocks)},
        "render": settings["render"],
        "rigs": {k: rigs[k] for k in sorted(rigs)},
        **_lb3_cam5(rigs),
        "label_map": label_map(),
        "content_sha256": digest_all,
    }
    atomic_write_text(out / "manifest.json", json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    return DatasetSummary(out, {k: blocks[k]["frames"] for k in sorted(blocks)}, rendered, digest_all, repaired)


def _mount(camera: RigCamera) -> dict:
    """The mounting block of a camera's intrinsics file (extrinsics: height, pitch, yaw offset)."""
    s = camera.spec
    return {
        "height_m": "track" if s.mount_height is None else s.mount_height,
        "pitch_deg": "track" if s.mount_pitch is None else math.degrees(s.mount_pitch),
        "yaw_offset_deg": math.degrees(camera.yaw_offset),
        "frame": "yaw counter-clockwise (left) of the robot's heading, pitch positive up",
    }


def _lb3_cam5(rigs: dict) -> dict:
    """The manifest's ``camera`` block (NCLT's forward camera, as before rigs), if the dataset holds lb3/Cam5."""
    for block in rigs.values():
        if block["folder"] == "lb3" and "Cam5" in block["cameras"]:
            return {"camera": {k: v for k, v in block["cameras"]["Cam5"].items() if k != "yaw_offset_deg"}}
    return {}


def _frame_whole(
    out: Path, session: str, utime: int, depth: bool, camera: CameraSpec, rig: str = "lb3", cam: str = "Cam5"
) -> bool | None:
    """True if every file of the frame is a whole PNG of the camera's size; False if some file is
    missing; None if one is damaged (its files are then removed, so that the chunk renders it again)."""
    paths = frame_files(out, session, utime, depth, rig, cam)
    if not all(p.is_file() for p in paths):
        return False
    kinds = ("rgb", "depth", "label") if depth else ("rgb", "label")
    if all(frame_png_ok(p, camera.width, camera.height, k) for p, k in zip(paths, kinds, strict=True)):
        return True
    for p in paths:
        p.unlink(missing_ok=True)
    return None
