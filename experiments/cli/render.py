"""``s3g render``: render sessions of a world into an NCLT-layout dataset.

Example::

    s3g render --world W/world.json --sessions WI,SP,SU,AU,EX --out DATA --size 616x808 --depth
    s3g render --world W/world.json --out DATA --rig car-forward          # a second rig, same dataset
    s3g render --world W/world.json --out /shared/DATA --scheduler tcp://SCHEDULER:8786   # a Dask cluster
    s3g render --world W/world.json --out FULL --lod off    # every part at full detail (default: level of detail)
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

from experiments.executors import SCHEDULER_HELP

__all__ = ["add_parser", "run", "parse_size"]


def parse_size(text: str) -> tuple[int, int]:
    """``"616x808"`` -> (616, 808): width x height in pixels."""
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m.group(1)) < 2 or int(m.group(2)) < 2:
        raise argparse.ArgumentTypeError(f"--size: expected WIDTHxHEIGHT like 616x808, got {text!r}")
    return int(m.group(1)), int(m.group(2))


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "render",
        help="render sessions of a world into an NCLT-layout dataset (RGB, trainId labels, poses)",
        description="Render the sessions of a world along their routes with pybullet into DATA/ in the NCLT "
        "layout: images/, labels/ (Cityscapes trainIds), optional depth/ (uint16 mm), ground_truth/ CSVs "
        "(NED), world.json and manifest.json (written last, with a content hash). Re-running resumes; the "
        "output does not depend on --workers. The default camera is NCLT Cam5 at half scale.",
    )
    p.add_argument("--world", type=Path, required=True, metavar="FILE", help="world.json from `s3g world`")
    p.add_argument(
        "--sessions",
        default=None,
        metavar="A,B,..",
        help="comma-separated session names (default: every session of the world)",
    )
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="dataset folder (created or resumed)")
    p.add_argument(
        "--rig",
        default=None,
        metavar="NAME",
        help="camera rig (`s3g rigs` lists them; default nclt-cam5, NCLT Cam5 at half scale); "
        "several rigs share one dataset, each in <kind>/<session>/<rig>/Cam<k>/ (lb3/ for nclt-*)",
    )
    p.add_argument(
        "--size",
        type=parse_size,
        default=None,
        metavar="WxH",
        help="image width x height, px, of every camera (default: the rig's; 616x808 for NCLT Cam5)",
    )
    cam = p.add_mutually_exclusive_group()
    cam.add_argument(
        "--focal",
        type=float,
        default=None,
        metavar="PX",
        help="focal length, px (default: the rig's, 199.7 at 808 px height for NCLT Cam5, scaled with --size)",
    )
    cam.add_argument("--fov", type=float, default=None, metavar="DEG", help="vertical field of view, degrees")
    p.add_argument(
        "--height",
        type=float,
        default=None,
        metavar="M",
        help="camera height above ground, m (default: the rig's; the session's 1.5 m for NCLT)",
    )
    p.add_argument(
        "--pitch",
        type=float,
        default=None,
        metavar="DEG",
        help="camera pitch, degrees, positive up (default: the rig's; the session's for NCLT)",
    )
    p.add_argument(
        "--far",
        type=float,
        default=250.0,
        metavar="M",
        help="draw distance for standing objects, m (default 250; the ground reaches the horizon)",
    )
    p.add_argument("--step", type=float, default=1.0, metavar="M", help="frame spacing along the route (1.0 m)")
    p.add_argument("--workers", type=int, default=None, metavar="N", help="worker processes (default: CPU cores)")
    p.add_argument("--scheduler", default=None, metavar="SPEC", help=SCHEDULER_HELP)
    p.add_argument(
        "--chunk-frames",
        type=int,
        default=None,
        metavar="N",
        help="consecutive frames per task (default 16: one to a few seconds at 616x808)",
    )
    p.add_argument("--depth", action="store_true", help="also write 16-bit depth PNGs in millimetres")
    p.add_argument("--egl", action="store_true", help="render with pybullet's EGL plugin (default TinyRenderer)")
    p.add_argument(
        "--lod",
        choices=("on", "off"),
        default="on",
        help="level of detail: coarser trees far away, sub-pixel parts left out (default on); "
        "off renders every part at full detail",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--color-labels",
        action="store_true",
        help="also write Cityscapes-palette labels_color/<session>/<rig>/Cam<k>/<utime>_color.png companions",
    )
    p.set_defaults(func=run)


def _executor(args: argparse.Namespace):
    """The executor of ``--scheduler`` (default: ``--workers`` local processes); None renders in-process."""
    from experiments.executors import check_shared_folder, make_executor

    if args.scheduler is None and args.workers == 1:
        return None
    executor = make_executor(args.scheduler, workers=args.workers)
    try:
        check_shared_folder(executor, args.out)
    except BaseException:
        executor.close()
        raise
    return executor


def _write_metadata(out: Path, rig, sessions: list[str], color_labels: bool) -> None:
    """Colour label companions, if asked (render_dataset writes intrinsics and TUM poses itself)."""
    from render.metadata import write_color_labels

    for name in sessions if color_labels else ():
        for cam in rig.camera_names:
            write_color_labels(out, name, rig.name, cam)


def run(args: argparse.Namespace) -> int:
    from render import render_dataset
    from render.camera import MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE
    from render.chunks import load_world
    from render.rigs import get_rig

    rig = get_rig(args.rig)
    w, h = args.size or (rig.cameras[0].spec.width, rig.cameras[0].spec.height)
    if max(w, h) > MAX_IMAGE_SIDE or w * h > MAX_IMAGE_PIXELS:
        raise ValueError(f"--size: {w}x{h} exceeds the limit ({MAX_IMAGE_SIDE} px a side, {MAX_IMAGE_PIXELS} pixels)")
    if not (math.isfinite(args.step) and args.step > 0):
        raise ValueError(f"--step: expected a finite number > 0 metres, got {args.step}")
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers: expected >= 1, got {args.workers}")
    if args.chunk_frames is not None and args.chunk_frames < 1:
        raise ValueError(f"--chunk-frames: expected >= 1, got {args.chunk_frames}")
    focal = args.focal  # None: the rig's, its field of view kept at any --size
    if args.fov is not None:
        focal = (h / 2) / math.tan(math.radians(args.fov) / 2) if 0 < args.fov < 180 else -1.0
        if focal <= 0:
            raise ValueError(f"--fov: expected 0..180 degrees, got {args.fov}")
    pitch = None if args.pitch is None else math.radians(args.pitch)
    rig = rig.with_overrides(size=args.size, focal_px=focal, height=args.height, pitch=pitch, far=args.far)
    if args.sessions is None:
        sessions = list(load_world(args.world).session_names) if args.world.is_file() else []
    else:
        sessions = [s.strip() for s in args.sessions.split(",") if s.strip()]
    chunk = {} if args.chunk_frames is None else {"chunk_frames": args.chunk_frames}
    executor = _executor(args)
    try:
        summary = render_dataset(
            args.world,
            sessions,
            args.out,
            rig=rig,
            step=args.step,
            workers=args.workers,
            depth=args.depth,
            egl=args.egl,
            lod=args.lod == "on",
            executor=executor,
            progress=not args.no_progress,
            **chunk,
        )
    finally:
        if executor is not None:
            executor.close()
    _write_metadata(args.out, rig, sessions, args.color_labels)
    frames = ", ".join(f"{k} {v}" for k, v in summary.frames.items())
    print(
        f"{summary.root}: {sum(summary.frames.values())} frames ({frames}); rendered {summary.rendered} now; "
        f"content sha256 {summary.content_sha256[:16]}",
        file=sys.stdout,
    )
    if summary.repaired:
        print(f"s3g render: repaired {summary.repaired} damaged frames (re-rendered)", file=sys.stderr)
    return 0
