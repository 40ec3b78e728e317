"""``s3g segment``: train the small learned segmenter, apply it to a session, score it per season.

Example::

    s3g segment train --data DATA --session EX --out models/seg --size 308x404 --frames 240 --epochs 100
    s3g segment apply --model models/seg --data DATA --session WI --out LABELS
    s3g segment eval --model models/seg --data DATA --sessions EX,WI,SP,SU,AU --out reports/seg

``apply`` writes ``LABELS/<session>/lb3/Cam5/<utime>.png`` (trainIds at the label
resolution), a folder that ``--labels-root`` / ``labels_root`` reads like a user
segmenter's output. ``eval`` writes ``segmentation.json``, ``segmentation.md``, and per session a
confusion plot and ``errors_<session>.png``: of each of ``--overlays`` equal stretches of the session, the
frame with the most pixels in the wrong category, as RGB, truth, prediction and its errors.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict, replace
from pathlib import Path

import torch

from common.files import atomic_write_json, atomic_write_text
from experiments.cli.render import parse_size
from s3g.datasets import load_session
from s3g.segment_eval import WorstFrames, apply_session, evaluate_session, iou_scores, read_rgb
from s3g.segment_train import (
    CLASS_WEIGHTS,
    SegTrainConfig,
    evenly_spaced,
    load_training_frames,
    split_frames,
    train_segnet,
)
from s3g.segmenter import CONTEXT_DILATION, SegmenterConfig
from s3g.segmenter_files import load_segnet, save_segnet

__all__ = ["add_parser", "run_train", "run_apply", "run_eval"]

_TC = SegTrainConfig()
_MC = SegmenterConfig()
MAX_EPOCHS = 100_000
#: The command's recipe (``benchmarks/bench_segment.py --recipe best``): the net at half the input's
#: resolution with logits at the input's, the Lovasz term (weight 2, on one pixel of each 2 x 2 square), and the
#: flip average. Weight 2 against 1 with the edge-sampled losses, 100 epochs of 120 frames on 1 thread: 0.847 and
#: 0.830 against 0.838 and 0.822 at seeds 0 and 1 (3: 0.833, 0.837).
DEFAULT_SPACE_TO_DEPTH, DEFAULT_LOVASZ, DEFAULT_LOVASZ_STRIDE = 2, 2.0, 2
#: ``--loss-sample``: the losses at the label edges and a uniform draw of the rest, a quarter of the positions in all
#: (:mod:`s3g.segment_sample`).
DEFAULT_LOSS_SAMPLE = 0.25
#: ``eval --overlays``: frames in each session's ``errors_<session>.png`` (at most ``MAX_OVERLAYS``).
DEFAULT_OVERLAYS, MAX_OVERLAYS = 4, 32


def _dilation(text: str) -> tuple[int, ...]:
    """``"2,2,2,4"`` -> ``(2, 2, 2, 4)``, or a one-line ValueError naming the flag."""
    try:
        d = tuple(int(v) for v in text.split(","))
    except ValueError:
        d = ()
    if len(d) != 4 or not all(1 <= v <= 16 for v in d):
        raise ValueError(f"--dilation: expected four integers D16,D8,D4,D2 in 1..16, got {text}")
    return d


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("segment", help="train, apply and score the small learned segmenter")
    sub = p.add_subparsers(dest="segment_command", metavar="ACTION", required=True)
    t = sub.add_parser("train", help="train on one session's RGB frames and ground-truth trainIds")
    t.add_argument("--data", required=True, help="dataset root (NCLT layout, with images/ and labels/)")
    t.add_argument("--session", required=True, help="training session name")
    t.add_argument("--out", required=True, help="model folder to write (model.pt + config.json)")
    t.add_argument(
        "--size",
        type=parse_size,
        default=(_MC.width, _MC.height),
        help=f"model input WIDTHxHEIGHT (default {_MC.width}x{_MC.height})",
    )
    t.add_argument("--epochs", type=int, default=_TC.epochs, help="training epochs")
    t.add_argument(
        "--frames",
        type=int,
        default=0,
        help="train on N frames outside the held-out block, evenly spaced in time (default 0: all of them)",
    )
    t.add_argument("--seed", type=int, default=0, help="seed of weights, shuffling and augmentation")
    t.add_argument("--batch", type=int, default=_TC.batch_size, help="frames per batch")
    t.add_argument("--lr", type=float, default=_TC.lr, help="peak Adam learning rate (one-cycle schedule)")
    t.add_argument("--class-weights", choices=CLASS_WEIGHTS, default=_TC.class_weights, help="per-class loss weights")
    t.add_argument(
        "--patch", type=float, default=_TC.patch, help="training patch side as a share of the input's (0, 1]"
    )
    t.add_argument(
        "--hard-fraction", type=float, default=_TC.hard_fraction, help="share of the hardest pixels the loss keeps"
    )
    t.add_argument(
        "--class-uniform",
        type=float,
        default=_TC.class_uniform,
        help="share of training patches centred on a pixel of a class drawn uniformly among the frame's [0, 1]",
    )
    t.add_argument(
        "--jitter",
        type=float,
        default=_TC.jitter,
        help="colour-jitter strength [0, 1): brightness, contrast and saturation factors in 1 +- J",
    )
    t.add_argument(
        "--jitter-fraction",
        type=float,
        default=_TC.jitter_fraction,
        help="share of training patches that get colour jitter [0, 1] (the rest keep the rendered colours)",
    )
    t.add_argument(
        "--space-to-depth",
        type=int,
        default=DEFAULT_SPACE_TO_DEPTH,
        help="fold S x S input pixels into channels: the net runs at 1/S of --size, logits at --size "
        f"(1..4, default {DEFAULT_SPACE_TO_DEPTH})",
    )
    t.add_argument(
        "--lovasz",
        type=float,
        default=DEFAULT_LOVASZ,
        help="weight of the Lovasz-softmax term over the 7 categories, 0 = cross-entropy only "
        f"(default {DEFAULT_LOVASZ:g})",
    )
    t.add_argument(
        "--loss-sample",
        type=float,
        default=DEFAULT_LOSS_SAMPLE,
        help="share (0, 1] of the net's output positions the losses read: every label edge, the rest drawn "
        f"uniformly (1: every pixel; default {DEFAULT_LOSS_SAMPLE:g})",
    )
    t.add_argument(
        "--no-flip-average",
        dest="flip_average",
        action="store_false",
        help="predict from the frame alone, not the mean with its mirror image (half the inference cost)",
    )
    t.add_argument(
        "--dilation",
        default=",".join(map(str, CONTEXT_DILATION)),
        help="dilation of the decoder blocks' depthwise 3x3 convolutions at 1/16, 1/8, 1/4 and 1/2 of the net's "
        f"resolution, D16,D8,D4,D2 (1..16 each; default {','.join(map(str, CONTEXT_DILATION))}; 1,1,1,1: none)",
    )
    t.add_argument(
        "--local-contrast",
        action="store_true",
        help="three more input channels: each RGB channel's standard deviation over the pixel's 3x3 neighbourhood",
    )
    t.add_argument(
        "--val-every",
        type=int,
        default=_TC.val_every,
        help="score the held-out block every N epochs and after the last (the weights do not depend on it)",
    )
    t.add_argument("--labels-root", default=None, help="ground-truth folder mirroring images/ (default DATA/labels)")
    t.add_argument("--threads", type=int, default=0, help="torch CPU threads (default: torch's choice)")
    t.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    t.set_defaults(func=run_train)
    a = sub.add_parser("apply", help="write a session's predicted trainId PNGs into a folder mirroring images/")
    a.add_argument("--model", required=True, help="segmenter folder from `s3g segment train`")
    a.add_argument("--data", required=True, help="dataset root (NCLT layout)")
    a.add_argument("--session", required=True, help="session(s) to segment, comma-separated")
    a.add_argument("--out", required=True, help="label folder to write: OUT/<session>/lb3/Cam5/<utime>.png")
    a.add_argument("--threads", type=int, default=0, help="torch CPU threads (default: torch's choice)")
    a.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    _no_flip(a)
    a.set_defaults(func=run_apply)
    e = sub.add_parser("eval", help="per-session mIoU (trainIds and categories), per-class IoU, confusion plots")
    e.add_argument("--model", required=True, help="segmenter folder from `s3g segment train`")
    e.add_argument("--data", required=True, help="dataset root (NCLT layout, with ground-truth labels/)")
    e.add_argument("--sessions", required=True, help="sessions to score, comma-separated (e.g. EX,WI,SP,SU,AU)")
    e.add_argument("--labels-root", default=None, help="ground-truth folder mirroring images/ (default DATA/labels)")
    e.add_argument(
        "--out", default=None, help="folder for segmentation.json, segmentation.md, confusion plots and error overlays"
    )
    e.add_argument("--threads", type=int, default=0, help="torch CPU threads (default: torch's choice)")
    e.add_argument(
        "--overlays",
        type=int,
        default=DEFAULT_OVERLAYS,
        help=f"with --out: errors_<session>.png shows the worst frame of each of this many stretches of the session "
        f"(0: none; default {DEFAULT_OVERLAYS})",
    )
    e.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    _no_flip(e)
    e.set_defaults(func=run_eval)


def _no_flip(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--no-flip-average",
        dest="flip_average",
        action="store_false",
        help="predict from the frame alone even if the model averages it with its mirror image (twice as fast)",
    )


def _load(args: argparse.Namespace):
    """``load_segnet(args.model)``, without the flip average under ``--no-flip-average``."""
    model, cfg = load_segnet(args.model)
    if not args.flip_average:
        model.config = replace(model.config, flip_average=False)
    return model, cfg


def _sessions(text: str, flag: str) -> list[str]:
    names = [s.strip() for s in text.split(",") if s.strip()]
    if not names or len(set(names)) != len(names):
        raise ValueError(f"{flag}: expected distinct comma-separated session names, got {text!r}")
    return names


def _threads(n: int) -> None:
    if n < 0:
        raise ValueError(f"--threads: expected >= 0, got {n}")
    if n > 0:
        torch.set_num_threads(n)


def run_train(args: argparse.Namespace) -> int:
    for name in ("epochs", "batch"):
        if not 1 <= getattr(args, name) <= MAX_EPOCHS:
            raise ValueError(f"--{name}: must be in 1..{MAX_EPOCHS}, got {getattr(args, name)}")
    if not (args.lr > 0 and args.lr < 10):
        raise ValueError(f"--lr: expected a number in (0, 10), got {args.lr}")
    for name in ("patch", "hard_fraction", "loss_sample"):
        if not 0 < getattr(args, name) <= 1:
            raise ValueError(f"--{name.replace('_', '-')}: expected a number in (0, 1], got {getattr(args, name)}")
    for name in ("class_uniform", "jitter_fraction"):
        if not 0 <= getattr(args, name) <= 1:
            raise ValueError(f"--{name.replace('_', '-')}: expected a number in [0, 1], got {getattr(args, name)}")
    if not 0 <= args.jitter < 1:
        raise ValueError(f"--jitter: expected a number in [0, 1), got {args.jitter}")
    if args.seed < 0:
        raise ValueError(f"--seed: expected a non-negative integer, got {args.seed}")
    if args.frames < 0:
        raise ValueError(f"--frames: expected a non-negative integer (0: all), got {args.frames}")
    _threads(args.threads)
    torch.manual_seed(args.seed)  # the one global seed; training also forks its own
    if not 1 <= args.space_to_depth <= 4:
        raise ValueError(f"--space-to-depth: expected 1..4, got {args.space_to_depth}")
    if not 0 <= args.lovasz <= 100:
        raise ValueError(f"--lovasz: expected a number in [0, 100], got {args.lovasz}")
    if not 1 <= args.val_every <= 1000:
        raise ValueError(f"--val-every: expected 1..1000, got {args.val_every}")
    mc = SegmenterConfig(
        width=args.size[0],
        height=args.size[1],
        space_to_depth=args.space_to_depth,
        flip_average=args.flip_average,
        dilation=_dilation(args.dilation),
        local_contrast=args.local_contrast,
    )
    tc = SegTrainConfig(
        epochs=args.epochs,
        batch_size=args.batch,
        lr=args.lr,
        class_weights=args.class_weights,
        patch=args.patch,
        hard_fraction=args.hard_fraction,
        class_uniform=args.class_uniform,
        jitter=args.jitter,
        jitter_fraction=args.jitter_fraction,
        lovasz=args.lovasz,
        lovasz_stride=DEFAULT_LOVASZ_STRIDE,
        val_every=args.val_every,
        loss_sample=args.loss_sample,
    )
    images, labels = load_training_frames(
        args.data, args.session, mc, labels_root=args.labels_root, progress=args.progress
    )
    t0 = time.perf_counter()
    model, history = train_segnet(
        images, labels, mc, tc, seed=args.seed, train_frames=args.frames, progress=args.progress
    )
    seconds = time.perf_counter() - t0
    tr, va = split_frames(len(images), tc.val_fraction, tc.val_gap)
    used = evenly_spaced(tr.size, args.frames).size
    train = {"data": str(args.data), "session": args.session, "frames": len(images), "train_frames": int(used)}
    train.update(val_frames=int(va.size), threads=torch.get_num_threads(), seconds=round(seconds, 1))
    extra = {"seed": args.seed, "train": train, "hyperparameters": asdict(tc), "history": history}
    out = save_segnet(args.out, model, extra)
    last = history[-1]
    val = "" if "val_miou" not in last else f", held-out mIoU {last['val_miou']:.3f} (categories "
    val += "" if "val_miou" not in last else f"{last['val_category_miou']:.3f})"
    print(
        f"trained segmenter on {args.session}: {used} of {len(images)} frames, {len(history)} epochs "
        f"in {seconds:.0f} s{val}"
    )
    print(f"-> {out}")
    return 0


def run_apply(args: argparse.Namespace) -> int:
    _threads(args.threads)
    model, _ = _load(args)
    for session in _sessions(args.session, "--session"):
        n = apply_session(model, args.data, session, args.out, progress=args.progress)
        print(f"segmented {session}: {n} frames -> {Path(args.out) / session}")
    return 0


def run_eval(args: argparse.Namespace) -> int:
    from experiments.report.segment_report import plot_confusion, segmentation_markdown

    sessions = _sessions(args.sessions, "--sessions")
    if not 0 <= args.overlays <= MAX_OVERLAYS:
        raise ValueError(f"--overlays: expected 0..{MAX_OVERLAYS} frames, got {args.overlays}")
    _threads(args.threads)
    model, cfg = _load(args)
    keep = args.overlays if args.out is not None else 0
    # the sessions' frames, that the kept frames' indices name (listed only when there are overlays to write)
    frames = (
        {s: load_session(args.data, s, labels_root=args.labels_root, require_images=True) for s in sessions}
        if keep
        else {}
    )
    worst = {s: WorstFrames(keep, len(d)) for s, d in frames.items()}
    confs = {
        s: evaluate_session(
            model, args.data, s, labels_root=args.labels_root, progress=args.progress, worst=worst.get(s)
        )
        for s in sessions
    }
    scores = {s: iou_scores(c) for s, c in confs.items()}
    md = segmentation_markdown(scores, model=str(args.model), train_session=cfg.get("train", {}).get("session"))
    print(md, end="")
    if args.out is not None:
        out = Path(args.out)
        record = {"model": str(args.model), "data": str(args.data), "flip_average": model.config.flip_average}
        record["sessions"] = scores
        record["confusion"] = {s: c.tolist() for s, c in confs.items()}
        atomic_write_text(out / "segmentation.md", md)
        record["overlays"] = {}
        for s, c in confs.items():
            plot_confusion(c, out / f"confusion_{s}.png", title=f"{s}: mIoU {scores[s]['miou'] or 0:.3f}")
            if s in worst and worst[s].frames:
                record["overlays"][s] = _write_overlays(frames[s], s, worst[s].frames, out / f"errors_{s}.png")
        atomic_write_json(out / "segmentation.json", record)
        print(f"-> {out}")
    return 0


def _write_overlays(data, session: str, frames: list[dict], path: Path) -> list[dict]:
    """``errors_<session>.png`` of the worst frames (:func:`error_overlays`); their utimes and error counts.

    ``data``: the session (:func:`~s3g.datasets.load_session`) whose frames :class:`WorstFrames` indexed.
    """
    from experiments.report.segment_report import error_overlays

    rows, listed = [], []
    for f in frames:
        frame = data.frames[f["index"]]
        share = f["errors"] / max(f["pixels"], 1)
        utime = frame.image_path.stem
        title = f"{session} {utime}: {share:.1%} of its labelled pixels in the wrong category"
        rows.append({"title": title, "rgb": read_rgb(frame.image_path), "truth": f["truth"], "pred": f["pred"]})
        listed.append({"utime": utime, "wrong_category_pixels": f["errors"], "labelled_pixels": f["pixels"]})
    error_overlays(rows, path)
    return listed
