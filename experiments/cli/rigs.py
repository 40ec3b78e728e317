"""``s3g rigs``: the camera rigs ``s3g render --rig NAME`` renders, as a table.

Example::

    s3g rigs
    s3g rigs --json
"""

from __future__ import annotations

import argparse
import json
import math
import sys

__all__ = ["add_parser", "run", "rig_rows", "format_table"]

_COLUMNS = ("rig", "cameras", "height_m", "pitch_deg", "yaw_offsets_deg", "size_px", "focal_px", "vfov_deg")


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "rigs",
        help="list the camera rigs of `s3g render --rig` (cameras, height, pitch, yaw offsets, size, focal, FoV)",
        description="List the preset camera rigs. Height and pitch 'track' follow the session's track "
        "(1.5 m with jitter, NCLT's Segway); yaw offsets are counter-clockwise (left) of the heading. "
        "A rig's frames go to <kind>/<session>/<rig>/Cam<k>/ (lb3/ for the nclt-* rigs).",
    )
    p.add_argument("--json", action="store_true", help="print the rows as JSON instead of a table")
    p.set_defaults(func=run)


def _num(values: list, unit_fn=lambda v: v) -> str:
    shown = ["track" if v is None else f"{unit_fn(v):g}" for v in values]
    return "/".join(dict.fromkeys(shown))


def rig_rows() -> list[dict]:
    """One row per preset rig, keys :data:`_COLUMNS` (numbers as text, several cameras joined by ``/``)."""
    from render.rigs import RIGS

    rows = []
    for rig in RIGS.values():
        specs = [c.spec for c in rig.cameras]
        rows.append(
            {
                "rig": rig.name,
                "cameras": ",".join(rig.camera_names),
                "height_m": _num([rig.height]),
                "pitch_deg": _num([s.mount_pitch for s in specs], lambda v: round(math.degrees(v), 1)),
                "yaw_offsets_deg": ",".join(f"{round(math.degrees(c.yaw_offset), 1):g}" for c in rig.cameras),
                "size_px": "/".join(dict.fromkeys(f"{s.width}x{s.height}" for s in specs)),
                "focal_px": _num([s.focal_px for s in specs], lambda v: round(v, 1)),
                "vfov_deg": _num([s.vertical_fov_deg for s in specs], lambda v: round(v, 1)),
                "description": rig.description,
            }
        )
    return rows


def format_table(rows: list[dict]) -> str:
    """A plain-text table of :func:`rig_rows`, one line per rig, then its description."""
    width = {c: max(len(c), *(len(r[c]) for r in rows)) for c in _COLUMNS}
    lines = ["  ".join(c.ljust(width[c]) for c in _COLUMNS).rstrip()]
    lines += ["  ".join(r[c].ljust(width[c]) for c in _COLUMNS).rstrip() for r in rows]
    lines.append("")
    lines += [f"{r['rig']}: {r['description']}" for r in rows]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    rows = rig_rows()
    print(json.dumps(rows, indent=2) if args.json else format_table(rows), file=sys.stdout)
    return 0
