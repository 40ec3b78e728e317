"""Bandwidth-accuracy curve of shared maps (``.s3gm``): single-view top-1 against map bytes.

A map session's scene graphs (BRS features, merged S2Gs) are exported with
:func:`s3g.maps.encode_map`, keeping every 1st, 2nd, 4th and 8th frame, with
edges kept and dropped, and decoded again; kNN (k=5) and NBNN (BRS) are fitted
on the decoded map and score the query session's frames, and a GCN (BRS nodes) is
trained on the decoded map, as a robot that receives the map would (``--gcn-epochs 0``
leaves it out). The GCN is nodes-only: a decoded map holds node and edge codes but no
areas or centroids, which :func:`s3g.gcn.collate` needs for the reverse edge direction,
so its column is the same with edges kept or dropped (one model per spacing). Place classes come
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
from s3g.training import TrainConfig

__all__ = ["curve", "route_km", "format_table", "main"]


def route_km(poses: np.ndarray) -> float:
    """Length in km of the polyline through the poses' x, y."""
    xy = np.asarray(poses, dtype=np.float64)[:, :2]
    return float(np.hypot(*np.diff(xy, axis=0).T).sum()) / 1000.0 if len(xy) > 1 else 0.0


def _top1(clf, queries, truth: np.ndarray) -> float:
    return float(np.mean(np.argmax(clf.predict_scores(queries), axis=1) == truth))


def _gcn_top1(obs, labels, grid: PlaceGrid, train: TrainConfig, seed: int, queries, truth) -> float:
    """Top-1 of a nodes-only GCN (BRS, merged S2Gs) trained on the map's frames."""
    import torch

    from s3g.gcn import GCNConfig
    from s3g.training import train_gcn

    torch.set_num_threads(1)
    mc = GCNConfig(features="brs", edges=False, num_classes=grid.num_classes)
    return _top1(train_gcn(obs, labels, mc, train, seed=seed, progress=False).classifier, queries, truth)


def curve(
    map_items,
    query_items,
    grid: PlaceGrid,
    every=(1, 2, 4, 8),
    k: int = 5,
    gcn: TrainConfig | None = None,
    seed: int = 0,
) -> list[dict]:
    """One row per (spacing, edges): frames, map bytes, bytes/km and kNN / NBNN (and GCN) top-1.

    Args:
        map_items: the map session's frames (``graph``, ``utime``, ``pose``), in route order.
        query_items: the query session's frames.
        grid: place grid; query truth is ``grid.classify`` of the query poses.
        every: map frame spacings (keep every k-th frame).
        k: kNN neighbours.
        gcn: train a nodes-only GCN on each decoded map with this schedule (``gcn_top1``); None: no GCN.
        seed: the GCN's training seed.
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
            if gcn is not None:  # nodes-only: the same model whether the map keeps its edge codes or not
                top1 = (
                    rows[-2]["gcn_top1"] if not edges else _gcn_top1(obs, labels, grid, gcn, seed, query_items, truth)
                )
                rows[-1]["gcn_top1"] = top1
    return rows


def format_table(rows: list[dict]) -> str:
    """Markdown table of :func:`curve` rows."""
    g = bool(rows) and "gcn_top1" in rows[0]
    out = [
        "| every | edges | frames | bytes | bytes/km | kNN top-1 | NBNN top-1 |"
        + (" GCN (nodes) top-1 |" if g else ""),
        "|---|---|---|---|---|---|---|" + ("---|" if g else ""),
    ]
    for r in rows:
        out.append(
            f"| {r['every']} | {'kept' if r['edges'] else 'dropped'} | {r['frames']} | {r['bytes']} | "
            f"{r['bytes_per_km']:.0f} | {r['knn_top1']:.3f} | {r['nbnn_top1']:.3f} |"
            + (f" {r['gcn_top1']:.3f} |" if g else "")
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
    ap.add_argument("--gcn-epochs", type=int, default=100, help="GCN epochs per map (default 100; 0: no GCN)")
    ap.add_argument("--seed", type=int, default=0, help="GCN training seed (default 0)")
    args = ap.parse_args(argv)
    if any(e < 1 for e in args.every):
        ap.error(f"--every: spacings must be >= 1, got {args.every}")
    if args.gcn_epochs < 0:
        ap.error(f"--gcn-epochs: must be >= 0, got {args.gcn_epochs}")
    gcn = TrainConfig(epochs=args.gcn_epochs) if args.gcn_epochs else None
    data = args.data if args.data is not None else _render(args.work, f"{args.map},{args.query}")
    ds_map = build_graph_dataset(data, args.map, progress=False)
    ds_query = build_graph_dataset(data, args.query, progress=False)
    grid = PlaceGrid.from_poses(ds_map.poses[:, :2])
    rows = curve(ds_map.items, ds_query.items, grid, every=args.every, k=args.k, gcn=gcn, seed=args.seed)
    print(
        f"map {args.map} ({len(ds_map.items)} frames, {route_km(ds_map.poses):.3f} km), "
        f"query {args.query} ({len(ds_query.items)} frames), grid {grid.nx}x{grid.ny}, merge, BRS"
    )
    print(format_table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
