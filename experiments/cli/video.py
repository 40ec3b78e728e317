"""``s3g video``: a session as a GIF or MP4, RGB | colour labels | S2G overlay along the route.

Example::

    s3g video --data DATA --session WI --out wi.gif
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["add_parser", "run"]


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "video",
        help="a session as a video: RGB | colour labels | scene graph overlay, with a progress bar",
        description="Write one video frame per dataset frame along the route. GIF needs nothing extra; "
        "MP4 needs the [video] extra (imageio with ffmpeg).",
    )
    p.add_argument("--data", type=Path, required=True, metavar="DIR", help="dataset root (NCLT layout)")
    p.add_argument("--session", required=True, metavar="NAME", help="session to show, e.g. WI")
    p.add_argument("--out", type=Path, required=True, metavar="FILE", help="output .gif or .mp4")
    p.add_argument("--fps", type=float, default=5.0, metavar="N", help="frames per second (default %(default)s)")
    p.add_argument("--every", type=int, default=1, metavar="K", help="use every K-th frame (default %(default)s)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (default: shown)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from experiments.report.video import write_video

    if not args.out.parent.is_dir():
        raise OSError(f"--out {args.out}: folder {args.out.parent} does not exist")
    n = write_video(args.data, args.session, args.out, fps=args.fps, every=args.every, progress=not args.no_progress)
    print(f"{args.out}: {n} frames", file=sys.stdout)
    return 0
