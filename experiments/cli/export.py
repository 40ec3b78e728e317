"""``s3g export``: a dataset in the VPR benchmark layout, or as one plain CSV.

Example::

    s3g export vpr --data DATA --database WI --queries SP --out VPR/
    s3g export csv --data DATA --database WI --queries SP --out frames.csv
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_parser", "run"]


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--data", type=Path, required=True, metavar="DIR", help="dataset root (NCLT layout)")
    p.add_argument("--database", required=True, metavar="SESSION", help="session of the database / map, e.g. WI")
    p.add_argument("--queries", required=True, metavar="SESSION", help="session of the queries, e.g. SP")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "export",
        help="export a dataset for other tools: the VPR benchmark layout or a plain CSV",
        description="Export two sessions of a dataset: 'vpr' writes images/test/database and "
        "images/test/queries with @easting@northing@...@.jpg names (the layout of gmberton's "
        "VPR-datasets-downloader, read by VPR-methods-evaluation); 'csv' writes one row per frame.",
    )
    sub = p.add_subparsers(dest="format", metavar="FORMAT")
    sub.required = True
    vpr = sub.add_parser(
        "vpr",
        help="VPR benchmark layout (JPEG images named by UTM position)",
        description="Positions are the local poses translated into the UTM grid: easting = origin easting + y "
        "(east), northing = origin northing + x (north). The default origin is NCLT's local frame origin, "
        "UTM zone 17T.",
    )
    _common(vpr)
    vpr.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (images/test/... inside)")
    vpr.add_argument(
        "--origin",
        default=None,
        metavar="LAT,LON",
        help="WGS84 latitude,longitude of the local origin (default: NCLT's, 42.293906,-83.708560 in zone 17T)",
    )
    vpr.add_argument(
        "--rig",
        default=None,
        metavar="NAME",
        help="camera rig whose frames to export (s3g rigs lists them; default: NCLT's Ladybug3, lb3)",
    )
    vpr.add_argument(
        "--camera",
        default=None,
        metavar="CamK",
        help="camera of the rig (default: the rig's forward camera, Cam5 for NCLT's Ladybug3)",
    )
    vpr.add_argument("--quality", type=int, default=95, metavar="Q", help="JPEG quality 1..100 (default %(default)s)")
    vpr.set_defaults(func=run)
    table = sub.add_parser(
        "csv",
        help="one CSV row per frame: path, x, y, yaw, place_class, split, session, utime",
        description="Place classes come from the place grid over the database session's poses.",
    )
    _common(table)
    table.add_argument("--out", type=Path, required=True, metavar="FILE.csv", help="CSV file to write")
    table.add_argument("--grid", default="10x10", metavar="NXxNY", help="place grid cells (default %(default)s)")
    table.set_defaults(func=run)


def _rig_camera(rig: str | None, camera: str | None) -> tuple[str | None, str]:
    """(rig name, camera name) of ``--rig``/``--camera``; the forward camera (yaw offset 0) by default."""
    if rig is None:
        return None, camera or "Cam5"
    from render.rigs import get_rig

    r = get_rig(rig)  # ValueError naming the rig and the known ones
    if camera is None:
        camera = next(c.name for c in r.cameras if c.yaw_offset == 0.0) if r.cameras else "Cam0"
    elif camera not in r.camera_names:
        raise ValueError(f"--camera: rig {rig!r} has cameras {list(r.camera_names)}, not {camera!r}")
    return r.name, camera


def _origin(text: str | None):
    from experiments.report.vpr_export import NCLT_ORIGIN, UtmOrigin

    if text is None:
        return NCLT_ORIGIN
    try:
        lat, lon = (float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"--origin: expected LAT,LON in degrees, got {text!r}") from None
    return UtmOrigin.from_latlon(lat, lon)


def _grid(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() and int(p) >= 1 for p in parts):
        raise ValueError(f"--grid: expected NXxNY like 10x10, got {text!r}")
    return int(parts[0]), int(parts[1])


def run(args: argparse.Namespace) -> int:
    from experiments.report.vpr_export import export_csv, export_vpr

    if args.format == "csv":
        nx, ny = _grid(args.grid)
        n = export_csv(args.data, args.database, args.queries, args.out, nx=nx, ny=ny)
        print(f"{args.out}: {n} frames", file=sys.stdout)
        return 0
    rig, camera = _rig_camera(args.rig, args.camera)
    if not 1 <= args.quality <= 100:
        raise ValueError(f"--quality: expected 1..100, got {args.quality}")
    origin = _origin(args.origin)
    counts = export_vpr(
        args.data, args.database, args.queries, args.out, origin=origin, quality=args.quality, rig=rig, camera=camera
    )
    print(
        f"{args.out}: {counts['database']} database and {counts['queries']} query images "
        f"(UTM zone {origin.zone}{origin.letter})",
        file=sys.stdout,
    )
    return 0
