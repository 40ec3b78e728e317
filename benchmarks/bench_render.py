"""Rendering speed: label + RGB frames/s, the bare getCameraImage loop, writer overhead, 2 workers.

Usage::

    .venv/bin/python benchmarks/bench_render.py [--preset campus] [--frames 30] [--workers-frames 96]

Prints, for 616x808 and 308x404 on the preset's SU session (poses spread along the route):

* poses come in runs of 8 consecutive frames (1 m apart), as in a chunk;
* ``bare``: a loop of bare ``getCameraImage`` calls on the scene (every part loaded, no culling);
* ``render``: :meth:`SceneRenderer.render` (culling, ray-cast ground, compositing), no files;
* ``writer``: render + PNG encoding + atomic writes of RGB and labels, as ``render_chunk`` does;
* writer overhead = writer time / bare time - 1 (negative: faster than the bare loop);
* the speed-up of 2 worker processes over 1 on the same chunks (steady state: frames finished
  after every worker's first chunk, so the one-off scene load per worker is excluded);
* where the time goes: bare frame time with only one class of parts visible.

Timings are wall clock on a shared machine: other jobs make them noisy.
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
from render.chunks import ChunkTask, render_chunk, session_frames, write_frame  # noqa: E402
from render.files import CAMERA_SUBDIR  # noqa: E402


def _world(preset: str):
    try:
        return worlds.generate_world(worlds.WorldConfig.preset(preset), seed=0), preset
    except (ValueError, KeyError):
        print(f"preset {preset!r} not available; falling back to campus-small")
        return worlds.generate_world(worlds.WorldConfig.preset("campus-small"), seed=0), "campus-small"


def _time(fn, items) -> float:
    fn(items[0])
    t = time.perf_counter()
    for it in items:
        fn(it)
    return (time.perf_counter() - t) / len(items)


def bench_size(scene, poses, camera: CameraSpec, out: Path) -> None:
    for kind in ("images", "labels"):
        (out / kind / "SU" / CAMERA_SUBDIR).mkdir(parents=True, exist_ok=True)
    with SceneRenderer(scene, camera, cull=False) as bare_r, SceneRenderer(scene, camera) as r:
        items = list(enumerate(poses))
        # Interleave the three loops twice and keep the best of each: less noise from other jobs.
        best = {"bare": 1e9, "render": 1e9, "writer": 1e9}
        for _ in range(2):
            best["bare"] = min(best["bare"], _time(lambda it: bare_r.camera_image(it[1]), items))
            best["render"] = min(best["render"], _time(lambda it: r.render(it[1], want_depth=False), items))
            best["writer"] = min(
                best["writer"],
                _time(
                    lambda it: write_frame(out, "SU", 1_000_000 + it[0], r.render(it[1], want_depth=False), False),
                    items,
                ),
            )
    w, h = camera.width, camera.height
    print(
        f"  {w}x{h}: bare getCameraImage {1 / best['bare']:6.1f} fps ({best['bare'] * 1e3:6.1f} ms) | "
        f"render {1 / best['render']:6.1f} fps ({best['render'] * 1e3:6.1f} ms) | "
        f"writer {1 / best['writer']:6.1f} fps ({best['writer'] * 1e3:6.1f} ms) | "
        f"writer overhead {100 * (best['writer'] / best['bare'] - 1):+5.1f} % vs bare"
    )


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


def _warm_worker(task: ChunkTask, barrier) -> None:
    """Pool initializer: load the scene (by rendering the warm-up task), then wait for all."""
    cv2.setNumThreads(1)
    render_chunk(task)
    barrier.wait()


def bench_workers(world, n_frames: int, camera: CameraSpec, tmp: Path) -> None:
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
        pools = []
        for k in range(workers):  # one single-process pool per worker: each gets its own warm-up
            pools.append(ctx.Pool(1, initializer=_warm_worker, initargs=(warm[k], barrier)))
        barrier.wait()
        t = time.perf_counter()
        pending = [pools[k % workers].apply_async(render_chunk, (tk,)) for k, tk in enumerate(tasks)]
        n = sum(p.get().rendered for p in pending)
        rates[workers] = n / (time.perf_counter() - t)
        for pool in pools:
            pool.close()
            pool.join()
        print(f"  {workers} worker(s): {rates[workers]:.1f} frames/s ({n} frames)")
    print(f"  speed-up with 2 workers: {rates[2] / rates[1]:.2f}x (machine has {os.cpu_count()} cores, shared)")


def main() -> None:
    sys.stdout.reconfigure(line_buffering=True)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="campus")
    ap.add_argument("--frames", type=int, default=30, help="poses per timing loop")
    ap.add_argument("--workers-frames", type=int, default=96, help="frames for the worker speed-up")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    world, preset = _world(args.preset)
    t = time.perf_counter()
    scene = worlds.build_scene(world, "SU")
    print(
        f"preset {preset}, session SU: {len(scene.parts)} parts, {sum(len(p.faces) for p in scene.parts)} "
        f"triangles, ground raster {scene.ground.train_id.shape} ({time.perf_counter() - t:.1f} s to build)"
    )
    full = CameraSpec()
    frames = session_frames(world, "SU", 1.0, full)
    # Runs of 8 consecutive frames at spread-out places: what a chunk renders.
    starts = np.linspace(0, len(frames.poses) - 9, max(1, args.frames // 8)).astype(int)
    poses = [frames.poses[i + k] for i in starts for k in range(8)]
    with tempfile.TemporaryDirectory() as tmp:
        print("label + RGB frames/s, one process:")
        for cam in (full, CameraSpec(308, 404, full.focal_px / 2)):
            bench_size(scene, poses, cam, Path(tmp) / f"{cam.width}")
        print("where the bare frame time goes (616x808):")
        class_breakdown(scene, poses[::4], full)
        print("worker processes (616x808, writer incl. PNGs):")
        bench_workers(world, args.workers_frames, full, Path(tmp))


if __name__ == "__main__":
    main()
