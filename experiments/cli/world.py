"""``s3g world``: generate a campus world and write world.json, world.glb and map.png."""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

__all__ = ["add_parser", "run", "world_summary"]


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "world",
        help="generate a procedural campus world (world.json, world.glb, map.png)",
        description="Generate a campus world from a preset or config file and a seed; write world.json "
        "(the whole world as data), world.glb (one session's 3-D scene) and map.png (top-down map with "
        "every session's route), and print a summary.",
    )
    p.add_argument("--preset", default="campus-small", help="tiny, campus-small (default) or campus")
    p.add_argument("--config", type=Path, metavar="FILE", help="TOML or JSON WorldConfig (overrides --preset)")
    p.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--glb-session", default="SU", metavar="NAME", help="session exported to world.glb (default SU)")
    p.add_argument("--glb-all", action="store_true", help="also write world_<NAME>.glb for every session")
    p.add_argument("--no-glb", action="store_true", help="skip world.glb")
    p.set_defaults(func=run)


def world_summary(world, tracks: dict) -> str:
    """One paragraph: object counts per class and route length per session."""
    import numpy as np

    from worlds.classes import CLASS_NAMES
    from worlds.streets import road_length

    lay = world.layout
    counts: Counter[str] = Counter()
    for group in ("buildings", "trees", "poles", "signs", "walls", "fences", "benches", "terrain_patches"):
        for rec in getattr(lay, group):
            name = CLASS_NAMES[rec.train_id]
            counts["static (bench, void 255)" if name == "static" else name] += 1
    road_m = sum(road_length(r) for r in lay.roads)
    lengths = ", ".join(f"{n} {np.hypot(*np.diff(t.xy, axis=0).T).sum():.0f} m" for n, t in tracks.items())
    cls = ", ".join(f"{v} {k}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
    return (
        f"World {world.config.name!r} (seed {world.seed}), {world.config.size_x:.0f} m x {world.config.size_y:.0f} m: "
        f"{len(lay.roads)} streets ({road_m:.0f} m, {sum(n.kind == 'dead_end' for n in lay.nodes)} dead ends) and "
        f"{len(lay.sidewalks)} footpaths; objects per class: {cls} "
        f"({sum(t.kind == 'deciduous' for t in lay.trees)} deciduous / {sum(t.kind == 'evergreen' for t in lay.trees)} "
        f"evergreen trees). Nominal route {world.route.length:.0f} m; driven per session: {lengths}."
    )


def run(args: argparse.Namespace) -> int:
    from experiments.report.map_plot import plot_world_map
    from worlds import WorldConfig, generate_world, load_config, session_track
    from worlds.codec import save_world
    from worlds.gltf import export_glb

    config = load_config(args.config) if args.config is not None else WorldConfig.preset(args.preset)
    world = generate_world(config, args.seed)
    if not args.no_glb:
        world.session(args.glb_session)  # fail on an unknown session before writing anything
    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise OSError(f"--out {out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    save_world(world, out / "world.json")
    if not args.no_glb:
        export_glb(world, args.glb_session, out / "world.glb")
        if args.glb_all:
            for name in world.session_names:
                export_glb(world, name, out / f"world_{name}.glb")
    tracks = {name: session_track(world, name) for name in world.session_names}
    plot_world_map(world, out / "map.png", tracks)
    print(world_summary(world, tracks))
    written = ["world.json"] + ([] if args.no_glb else [f"world.glb ({args.glb_session})"])
    written += [f"world_<{'|'.join(world.session_names)}>.glb"] if args.glb_all and not args.no_glb else []
    written += ["map.png"]
    print(f"Wrote {', '.join(written)} to {out}")
    return 0
