"""``s3g nclt``: the cross-season protocol on real NCLT sessions.

Reads the real NCLT layout under ``--root`` (``ground_truth/groundtruth_<date>.csv``,
``images/<date>/lb3/Cam5/<utime>.tiff``) and trainId label PNGs from any segmenter
under ``--labels`` mirroring ``images/`` (``<date>/lb3/Cam5/<utime>.png``, any
resolution: the graph thresholds scale with the pixel count).

``--sessions`` lists the session dates in the config's season-code order (default
EX, WI, SP, SU, AU): 2012-05-11, 2012-01-22, 2012-03-31, 2012-08-04, 2012-11-17.

Every session, image and label is checked before anything is written: a missing
one is a one-line error naming it, exit code 2, and ``--out`` stays untouched.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from experiments.run.config import resolve_config
from experiments.run.experiment import DataSource, Experiment
from experiments.run.pipeline import Pipeline
from s3g.datasets import CAMERA_SUBDIR, groundtruth_path, load_session
from s3g.errors import DatasetError
from s3g.label_io import read_label_png

__all__ = ["add_parser", "run", "check_sessions", "DEFAULT_SESSIONS"]

#: The paper's sessions in season-code order EX, WI, SP, SU, AU.
DEFAULT_SESSIONS = ("2012-05-11", "2012-01-22", "2012-03-31", "2012-08-04", "2012-11-17")
_IMAGE_EXTS = (".tiff", ".tif", ".png")


def add_parser(sub) -> None:
    """Register ``s3g nclt``."""
    p = sub.add_parser(
        "nclt",
        help="run the cross-season protocol on real NCLT sessions",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--root", required=True, type=Path, help="NCLT root (ground_truth/, images/)")
    p.add_argument("--labels", required=True, type=Path, help="label root mirroring images/ (trainId PNGs)")
    p.add_argument("--out", required=True, type=Path, help="output folder")
    p.add_argument(
        "--sessions",
        default=",".join(DEFAULT_SESSIONS),
        help="comma-separated dates in season-code order (default: %(default)s)",
    )
    p.add_argument("--preset", default="campus", help="protocol preset (default: %(default)s)")
    p.add_argument("--config", type=Path, default=None, help="TOML/JSON config over the preset")
    p.add_argument("--episodes", type=int, default=None, help="episodes per pair (overrides the config)")
    p.add_argument("--seed", type=int, default=None, help="root seed (overrides the config)")
    p.add_argument("--cache", type=Path, default=None, help="stage cache (default: OUT/cache)")
    p.add_argument("--fresh", action="store_true", help="ignore cached stages")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def check_sessions(root: Path, labels: Path, sessions: list[str]) -> None:
    """Check that every session, image and label exists, without writing anything.

    Raises:
        DatasetError: the first missing session, ground-truth file, image folder,
            image or label, naming it.
    """
    if not root.is_dir():
        raise DatasetError(f"NCLT root {root} not found")
    if not labels.is_dir():
        raise DatasetError(f"label root {labels} not found")
    for s in sessions:
        gt = groundtruth_path(root, s)
        if not gt.is_file():
            raise DatasetError(f"session {s!r}: ground truth {gt} not found")
        img_dir = root / "images" / s / CAMERA_SUBDIR
        lab_dir = labels / s / CAMERA_SUBDIR
        if not img_dir.is_dir():
            raise DatasetError(f"session {s!r}: image folder {img_dir} not found")
        if not lab_dir.is_dir():
            raise DatasetError(f"session {s!r}: label folder {lab_dir} not found")
        images = sorted(p for p in img_dir.iterdir() if p.suffix.lower() in _IMAGE_EXTS and p.stem.isdigit())
        if not images:
            raise DatasetError(f"session {s!r}: no images in {img_dir}")
        have = {p.stem for p in lab_dir.iterdir() if p.suffix.lower() == ".png"}
        for img in images:
            if img.stem not in have:
                raise DatasetError(f"session {s!r}: label {lab_dir / (img.stem + '.png')} for image {img} not found")
        image_stems = {p.stem for p in images}
        for stem in sorted(have - image_stems):
            raise DatasetError(f"session {s!r}: image for label {lab_dir / (stem + '.png')} not found in {img_dir}")
        for stem in sorted(have):  # decoded and checked now, so no cache is written over a bad label
            read_label_png(lab_dir / f"{stem}.png")
        data = load_session(root, s, labels_root=labels, require_images=True)
        if len(data) == 0:
            raise DatasetError(f"session {s!r}: no frame matches a ground-truth row in {gt}")


def run(args: argparse.Namespace) -> int:
    """Validate, run the protocol, write the outputs."""
    from experiments.report.results import write_outputs

    cfg = resolve_config(args.preset, args.config, episodes_per_pair=args.episodes, seed=args.seed)
    dates = [s.strip() for s in args.sessions.split(",") if s.strip()]
    if len(dates) != len(cfg.sessions):
        raise DatasetError(
            f"--sessions: {len(dates)} given ({','.join(dates)}), but the protocol needs "
            f"{len(cfg.sessions)} in season-code order {','.join(cfg.sessions)}"
        )
    if len(set(dates)) != len(dates):
        raise DatasetError(f"--sessions: duplicate session in {','.join(dates)}")
    out = args.out
    if out.exists() and not out.is_dir():
        raise DatasetError(f"--out {out}: exists and is not a folder")
    parent = out if out.is_dir() else next((p for p in out.parents if p.exists()), Path("."))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise DatasetError(f"--out {out}: {parent} is not writable")
    check_sessions(args.root, args.labels, dates)
    import torch

    torch.manual_seed(cfg.seed)  # seeded once here; every model also draws from its own derived seed
    torch.set_num_threads(1)  # tiny graph batches: threads cost more than they gain (see experiments.cli.demo)
    meta = {"root": str(args.root.resolve()), "labels": str(args.labels.resolve())}
    src = DataSource("nclt", args.root, args.labels, dict(zip(cfg.sessions, dates, strict=True)), meta)
    pipe = Pipeline(args.cache or out / "cache", fresh=args.fresh, progress=not args.quiet, total_stages=7)
    exp = Experiment(src, cfg, pipe).run()
    write_outputs(exp, out, pipe)
    if not args.quiet:
        print(f"s3g nclt: wrote {out / 'report.md'}")
    return 0
