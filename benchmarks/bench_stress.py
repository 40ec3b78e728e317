"""Time a stress sweep (target: 3 suites x 5 levels on ``campus-small`` in <= 20 min on 2 cores).

Run:
    .venv/bin/python benchmarks/bench_stress.py [--preset campus-small] [--levels 0,0.25,0.5,0.75,1]
        [--suites occlusion,drift,segnoise] [--pairs SU:AU] [--cache DIR] [--seed-from DEMO_CACHE]
        [--frames N]

``--seed-from`` hard-links the clean render, world, GCN and planner stages of an ``s3g demo``
cache into ``--cache`` (they are what a demo run leaves; a sweep after ``s3g demo``
starts from there). ``--frames`` caps each stressed query at N frames, for a reduced
run; the printout then extrapolates the render time linearly to the whole route and
the evaluation time per level to 5 levels, and says so. Timings are noisy on shared
machines: the load average is printed next to them.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import torch


def _seed_cache(src: Path, dst: Path) -> None:
    for stage in ("world", "render", "models", "planners"):
        if (src / stage).is_dir() and not (dst / stage).exists():
            dst.mkdir(parents=True, exist_ok=True)
            subprocess.run(["cp", "-al", str(src / stage), str(dst / stage)], check=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="campus-small")
    ap.add_argument("--levels", default="0,0.25,0.5,0.75,1")
    ap.add_argument("--suites", default="occlusion,drift,segnoise")
    ap.add_argument("--pairs", default="SU:AU")
    ap.add_argument("--cache", type=Path, default=None, help="stage cache (default: a fresh temporary folder)")
    ap.add_argument("--seed-from", type=Path, default=None, help="an s3g demo cache to hard-link clean stages from")
    ap.add_argument("--frames", type=int, default=0, help="cap on frames per stressed query (reduced run)")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    torch.set_num_threads(1)

    from experiments.cli.stress import parse_pairs
    from experiments.run.config import ExperimentConfig
    from experiments.stress.levels import StressConfig, parse_levels
    from experiments.stress.sweep import run_stress

    cache = args.cache or Path(tempfile.mkdtemp(prefix="bench-stress-"))
    if args.seed_from is not None:
        _seed_cache(args.seed_from, cache)
    base = ExperimentConfig.preset(args.preset)
    out = cache.parent / (cache.name + "-out")
    t_all = time.perf_counter()
    report = []
    for suite in args.suites.split(","):
        cfg = StressConfig(
            suite=suite,
            levels=parse_levels(suite, args.levels),
            pairs=parse_pairs(args.pairs),
            workers=args.workers,
            max_frames=args.frames,
        )
        t = time.perf_counter()
        res = run_stress(cfg, base, out, cache=cache, progress=False)
        wall = time.perf_counter() - t
        tm = res["timings"]
        report.append((suite, wall, tm, len(cfg.levels)))
        print(
            f"{suite:9s}: {wall:7.1f} s  (clean {tm['clean_s']:.1f} s, stressed queries {tm['queries_s']:.1f} s, "
            f"evaluation {sum(tm['eval_s']):.1f} s over {len(tm['eval_s'])} levels: "
            f"{', '.join(f'{x:.0f}' for x in tm['eval_s'])} s)  load {os.getloadavg()[0]:.1f}",
            flush=True,
        )
    total = time.perf_counter() - t_all
    print(
        f"total    : {total:7.1f} s for {len(report)} suites x {report[0][3]} levels on {args.preset} "
        f"({args.workers} render workers)"
    )
    if args.frames or report[0][3] != 5:
        frames = _route_frames(base)
        scale = frames / args.frames if args.frames else 1.0
        est = 0.0
        for suite, _, tm, n in report:
            sc = scale if suite != "segnoise" else 1.0  # segnoise labels are never capped
            per_level = (
                sum(tm["eval_s"][1:]) / max(1, len(tm["eval_s"]) - 1) if len(tm["eval_s"]) > 1 else sum(tm["eval_s"])
            )
            est += tm["queries_s"] * sc * (5 / n) + (tm["eval_s"][0] if tm["eval_s"] else 0.0) + per_level * 4
        print(
            f"EXTRAPOLATED full sweep (5 levels, {frames} frames per query; render time scaled x{scale:.1f}, "
            f"evaluation per level from the measured ones): {est:.0f} s, plus the clean stages above"
        )
    print(f"outputs in {out}; cache {cache}")
    if args.cache is None:
        shutil.rmtree(cache, ignore_errors=True)


def _route_frames(base) -> int:
    import worlds
    from worlds.track import nominal_poses

    world = worlds.generate_world(worlds.WorldConfig.preset(base.world_preset), base.seed)
    return len(nominal_poses(world, base.render_step_m)[0])


if __name__ == "__main__":
    sys.exit(main())
