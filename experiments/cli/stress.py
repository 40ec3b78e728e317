"""``s3g stress occlusion|drift|segnoise|landmarks|appearance``: sweep one cause of failure, plot top-1 against it.

Levels are numbers in [0, 1] (0 = clean, 1 = the heaviest setting) or names:
occlusion none, light, moderate, heavy, extreme; drift none, small, medium, large,
extreme; segnoise none, mild, moderate, strong, severe; landmarks none, few, half,
most, strong; appearance none, slight, moderate, large, strong. Level 0 of every
suite is one and the same clean run (the clean test sessions on their own route);
occlusion and drift add their own origin as an extra row, and stress.md says how it differs.

Every level evaluates four policies on the same episodes: the random step (VPR),
a fixed 10 m step, the paper's NNQL planner (VPR+VP) and fitted Q on belief features
(VPR+VP belief, --fq-episodes training episodes); the report adds their VP gain.

- occlusion: up to --occ-density occluders per 100 m (cars, pedestrians, bicycles),
  clearance to the camera shrinking from 3 m to 0.3 m; logs the per-frame occlusion
  ratio to DATA/stress/occlusion_<session>.csv (--lead-vehicle: plus a car ahead).
- drift: the query drives the map's path shifted by up to 3 m sideways, 20 deg of
  heading, -0.5 m of camera height and -5 deg of pitch (--factor picks one);
  logs the per-frame drift to DATA/stress/drift_<session>.csv.
- segnoise: the segmentation-error model on the cached ground-truth labels of the
  queries; --segmenter FILE.pt (TorchScript) or module:function adds a row with
  your segmenter run on the rendered RGB and its per-season agreement.
- landmarks: every session re-rendered in a world where a share `level` of the route
  lies in gaps of --gap-length m with no building within --clearance m (open fields,
  tree-lined roads); level 0 is the clean sessions (--lead-vehicle: every query
  also follows a car 4 m ahead, and its occlusion ratio is logged).
- appearance: the query re-rendered with its appearance shifted by `level` (geometry,
  route and ground-truth labels fixed); every session labelled by the learned segmenter
  trained on the clean training session (the config's `labels` when it is `user:...`);
  plots the segmenter's mIoU beside top-1.

Writes OUT/stress_<suite>.csv, OUT/stress_<suite>.png, OUT/stress_<suite>.json and
OUT/stress.md (one section per suite run into OUT). Everything is cached under
--cache (default OUT/cache), laid out as `s3g demo`'s cache: DATA is its render
stage, CACHE/render/<key>/data, where every stressed query is one more session
folder. With --cache DEMO_OUT/cache a sweep reuses the demo's renders, GCNs and
planners and renders only the stressed queries.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

import numpy as np

from experiments.executors import SCHEDULER_HELP
from experiments.run.config import resolve_config

__all__ = ["add_parser", "run", "parse_pairs"]


def add_parser(sub) -> None:
    """Register ``s3g stress``."""
    p = sub.add_parser(
        "stress",
        help="stress sweeps: occlusion, viewpoint drift, segmentation noise, landmark sparsity, appearance",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("suite", metavar="SUITE", help="occlusion, drift, segnoise, landmarks or appearance")
    p.add_argument("--preset", default="campus-small", help="experiment preset: quick, campus-small, campus")
    p.add_argument("--config", type=Path, default=None, help="TOML/JSON experiment config over the preset")
    p.add_argument("--levels", default="0,0.25,0.5,0.75,1", help="comma-separated levels (default: %(default)s)")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    p.add_argument("--cache", type=Path, default=None, help="stage cache, e.g. an s3g demo cache (default: OUT/cache)")
    p.add_argument(
        "--pairs", default="SU:AU", help="map:test pairs, e.g. WI:SP,SU:AU; tests are stressed (default: %(default)s)"
    )
    p.add_argument("--feature", default="brs", help="graph features of the curves: brs or s (default: brs)")
    p.add_argument("--no-merge", action="store_true", help="curves without region merging")
    p.add_argument(
        "--factor", default="all", help="drift component: all, lateral, heading, height or pitch (default: all)"
    )
    p.add_argument(
        "--occ-density",
        type=float,
        default=60.0,
        help="occluders per 100 m of route at level 1 (default 60; at most 66.7, every slot filled)",
    )
    p.add_argument(
        "--lead-vehicle",
        action="store_true",
        help="occlusion: also a car driving ahead, 20 m (level 0+) to 4 m (level 1) from the camera; "
        "landmarks: a car 4 m ahead of every query, level 0 included",
    )
    p.add_argument("--gap-length", type=float, default=60.0, help="landmarks: gap length, metres (default 60)")
    p.add_argument(
        "--clearance", type=float, default=20.0, help="landmarks: no building this close to a gap, metres (default 20)"
    )
    p.add_argument(
        "--fq-episodes", type=int, default=400, help="training episodes of the fitted-Q belief planner (default 400)"
    )
    p.add_argument("--segmenter", default=None, help="TorchScript file or module:function, RGB -> trainIds")
    p.add_argument("--confusion", type=Path, default=None, help="JSON per-season confusion matrix for segnoise")
    p.add_argument("--episodes", type=int, default=None, help="episodes per pair (overrides the config)")
    p.add_argument("--seed", type=int, default=None, help="root seed (overrides the config)")
    p.add_argument("--workers", type=int, default=0, help="render processes (default: one per core)")
    p.add_argument("--scheduler", default=None, metavar="SPEC", help=SCHEDULER_HELP)
    p.add_argument("--max-frames", type=int, default=0, help="cap on frames per stressed query (smoke runs)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def parse_pairs(text: str) -> tuple[tuple[str, str], ...]:
    """``"WI:SP,SU:AU"`` -> ``(("WI", "SP"), ("SU", "AU"))``."""
    from experiments.stress.levels import StressError

    out = []
    for tok in [t.strip() for t in text.split(",") if t.strip()]:
        m, sep, t = tok.partition(":")
        if not sep or not m or not t:
            raise StressError(f"--pairs: expected MAP:TEST, got {tok!r}")
        out.append((m, t))
    if not out:
        raise StressError(f"--pairs: no pairs in {text!r}")
    return tuple(out)


def _check_segmenter(spec: str, size: tuple[int, int]) -> None:
    """Load the segmenter and run it once on a blank frame, so that a bad one fails before any rendering."""
    from experiments.stress.segmenter import load_segmenter

    seg = load_segmenter(spec)
    seg(np.zeros((size[1], size[0], 3), np.uint8), where=f"a blank {size[0]}x{size[1]} test frame")


def run(args: argparse.Namespace) -> int:
    """Validate everything, then run the sweep."""
    import torch

    from experiments.executors import check_shared_folder, make_executor
    from experiments.stress.levels import SUITES, StressConfig, StressError, parse_levels
    from experiments.stress.sweep import run_stress

    if args.suite not in SUITES:
        raise StressError(f"unknown suite {args.suite!r} (expected one of {', '.join(SUITES)})")
    levels = parse_levels(args.suite, args.levels)
    base = resolve_config(args.preset, args.config, episodes_per_pair=args.episodes, seed=args.seed)
    if args.segmenter is not None and args.suite != "segnoise":
        raise StressError(f"--segmenter: only the segnoise suite runs a segmenter, not {args.suite}")
    if args.suite == "segnoise" and base.labels != "gt":
        raise StressError(
            f"labels = {base.labels!r}: the segnoise suite adds its noise to the ground truth (labels gt)"
        )
    if args.suite == "appearance" and base.labels.startswith("segnoise"):
        raise StressError(f"labels = {base.labels!r}: the appearance suite needs a segmenter (learned or user:...)")
    if args.confusion is not None and not args.confusion.is_file():
        raise StressError(f"--confusion {args.confusion}: file not found")
    cfg = StressConfig(
        suite=args.suite,
        levels=levels,
        pairs=parse_pairs(args.pairs),
        feature=args.feature,
        merge=not args.no_merge,
        occ_density=args.occ_density,
        lead_vehicle=args.lead_vehicle,
        drift_factor=args.factor,
        confusion=str(args.confusion) if args.confusion else None,
        segmenter=args.segmenter,
        landmark_gap_length=args.gap_length,
        landmark_clearance=args.clearance,
        fq_episodes=args.fq_episodes,
        workers=args.workers,
        max_frames=max(0, args.max_frames),
    )
    if args.feature not in ("brs", "s"):
        raise StressError(f"--feature: expected brs or s, got {args.feature!r}")
    for s in {s for p in cfg.pairs for s in p}:
        if s not in ("EX", "WI", "SP", "SU", "AU"):
            raise StressError(f"--pairs: unknown session {s!r} (expected EX, WI, SP, SU or AU)")
    if cfg.confusion:
        from experiments.stress.segnoise import load_confusion

        load_confusion(cfg.confusion)
    if cfg.segmenter:
        _check_segmenter(cfg.segmenter, base.render_size)
    if args.workers < 0:
        raise StressError(f"--workers: expected >= 0, got {args.workers}")
    torch.manual_seed(base.seed)  # seeded once, here; every stage derives its own seeds
    cache = args.cache if args.cache is not None else args.out / "cache"
    # A bad --scheduler fails here (one line, exit 2), before any rendering. Without one, the
    # sweep runs as it always has: --workers local processes (this process for one worker).
    ctx = make_executor(args.scheduler, workers=args.workers or None) if args.scheduler else contextlib.nullcontext()
    with ctx as ex:
        if ex is not None:
            check_shared_folder(ex, cache)
        res = run_stress(cfg, base, args.out, cache=cache, progress=not args.quiet, executor=ex)
    if not args.quiet:
        print(f"s3g stress {args.suite}: {len(res['rows'])} rows; wrote {args.out / 'stress.md'}", file=sys.stderr)
    return 0
