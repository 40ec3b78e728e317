"""``s3g map``: export a session's scene graphs and poses as a shareable map, read one back.

Example::

    s3g map export --data DATA --session WI --out wi.s3gm [--every 2] [--no-edges] [--float32]
    s3g map info wi.s3gm
    s3g map import wi.s3gm --out wi.csv
"""

from __future__ import annotations

import argparse
import io
import json
import sys
from pathlib import Path

import numpy as np

from common.files import atomic_write_text

__all__ = ["add_parser", "run_export", "run_info", "run_import"]


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("map", help="export a session as a compact shareable map (.s3gm), or read one")
    sub = p.add_subparsers(dest="map_command", required=True)
    e = sub.add_parser("export", help="write a session's S2G descriptors and poses to a .s3gm file")
    e.add_argument("--data", required=True, type=Path, help="dataset root (NCLT layout)")
    e.add_argument("--session", required=True, help="session name")
    e.add_argument("--out", required=True, type=Path, help="map file to write")
    e.add_argument("--rig", default=None, help="camera rig (only the default camera is supported)")
    e.add_argument("--every", type=int, default=1, help="keep every k-th frame")
    e.add_argument("--no-edges", dest="edges", action="store_false", help="drop topology and edge codes")
    e.add_argument("--float32", action="store_true", help="store x, y, yaw as float32 (default float64)")
    e.add_argument("--labels-root", default=None, help="label folder mirroring images/ (default: DATA/labels)")
    e.add_argument("--cache-dir", default=None, help="graph cache folder (default: DATA/cache/graphs)")
    e.set_defaults(func=run_export)
    i = sub.add_parser("info", help="print a map's frame count, size and route length as JSON")
    i.add_argument("map", type=Path, metavar="MAP", help=".s3gm file")
    i.set_defaults(func=run_info)
    m = sub.add_parser("import", help="decode a map; write its frames (utime, x, y, yaw, node codes) as CSV")
    m.add_argument("map", type=Path, metavar="MAP", help=".s3gm file")
    m.add_argument("--out", required=True, type=Path, help="CSV file to write")
    m.set_defaults(func=run_import)


def _summary(path: Path, data) -> dict:
    xy = data.poses[:, :2]
    km = float(np.hypot(*np.diff(xy, axis=0).T).sum()) / 1000.0 if len(xy) > 1 else 0.0
    size = path.stat().st_size
    return {
        "map": str(path),
        "frames": len(data),
        "bytes": size,
        "route_km": round(km, 4),
        "bytes_per_km": round(size / km, 1) if km > 0 else None,
        "nodes": int(sum(g.num_nodes for g in data.graphs)),
        "edges": data.edges,
        "pose_precision": data.pose_precision,
    }


def run_export(args: argparse.Namespace) -> int:
    from s3g.graph_dataset import build_graph_dataset
    from s3g.maps import load_map, save_map

    if args.rig not in (None, "nclt-cam5"):
        raise ValueError(f"--rig {args.rig!r}: only the default camera (nclt-cam5) is supported")
    if args.every < 1:
        raise ValueError(f"--every: must be >= 1, got {args.every}")
    ds = build_graph_dataset(
        args.data, args.session, labels_root=args.labels_root, cache_dir=args.cache_dir, progress=False
    )
    save_map(args.out, ds, every=args.every, pose_precision="float32" if args.float32 else "float64", edges=args.edges)
    sys.stdout.write(json.dumps(_summary(args.out, load_map(args.out))) + "\n")
    return 0


def run_info(args: argparse.Namespace) -> int:
    from s3g.maps import load_map

    sys.stdout.write(json.dumps(_summary(args.map, load_map(args.map))) + "\n")
    return 0


def run_import(args: argparse.Namespace) -> int:
    from s3g.maps import load_map

    data = load_map(args.map)
    buf = io.StringIO()
    buf.write("utime,x,y,yaw,codes\n")
    for g, t, p in zip(data.graphs, data.utimes, data.poses, strict=True):
        buf.write(f"{int(t)},{p[0]!r},{p[1]!r},{p[5]!r},{' '.join(map(str, g.code.tolist()))}\n")
    atomic_write_text(args.out, buf.getvalue())
    sys.stdout.write(json.dumps(_summary(args.map, data)) + "\n")
    return 0
