"""Scale-out overhead: render frames/s on local worker processes vs a Dask LocalCluster, at equal workers.

Usage::

    .venv/bin/python benchmarks/bench_scale.py [--preset campus-small] [--size 308x404] [--frames 96]
        [--workers 1,2] [--repeats 2] [--chunk 16]

For each worker count N it keeps two executors warm (N spawned processes of
``experiments.executors.LocalProcessExecutor``; a ``LocalCluster`` of N one-thread
worker processes), then times ``render.render_dataset`` of the same frames into a
fresh folder on each, alternating, ``--repeats`` times. A run includes each worker
loading the session's scene, as a fresh job does, but not starting the executor
(printed separately). It prints frames/s (best and median of the repeats), the
Dask overhead = t_dask / t_local - 1 of the best runs (target <= 10 %), and checks
that both outputs have the same content hash.

Since whole-render timings on a loaded machine swing by more than the overhead
itself, it also measures the executors' own cost two load-robust ways: the CPU
seconds per frame of the whole process tree (client, scheduler, nannies, workers;
psutil, which dask.distributed installs), and the wall time per task of
``--dispatch`` empty tasks, as a share of the mean chunk time.

Timings are wall clock on a shared machine: other jobs make them noisy (the load
average is printed next to them).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import cv2  # noqa: E402

import worlds  # noqa: E402
from experiments.cli.render import parse_size  # noqa: E402
from experiments.executors import DaskExecutor, LocalProcessExecutor  # noqa: E402
from render import CameraSpec, render_dataset  # noqa: E402
from render.camera import NCLT_CAM5_FOCAL_HALF  # noqa: E402


def _step_for(world, session: str, frames: int) -> float:
    """Frame spacing giving about ``frames`` frames on ``session``'s route."""
    length = float(worlds.session_track(world, session, step=1.0).along_m[-1])
    return max(0.05, length / max(1, frames - 1))


def _tree_cpu() -> float:
    """User + system CPU seconds of this process and all its live descendants."""
    import psutil

    total = 0.0
    me = psutil.Process()
    for p in [me, *me.children(recursive=True)]:
        try:
            t = p.cpu_times()
            total += t.user + t.system
        except psutil.Error:  # exited meanwhile
            pass
    return total


def _time_render(
    world_json: Path, session: str, camera: CameraSpec, step: float, chunk: int, executor, scratch: Path
) -> tuple[float, float, int, str]:
    """(wall s, CPU s of the process tree, frames, content hash) of one render into a fresh folder."""
    out = Path(tempfile.mkdtemp(dir=scratch))
    c, t = _tree_cpu(), time.perf_counter()
    s = render_dataset(
        world_json, [session], out, camera=camera, step=step, chunk_frames=chunk, executor=executor, progress=False
    )
    dt, dc = time.perf_counter() - t, _tree_cpu() - c
    shutil.rmtree(out, ignore_errors=True)
    return dt, dc, s.frames[session], s.content_sha256


def _warm(executor, n: int) -> float:
    """Start the executor's processes (a no-op task per worker); returns seconds."""
    t = time.perf_counter()
    list(executor.map_unordered(abs, range(4 * n)))
    return time.perf_counter() - t


def _dispatch_ms(executor, n: int) -> float:
    """Wall milliseconds per empty task, ``n`` tasks through ``map_unordered``."""
    t = time.perf_counter()
    list(executor.map_unordered(abs, range(n)))
    return (time.perf_counter() - t) / n * 1000


def main() -> None:
    cv2.setNumThreads(1)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="campus-small")
    ap.add_argument("--session", default="SU")
    ap.add_argument("--size", type=parse_size, default=(308, 404), help="WxH (default 308x404)")
    ap.add_argument("--frames", type=int, default=192, help="frames per timed render")
    ap.add_argument("--chunk", type=int, default=16, help="frames per chunk (task)")
    ap.add_argument("--workers", default="1,2", help="worker counts (default 1,2)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dispatch", type=int, default=400, help="empty tasks for the per-task cost")
    args = ap.parse_args()

    w, h = args.size
    camera = CameraSpec(width=w, height=h, focal_px=NCLT_CAM5_FOCAL_HALF * h / 808)
    scratch = Path(tempfile.mkdtemp(prefix="bench_scale-"))
    try:
        world = worlds.generate_world(worlds.WorldConfig.preset(args.preset), seed=0)
        world_json = scratch / "world.json"
        world_json.write_text(world.to_json())
        step = _step_for(world, args.session, args.frames)
        print(
            f"{args.preset} {args.session}, {w}x{h}, step {step:.2f} m, chunks of {args.chunk} frames, "
            f"{os.cpu_count()} CPU cores, load average {os.getloadavg()[0]:.1f} at start"
        )
        print(
            f"{'workers':>7} {'local f/s':>16} {'dask f/s':>16} {'overhead':>9} {'start local':>12} "
            f"{'start dask':>11} {'cpu ms/frame local':>18} {'dask':>6} {'cpu overhead':>12} {'task local':>11} "
            f"{'task dask':>10} {'dask/chunk':>11} {'load':>5}"
        )
        print(f"{'':>7} {'best (median)':>16} {'best (median)':>16} {'(wall)':>9}")
        for n in [int(x) for x in args.workers.split(",") if x.strip()]:
            local = LocalProcessExecutor(n)
            start_local = _warm(local, n)  # the pool starts its processes on first use
            t0 = time.perf_counter()
            dask = DaskExecutor.local_cluster(n)
            start_dask = (time.perf_counter() - t0) + _warm(dask, n)
            try:
                times: dict[str, list[float]] = {"local": [], "dask": []}
                cpu: dict[str, list[float]] = {"local": [], "dask": []}
                hashes, frames = set(), 0
                for r in range(args.repeats):
                    order = [("local", local), ("dask", dask)] if r % 2 == 0 else [("dask", dask), ("local", local)]
                    for name, ex in order:
                        dt, dc, frames, digest = _time_render(
                            world_json, args.session, camera, step, args.chunk, ex, scratch
                        )
                        times[name].append(dt)
                        cpu[name].append(dc)
                        hashes.add(digest)
                task_local, task_dask = _dispatch_ms(local, args.dispatch), _dispatch_ms(dask, args.dispatch)
            finally:
                local.close()
                dask.close()
            same = "same bytes" if len(hashes) == 1 else f"CONTENT DIFFERS ({len(hashes)} hashes)"
            best = {k: min(v) for k, v in times.items()}
            med = {k: statistics.median(v) for k, v in times.items()}
            over = (best["dask"] / best["local"] - 1) * 100
            chunk_s = best["local"] * n / -(-frames // args.chunk)  # worker-seconds per chunk
            share = (task_dask - task_local) / 1000 * n / chunk_s * 100
            fps = {k: f"{frames / best[k]:.2f} ({frames / med[k]:.2f})" for k in best}
            cpf = {k: statistics.median(v) / frames * 1000 for k, v in cpu.items()}
            cpu_over = (cpf["dask"] / cpf["local"] - 1) * 100
            print(
                f"{n:>7} {fps['local']:>16} {fps['dask']:>16} {over:>+8.1f}% {start_local:>11.2f}s "
                f"{start_dask:>10.2f}s {cpf['local']:>18.1f} {cpf['dask']:>6.1f} {cpu_over:>+11.1f}% "
                f"{task_local:>9.2f}ms {task_dask:>8.2f}ms {share:>10.2f}% "
                f"{os.getloadavg()[0]:>5.1f}  {same}, {frames} frames, {chunk_s:.2f} s/chunk"
            )
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
