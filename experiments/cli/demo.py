"""``s3g demo``: the one-command job. World -> render -> graphs -> GCN -> planners -> report.

``s3g demo --out results/demo`` runs the ``campus-small`` preset (what ``make demo``
runs); ``--preset campus`` is the full NCLT-like run; ``--quick`` is the CI smoke
run on the ``tiny`` world. Every stage is cached under ``--cache`` (default
``OUT/cache``) by a hash of its inputs, so a second run reuses everything;
``--fresh`` ignores the cache. Progress (stage, rate, ETA) goes to stderr.

Outputs in ``--out``: ``results.json``, ``timings.json``, ``table_a.md``,
``table_b.md``, ``report.md`` and ``plots/*.png`` (see ``docs/experiments.md``); with
``--robots A,B,...`` (config ``robots``) also ``table_robots.md``, the cross-robot table
(:mod:`experiments.run.cross_robot`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from experiments.run.config import resolve_config
from experiments.run.experiment import Experiment
from experiments.run.pipeline import Pipeline
from experiments.run.source import DataSource, render_world

__all__ = ["add_parser", "run"]


def add_parser(sub) -> None:
    """Register ``s3g demo``."""
    p = sub.add_parser(
        "demo",
        help="synthetic campus -> render -> train -> evaluate -> report",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--out", type=Path, default=Path("results/demo"), help="output folder (default: %(default)s)")
    p.add_argument("--preset", default=None, help="quick | campus-small (default) | campus")
    p.add_argument("--quick", action="store_true", help="CI smoke run: the 'quick' preset (tiny world)")
    p.add_argument("--config", type=Path, default=None, help="TOML/JSON config over the preset")
    p.add_argument("--seed", type=int, default=None, help="root seed (overrides the config)")
    p.add_argument("--episodes", type=int, default=None, help="episodes per pair (overrides the config)")
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes for rendering and the big stages (default: CPU cores)",
    )
    p.add_argument(
        "--robots",
        default=None,
        help="rigs of the cross-robot table, e.g. nclt-cam5,car-forward,ground-robot (see s3g rigs); "
        "adds table_robots.md and results['cross_robot']",
    )
    p.add_argument("--cache", type=Path, default=None, help="stage cache (default: OUT/cache)")
    p.add_argument("--fresh", action="store_true", help="ignore cached stages")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument(
        "--compare-labels",
        default="learned",
        help="label sources whose Table A goes beside the main run's (label_sources.md); 'none' for none "
        "(default: %(default)s)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the demo end to end."""
    import torch

    from experiments.report.map_plot import plot_world_map
    from experiments.report.results import write_outputs
    from worlds import session_track

    preset = "quick" if args.quick else (args.preset or "campus-small")
    cfg = resolve_config(
        preset, args.config, seed=args.seed, episodes_per_pair=args.episodes, workers=args.workers, robots=args.robots
    )
    torch.manual_seed(cfg.seed)  # seeded once here; every model also draws from its own derived seed
    # Graph batches are tiny: intra-op threads cost far more than they gain (compare
    # benchmarks/bench_vpr.py --threads 1 and --threads 2); the render workers use the cores instead.
    torch.set_num_threads(1)
    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise OSError(f"--out {out}: exists and is not a folder")
    others = [s for s in args.compare_labels.split(",") if s and s != "none" and s != cfg.labels]
    for name in others:
        cfg.replace(labels=name)  # a bad source fails here, before any stage runs
    # A compared label source: labels, segmenter, graphs, GCN, scores, NNQL, episodes; robots: 6 more.
    total = 9 + 7 * len(others) + 6 * bool(cfg.robots)
    pipe = Pipeline(args.cache or out / "cache", fresh=args.fresh, progress=not args.quiet, total_stages=total)
    world, root, wkey = render_world(cfg, pipe)
    src = DataSource(
        "synthetic",
        root,
        None,
        {r: r for r in cfg.sessions},
        {
            "world_preset": cfg.world_preset,
            "world_seed": cfg.seed,
            "world_sha256_16": wkey,
            "render_size": list(cfg.render_size),
        },
    )
    exp = Experiment(src, cfg, pipe).run()
    extra = {}
    if cfg.robots:
        from experiments.report.robots import robots_results
        from experiments.run.cross_robot import run_cross_robot

        extra["cross_robot"] = robots_results(run_cross_robot(exp, pipe.entry("world", wkey) / "world.json"))
    (out / "plots").mkdir(parents=True, exist_ok=True)
    tracks = {name: session_track(world, name, step=cfg.render_step_m) for name in cfg.sessions}
    map_png = plot_world_map(world, out / "plots" / "map.png", tracks)
    res = write_outputs(exp, out, pipe, extra_plots={"Map with each session's route": map_png}, extra_results=extra)
    if others:
        from experiments.report.label_sources import main_source, write_label_sources
        from experiments.run.label_sources import run_label_source

        sources = {cfg.labels: main_source(res), **{n: run_label_source(cfg, pipe, src, n) for n in others}}
        write_label_sources(res, sources, out, pipe)
    if not args.quiet:
        print(f"s3g demo: wrote {out / 'report.md'} ({pipe.elapsed():.0f} s)")
    return 0
