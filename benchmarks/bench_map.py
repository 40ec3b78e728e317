"""Bandwidth-accuracy curve of shared maps (``.s3gm``): single-view top-1 against map bytes.

A map session's scene graphs (BRS features, merged S2Gs) are exported with
:func:`s3g.maps.encode_map`, keeping every 1st, 2nd, 4th and 8th frame, with
edges kept and dropped, and decoded again; kNN (k=5) and NBNN (BRS) are fitted
on the decoded map and score the query session's frames. Place classes come
from one :class:`~s3g.places.PlaceGrid` (10x10) over the *full* map session's
poses, so every row shares the same classes; top-1 is the fraction of query
frames whose highest score is their true class. ``bytes/km`` divides the map's
bytes by the map session's route length (the same route at every spacing).

Data: ``--data D --map WI --query SP`` (any rendered dataset), else a campus-small
world of seed 0 rendered at 80x104 with a frame every 2 m into ``--work``
(reused when present).

Usage: ``.venv/bin/python benchmarks/bench_map.py [--data D --map WI --query SP] [--every 1 2 4 8]``
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np

from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.maps import decode_map, encode_map
from s3g.places import PlaceGrid

__all__ = ["curve", "route_km", "format_table", "main"]


def route_km(poses: np.ndarray) -> float:
    """Length in km of the polyline through the poses' x, y."""
    xy = np.asarray(poses, dtype=np.float64)[:, :2]
    return float(np.hypot(*np.diff(xy, axis=0).T).sum()) / 1000.0 if len(xy) > 1 else 0.0


def _top1(clf, queries, truth: np.ndarray) -> float:
    return float(np.mean(np.argmax(clf.predict_scores(queries), axis=1) == truth))


def curve(map_items, query_items, grid: PlaceGrid, every=(1, 2, 4, 8), k: int = 5) -> list[dict]:
    """One row per (spacing, edges): frames, map bytes, bytes/km and kNN / NBNN top-1.

    Args:
        map_items: the map session's frames (``graph``, ``utime``, ``pose``), in route order.
        query_items: the query session's frames.
        grid: place grid; query truth is ``grid.classify`` of the query poses.
        every: map frame spacings (keep every k-th frame).
        k: kNN neighbours.
    """
    map_items, query_items = list(map_items), list(query_items)
    km = route_km(np.array([it.pose for it in map_items]))
    truth = grid.classify(np.array([it.pose[:2] for it in query_items]))
    rows = []
    for step in every:
        sub = map_items[::step]
        for edges in (True, False):
            blob = encode_map(
                [it.graph for it in sub],
                [it.utime for it in sub],
                np.array([it.pose for it in sub]).reshape(-1, 6),
                edges=edges,
            )
            m = decode_map(blob)
            labels = grid.classify(m.poses[:, :2])
            obs = list(m)
            rows.append(
                {
                    "every": step,
                    "edges": edges,
                    "frames": len(m),
                    "bytes": len(blob),
                    "bytes_per_km": len(blob) / km if km > 0 else float("nan"),
                    "knn_top1": _top1(KNNClassifier.fit(obs, labels, grid.num_classes, k=k), query_items, truth),
                    "nbnn_top1": _top1(NBNNClassifier.fit(obs, labels, grid.num_classes), query_items, truth),
                }
            )
    return rows


def format_table(rows: list[dict]) -> str:
    """Markdown table of :func:`curve` rows."""
    out = ["| every | edges | frames | bytes | bytes/km | kNN top-1 | NBNN top-1 |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(
            f"| {r['every']} | {'kept' if r['edges'] else 'dropped'} | {r['frames']} | {r['bytes']} | "
            f"{r['bytes_per_km']:.0f} | {r['knn_top1']:.3f} | {r['nbnn_top1']:.3f} |"
        )
    return "\n".join(out)


def _render(work: Path, sessions: str) -> Path:
    cli = [sys.executable, "-m", "experiments.cli"]
    if not (work / "w" / "world.json").exists():
        subprocess.run(
            [*cli, "world", "--preset", "campus-small", "--seed", "0", "--out", str(work / "w"), "--no-glb"], check=True
        )
    if not (work / "D").exists():
        args = ["--sessions", sessions, "--out", str(work / "D"), "--size", "80x104", "--step", "2"]
        subprocess.run([*cli, "render", "--world", str(work / "w" / "world.json"), *args, "--no-progress"], check=True)
    return work / "D"


def main(argv: list[str] | None = None) -> int:
    from s3g.graph_dataset import build_graph_dataset

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", type=Path, default=None, help="rendered dataset root (default: render one into --work)")
    ap.add_argument("--map", default="WI", help="map session (default WI)")
    ap.add_argument("--query", default="SP", help="query session (default SP)")
    ap.add_argument("--work", type=Path, default=Path("/tmp/bench_map"), help="render folder when --data is not given")
    ap.add_argument("--every", type=int, nargs="+", default=[1, 2, 4, 8], help="map frame spacings")
    ap.add_argument("--k", type=int, default=5, help="kNN neighbours (default 5)")
    args = ap.parse_args(argv)
    if any(e < 1 for e in args.every):
        ap.error(f"--every: spacings must be >= 1, got {args.every}")
    data = args.data if args.data is not None else _render(args.work, f"{args.map},{args.query}")
    ds_map = build_graph_dataset(data, args.map, progress=False)
    ds_query = build_graph_dataset(data, args.query, progress=False)
    grid = PlaceGrid.from_poses(ds_map.poses[:, :2])
    rows = curve(ds_map.items, ds_query.items, grid, every=args.every, k=args.k)
    print(
        f"map {args.map} ({len(ds_map.items)} frames, {route_km(ds_map.poses):.3f} km), "
        f"query {args.query} ({len(ds_query.items)} frames), grid {grid.nx}x{grid.ny}, merge, BRS"
    )
    print(format_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
