"""Rendering speed and label fidelity: the writer with level of detail against bare getCameraImage.

Usage::

    .venv/bin/python benchmarks/bench_render.py [--preset campus] [--frames 48] [--workers-frames 96]
    .venv/bin/python benchmarks/bench_render.py --quick        # few frames, 616x808 only: for iterating

Prints, for 616x808 (and 308x404 unless ``--quick``) on the preset's SU session:

* poses come in blocks of 16 consecutive frames (1 m apart) spread along the route: the
  stretches over which a chunk picks its levels of detail (:func:`render.chunks.lod_block`);
* ``bare``: a loop of bare ``getCameraImage`` calls on the full-detail scene (every part loaded,
  no culling, no level of detail): today's baseline;
* ``render``: :meth:`SceneRenderer.render` with level of detail (culling, ray-cast ground,
  the numba rasterizer of :mod:`render.raster` instead of TinyRenderer), no files;
* ``writer``: that render + PNG encoding + atomic writes of RGB and labels, as ``render_chunk``
  does (levels picked once per block, timed with it);
* label fidelity of the level-of-detail frames against full-detail renders (``--lod off``) of
  the same poses: the share of label pixels that differ, and the share of frames whose merged
  S2G (``s3g.graph.build_scene_graph``) is identical (same node codes, edges and edge codes), and
  the mean absolute RGB difference per channel (not a target: a check that colours look the same);
* the speed-up of 2 worker processes over 1 on the same chunks (steady state: frames finished
  after every worker's first chunk, so the one-off scene load per worker is excluded);
* where the time goes (not with ``--quick``): bare frame time with only one class visible.

It ends with one line::

    RESULT writer_fps=<f> bare_fps=<f> ratio=<f> workers2_speedup=<f> pixel_diff_pct=<f> graph_identical_pct=<f>

(616x808; ratio = writer / bare). Timings are wall clock on a shared machine: other jobs make
them noisy, so compare ratios from one run, and mind the load average it prints.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np
import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import worlds  # noqa: E402
from render import CameraSpec, SceneRenderer  # noqa: E402
from render.chunks import LOD_BLOCK_FRAMES, ChunkTask, lod_block, render_chunk, session_frames, write_frame  # noqa: E402
from render.files import CAMERA_SUBDIR  # noqa: E402
from s3g.graph import build_scene_graph  # noqa: E402


def _world(preset: str):
    try:
        return worlds.generate_world(worlds.WorldConfig.preset(preset), seed=0), preset
    except (ValueError, KeyError):
        print(f"preset {preset!r} not available; falling back to campus-small")
        return worlds.generate_world(worlds.WorldConfig.preset("campus-small"), seed=0), "campus-small"


_CPU: dict[str, float] = {}  # CPU seconds per item of the last _time call


def _time(fn, items) -> float:
    """Wall seconds per item (the CPU seconds of this process go to ``_CPU["last"]``)."""
    fn(items[0])
    t, c = time.perf_counter(), time.process_time()
    for it in items:
        fn(it)
    _CPU["last"] = (time.process_time() - c) / len(items)
    return (time.perf_counter() - t) / len(items)


def _same_graph(a: np.ndarray, b: np.ndarray) -> bool:
    ga, gb = build_scene_graph(a), build_scene_graph(b)
    return (
        np.array_equal(ga.code, gb.code)
        and np.array_equal(ga.edge_index, gb.edge_index)
        and np.array_equal(ga.edge_attr, gb.edge_attr)
    )


def fidelity(scene, poses: dict[int, object], all_poses, camera: CameraSpec) -> tuple[float, float, float]:
    """(% of label pixels that differ, % of frames with an identical merged S2G, mean absolute RGB
    difference per channel): level of detail (levels per block, as the writer picks them, drawn by
    the rasterizer) against full-detail TinyRenderer frames, same poses."""
    with SceneRenderer(scene, camera) as full, SceneRenderer(scene, camera, lod=True) as r:
        block, diff, same, rgb = None, 0, 0, 0.0
        for i, pose in poses.items():
            if lod_block(i) != block:
                block = lod_block(i)
                r.select_lod(all_poses[block])
            fa, fb = full.render(pose, want_depth=False), r.render(pose, want_depth=False)
            a, b = fa.train_id, fb.train_id
            diff += int(np.count_nonzero(a != b))
            same += _same_graph(a, b)
            rgb += float(np.abs(fa.rgb.astype(np.int16) - fb.rgb.astype(np.int16)).mean())
    n = len(poses)
    return 100.0 * diff / (n * camera.width * camera.height), 100.0 * same / n, rgb / n


def bench_size(scene, poses: dict[int, object], all_poses, camera: CameraSpec, out: Path) -> dict[str, float]:
    """Best-of-2 seconds per frame of the bare, render and writer loops (see the module docstring)."""
    for kind in ("images", "labels"):
        (out / kind / "SU" / CAMERA_SUBDIR).mkdir(parents=True, exist_ok=True)
    items = list(poses.items())
    with SceneRenderer(scene, camera, cull=False) as bare_r, SceneRenderer(scene, camera, lod=True) as r:
        state = {"block": None}

        def levels(i: int) -> None:  # once per block of the route, as render_chunk does
            if lod_block(i) != state["block"]:
                state["block"] = lod_block(i)
                r.select_lod(all_poses[state["block"]])

        def render(it):
            levels(it[0])
            return r.render(it[1], want_depth=False)

        def writer(it):
            write_frame(out, "SU", 1_000_000 + it[0], render(it), False)

        # Interleave the three loops twice and keep the best of each: less noise from other jobs.
        best = {"bare": 1e9, "render": 1e9, "writer": 1e9}
        cpu = dict(best)
        loops = {"bare": lambda it: bare_r.camera_image(it[1]), "render": render, "writer": writer}
        for _ in range(2):
            for name, fn in loops.items():
                state["block"] = None
                best[name] = min(best[name], _time(fn, items))
                cpu[name] = min(cpu[name], _CPU["last"])
    w, h = camera.width, camera.height
    print(
        f"  {w}x{h}: bare getCameraImage {1 / best['bare']:6.1f} fps ({best['bare'] * 1e3:6.1f} ms) | "
        f"render {1 / best['render']:6.1f} fps ({best['render'] * 1e3:6.1f} ms) | "
        f"writer {1 / best['writer']:6.1f} fps ({best['writer'] * 1e3:6.1f} ms) | "
        f"writer / bare {best['bare'] / best['writer']:4.2f}x"
    )
    # CPU time of this process: less sensitive to other jobs than wall clock (PNG writes and the OS aside).
    print(
        f"    CPU ms/frame: bare {cpu['bare'] * 1e3:.1f} | render {cpu['render'] * 1e3:.1f} | "
        f"writer {cpu['writer'] * 1e3:.1f} | writer / bare {cpu['bare'] / cpu['writer']:4.2f}x"
    )
    return best


def class_breakdown(scene, poses, camera: CameraSpec) -> None:
    with SceneRenderer(scene, camera, cull=False) as r:
        tids = np.array([p.train_id for p in scene.parts if len(p.faces)])
        rgba = r._rgba

        def show(mask):
            for i, uid in enumerate(r._bodies):
                a = rgba[i] if mask[i] else rgba[i][:3] + [0.0]
                pb.changeVisualShape(uid, -1, rgbaColor=a, physicsClientId=r._cid)

        show(np.zeros(len(tids), bool))
        empty = _time(lambda p: r.camera_image(p), poses)
        print(f"  empty frame {empty * 1e3:.1f} ms; extra ms per frame with only this class visible:")
        parts = []
        for t in np.unique(tids):
            show(tids == t)
            faces = sum(len(p.faces) for p in scene.parts if p.train_id == t)
            parts.append(f"{int(t)}: {(_time(lambda p: r.camera_image(p), poses) - empty) * 1e3:.1f} ms ({faces} tris)")
        print("    " + ", ".join(parts))


def _warm_worker(warm: list[ChunkTask], counter, barrier) -> None:
    """Pool initializer: load the scene by rendering this worker's own warm-up chunk (taken in
    turn from ``warm``, so that no worker finds its chunk already written), then wait for all."""
    cv2.setNumThreads(1)
    with counter.get_lock():
        k = counter.value
        counter.value += 1
    render_chunk(warm[k])
    barrier.wait()


def bench_workers(world, n_frames: int, camera: CameraSpec, tmp: Path) -> float:
    """Wall time of the same chunks with 1 and 2 worker processes, after every worker has
    loaded the scene (its one-off cost, seconds on campus, is left out)."""
    frames = session_frames(world, "SU", 1.0, camera)
    idx = np.linspace(0, len(frames.utimes) - 5, max(1, n_frames // 4)).astype(int)
    rates = {}
    ctx = mp.get_context("spawn")
    for workers in (1, 2):
        root = tmp / f"w{workers}"
        for kind in ("images", "labels"):
            (root / kind / "SU" / CAMERA_SUBDIR).mkdir(parents=True, exist_ok=True)
        (root / "world.json").write_text(world.to_json())

        def task(i: int, r: Path = root) -> ChunkTask:
            return ChunkTask(
                str(r), "bench", "SU", i, i + 4, camera, 1.0, utimes=tuple(int(t) for t in frames.utimes[i : i + 4])
            )

        # Each worker warms up on its own chunk near the end of the route.
        warm = [task(len(frames.utimes) - 4 * (k + 1)) for k in range(workers)]
        tasks = [task(int(i)) for i in idx]
        barrier = ctx.Barrier(workers + 1)
        # One pool handing out chunks as workers free up (as render_dataset does), not a fixed
        # round-robin share: chunks differ in cost along the route.
        with ctx.Pool(workers, initializer=_warm_worker, initargs=(warm, ctx.Value("i", 0), barrier)) as pool:
            barrier.wait()
            t = time.perf_counter()
            n = sum(r.rendered for r in pool.imap_unordered(render_chunk, tasks))
            rates[workers] = n / (time.perf_counter() - t)
        print(f"  {workers} worker(s): {rates[workers]:.1f} frames/s ({n} frames)")
    print(f"  speed-up with 2 workers: {rates[2] / rates[1]:.2f}x (machine has {os.cpu_count()} cores, shared)")
    return rates[2] / rates[1]


def main() -> None:
    sys.stdout.reconfigure(line_buffering=True)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="campus")
    ap.add_argument("--frames", type=int, default=48, help="poses per timing loop (blocks of 16)")
    ap.add_argument("--workers-frames", type=int, default=192, help="frames for the worker speed-up")
    ap.add_argument("--quick", action="store_true", help="16 frames, 616x808 only, no class breakdown")
    args = ap.parse_args()
    if args.quick:
        args.frames, args.workers_frames = 16, 48
    cv2.setNumThreads(1)
    world, preset = _world(args.preset)
    t = time.perf_counter()
    scene = worlds.build_scene(world, "SU")
    coarse = sum(len(p.lods[-1].faces) if p.lods else len(p.faces) for p in scene.parts)
    print(
        f"preset {preset}, session SU: {len(scene.parts)} parts, {sum(len(p.faces) for p in scene.parts)} "
        f"triangles ({coarse} at the coarsest level), ground raster {scene.ground.train_id.shape} "
        f"({time.perf_counter() - t:.1f} s to build); load average {os.getloadavg()[0]:.2f}"
    )
    full = CameraSpec()
    frames = session_frames(world, "SU", 1.0, full)
    # Whole blocks of consecutive frames at spread-out places: what the chunks render.
    blocks = max(1, args.frames // LOD_BLOCK_FRAMES)
    n_blocks = len(frames.poses) // LOD_BLOCK_FRAMES
    starts = np.linspace(0, n_blocks - 1, blocks).astype(int) * LOD_BLOCK_FRAMES
    poses = {int(i + k): frames.poses[i + k] for i in starts for k in range(LOD_BLOCK_FRAMES)}
    with tempfile.TemporaryDirectory() as tmp:
        print("label + RGB frames/s, one process (level of detail on; bare = full detail):")
        best = bench_size(scene, poses, frames.poses, full, Path(tmp) / f"{full.width}")
        if not args.quick:
            half = CameraSpec(308, 404, full.focal_px / 2)
            bench_size(scene, poses, session_frames(world, "SU", 1.0, half).poses, half, Path(tmp) / "308")
        pixel_diff, graph_same, rgb_diff = fidelity(scene, poses, frames.poses, full)
        print(
            f"label fidelity vs full detail (616x808, {len(poses)} frames): {pixel_diff:.3f} % of pixels differ, "
            f"{graph_same:.1f} % of merged S2Gs identical"
        )
        print(f"RGB vs full-detail TinyRenderer: mean abs difference {rgb_diff:.3f} (0..255, per channel)")
        if not args.quick:
            print("where the bare frame time goes (616x808, full detail):")
            class_breakdown(scene, list(poses.values())[::4], full)
        print("worker processes (616x808, writer incl. PNGs, level of detail on):")
        speedup = bench_workers(world, args.workers_frames, full, Path(tmp))
    print(f"load average {os.getloadavg()[0]:.2f} (1 min)")
    print(
        f"RESULT writer_fps={1 / best['writer']:.2f} bare_fps={1 / best['bare']:.2f} "
        f"ratio={best['bare'] / best['writer']:.3f} workers2_speedup={speedup:.3f} "
        f"pixel_diff_pct={pixel_diff:.4f} graph_identical_pct={graph_same:.2f}"
    )


if __name__ == "__main__":
    main()
