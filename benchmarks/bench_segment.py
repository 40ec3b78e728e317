"""The learned segmenter on CPU: held-out accuracy, training time and inference frames/s.

Run: ``.venv/bin/python benchmarks/bench_segment.py [--data DATA] [--threads 1 2] [--speed-only]
[--recipe demo|best] [--full-size] [--epochs N] [--jitter J] [--seed S] [--frames N] [--patch P] [--batch-size B]
[--lovasz W] [--lovasz-stride K] [--lr LR] [--class-uniform U] [--jitter-fraction F] [--train-threads T]
[--dilation D16,D8,D4,D2] [--channels C2,C4,C8,C16] [--detail-channels D] [--local-contrast]
[--loss-sample R] [--lovasz-speed] [--malloc kept|glibc]``

Accuracy: a recipe trained on the EX session's training split, on 2 threads, as the demo trains.

- ``--recipe demo`` (the default): the demo's learned-labels settings
  (:func:`experiments.run.labels.segmenter_configs` of the default ``ExperimentConfig``: model
  input at half the render size (``--full-size``: at the render size), its ``segment`` training
  config and ``segment_frames``).
- ``--recipe best``: the demo's config with ``segment_input = "fold"`` (input at the render size
  folded 2 x 2 into channels: the net runs at half resolution, its logits at full; the flip
  average at inference) and the Lovasz term over the 7 categories beside the cross-entropy
  (:data:`experiments.cli.segment.DEFAULT_LOVASZ` on every ``DEFAULT_LOVASZ_STRIDE``-th pixel), both read at
  the label edges and a uniform draw of the other positions (``DEFAULT_LOSS_SAMPLE``, :mod:`s3g.segment_sample`;
  ``--loss-sample 1``: every pixel, the recipe before it): the net and loss of ``s3g segment train``'s defaults,
  at the demo's epochs unless ``--epochs``. The split is :func:`s3g.segment_train.split_frames`: the middle
``val_fraction`` of EX's frames in time order is held out, with ``val_gap`` frames on each
side used for neither part (a gap along the route); the training frames are
``segment_frames`` evenly spaced frames of the rest. Printed: the training wall time (and
its CPU time), the held-out EX 7-category and 19-trainId mIoU, per-class and per-category
IoU, and the mIoU of every other session (all their frames: the per-season drop); with the flip
average, the held-out score and the frames/s without it too (``*_noflip`` in ``RESULT``).

``--data`` is a campus-small render at the demo's size, e.g.::

    s3g world --preset campus-small --seed 0 --out W
    s3g render --world W/world.json --sessions EX,WI,SP,SU,AU --out DATA --size 308x404 --step 4

Without ``--data`` the script runs those two commands itself into a temporary folder, so
one command reproduces the figures. Inference is the whole per-frame path of
``s3g segment apply``: a 308x404 (WxH) RGB frame resized to the model's input size, the
forward pass of the fused net (BatchNorm folded into the convolutions, as ``load_segnet`` gives it),
logits at 308x404, argmax; one frame at a time and in batches of 2, 4 and 8, interleaved (``s3g segment
apply/eval`` and the demo's labelling run :data:`s3g.segment_eval.PREDICT_BATCH` images per pass), with freed
heap memory kept mapped as the ``s3g`` CLI runs (:mod:`common.malloc`; ``--malloc glibc``: glibc's own heap
trimming), and its page faults per frame. The last line is machine-readable::

    RESULT heldout_ex_miou7=<f> heldout_ex_miou19=<f> train_s=<f> train_cpu_s=<f> infer_fps_2threads=<f> ...

Prints figures, asserts nothing.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from common.malloc import keep_freed_memory
from experiments.cli.segment import DEFAULT_LOSS_SAMPLE, DEFAULT_LOVASZ, DEFAULT_LOVASZ_STRIDE
from experiments.run.config import ExperimentConfig
from experiments.run.labels import SEGMENTER_THREADS, segmenter_configs
from s3g.label_io import read_label_png
from s3g.segment_eval import PREDICT_BATCH, confusion, evaluate_session, frames_per_pass, iou_scores
from s3g.segment_loss import lovasz_categories, lovasz_float_sort
from s3g.segment_train import evenly_spaced, load_training_frames, split_frames, train_segnet
from s3g.segmenter import SegmenterConfig, SegNet, predict_batch, predict_train_ids

SESSIONS = ("EX", "WI", "SP", "SU", "AU")
_FRAME_HW = (404, 308)


def bench_inference(
    model: SegNet, threads: int, batches=(1,), frames: int = 40, blocks: int = 4
) -> tuple[dict[int, float], dict[int, float]]:
    """Frames/s of :func:`predict_batch` on 308x404 frames with ``threads`` torch threads, per batch size.

    Batch 1 is :func:`predict_train_ids` (``frames`` frames); each batch size runs ``frames`` frames per
    block, the sizes interleaved over ``blocks`` blocks, and the median block is given.

    Returns:
        ``(frames/s, page faults per frame)``, each by batch size.
    """
    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        rgb = np.random.default_rng(0).integers(0, 256, (*_FRAME_HW, 3), dtype=np.uint8)
        for b in batches:
            predict_batch(model, [rgb] * b, _FRAME_HW)
        fps: dict[int, list[float]] = {b: [] for b in batches}
        faults = dict.fromkeys(batches, 0)
        for _ in range(blocks):
            for b in batches:
                f, t = resource.getrusage(resource.RUSAGE_SELF).ru_minflt, time.perf_counter()
                for _ in range(max(1, frames // b)):
                    predict_batch(model, [rgb] * b, _FRAME_HW)
                fps[b].append(max(1, frames // b) * b / (time.perf_counter() - t))
                faults[b] += resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f
        per = {b: faults[b] / (blocks * max(1, frames // b) * b) for b in batches}
        return {b: float(np.median(v)) for b, v in fps.items()}, per
    finally:
        torch.set_num_threads(before)


def bench_lovasz(threads: int, stride: int = 2, reps: int = 12) -> tuple[float, float]:
    """ms per forward + backward of :func:`lovasz_categories` and of its float-sort form, interleaved.

    On one training batch's logits (8 patches of 202 x 154, the best recipe's), random (every error over
    the eps, the most a sort can take); the medians of ``reps`` interleaved blocks of 3 calls each.
    """
    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        g = torch.Generator().manual_seed(0)
        shape = (8, 19, _FRAME_HW[0] // 2, _FRAME_HW[1] // 2)
        logits = (3 * torch.randn(shape, generator=g)).contiguous(memory_format=torch.channels_last)
        y = torch.randint(0, 19, (shape[0], *shape[2:]), generator=g)
        times: dict = {lovasz_categories: [], lovasz_float_sort: []}
        for _ in range(reps):
            for fn, ts in times.items():
                x = logits.clone().requires_grad_()
                fn(x, y, stride).backward()
                t = time.perf_counter()
                for _ in range(3):
                    fn(x, y, stride).backward()
                ts.append((time.perf_counter() - t) / 3 * 1000)
        return float(np.median(times[lovasz_categories])), float(np.median(times[lovasz_float_sort]))
    finally:
        torch.set_num_threads(before)


def render_dataset(out: Path, size: tuple[int, int], step: float) -> Path:
    """A campus-small world (seed 0) and its five sessions rendered into ``out/DATA``; returns that folder."""
    cli = [sys.executable, "-m", "experiments.cli"]
    env = dict(os.environ)
    subprocess.run(
        [*cli, "world", "--preset", "campus-small", "--seed", "0", "--out", str(out / "W"), "--no-glb"],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
    )
    data = out / "DATA"
    render = ["render", "--world", str(out / "W" / "world.json"), "--sessions", ",".join(SESSIONS)]
    render += ["--out", str(data), "--size", f"{size[0]}x{size[1]}", "--step", f"{step:g}", "--no-progress"]
    subprocess.run([*cli, *render], check=True, env=env, stdout=subprocess.DEVNULL)
    return data


def _fmt(scores: dict) -> str:
    return " ".join(f"{k}={'-' if v is None else f'{v:.3f}'}" for k, v in scores.items())


def _model_config(
    cfg: ExperimentConfig,
    full_size: bool,
    recipe: str = "demo",
    dilation=None,
    local_contrast=False,
    channels=None,
    detail_channels=None,
    **train,
):
    """A recipe's segmenter settings (module docstring); ``--full-size``: the demo's input at the label size.

    ``dilation``: the net's decoder dilation (``None``: the config's ``segment_dilation``); ``local_contrast``: the
    config's ``segment_local_contrast`` on (the net's 3x3 local-contrast input channels); ``channels``: the stem's and
    encoder stages' channels and ``detail_channels`` the full-resolution branch's (``None``: those of
    :class:`~s3g.segmenter.SegmenterConfig`). ``train``:
    overrides of the training config; those that are ``None`` keep the recipe's value.
    """
    if dilation is not None:
        cfg = cfg.replace(segment_dilation=tuple(dilation))
    if local_contrast:
        cfg = cfg.replace(segment_local_contrast=True)
    if recipe == "best":  # the demo's config with the fold input, the Lovasz term and the edge-sampled losses
        lovasz = dataclasses.replace(
            cfg.segment, lovasz=DEFAULT_LOVASZ, lovasz_stride=DEFAULT_LOVASZ_STRIDE, loss_sample=DEFAULT_LOSS_SAMPLE
        )
        cfg = cfg.replace(segment_input="fold", segment=lovasz)
    mc, tc = segmenter_configs(cfg)
    if full_size and recipe == "demo":
        mc = dataclasses.replace(mc, width=_FRAME_HW[1], height=_FRAME_HW[0])
    if channels is not None:
        mc = dataclasses.replace(mc, channels=tuple(channels))
    if detail_channels is not None:
        mc = dataclasses.replace(mc, detail_channels=int(detail_channels))
    return mc, dataclasses.replace(tc, **{k: v for k, v in train.items() if v is not None})


def bench_accuracy(
    data: Path,
    session: str,
    threads: int,
    full_size: bool = False,
    recipe: str = "demo",
    seed: int = 0,
    frames: int | None = None,
    dilation=None,
    local_contrast: bool = False,
    channels=None,
    detail_channels=None,
    **train,
) -> dict:
    """Train a recipe's segmenter on ``session``'s training split, score its held-out block and the other sessions.

    ``train``: overrides of the recipe's training config (``epochs``, ``jitter``; ``None`` keeps the recipe's).
    """
    cfg = ExperimentConfig()
    if frames is not None:
        cfg = cfg.replace(segment_frames=frames)
    mc, tc = _model_config(cfg, full_size, recipe, dilation, local_contrast, channels, detail_channels, **train)
    images, labels = load_training_frames(data, session, mc, progress=False)  # resized to the model input
    first = next(iter(sorted((data / "labels" / session).rglob("*.png"))), None)
    hw = None if first is None else read_label_png(first).shape
    if hw != _FRAME_HW:
        print(f"note: {data} {session} labels are {hw} (H, W), not the demo's {_FRAME_HW}")
    tr, va = split_frames(len(images), tc.val_fraction, tc.val_gap)
    if va.size == 0:
        raise SystemExit(f"{data}: session {session} has too few frames ({len(images)}) for a held-out block")
    sel = tr[evenly_spaced(tr.size, cfg.segment_frames)]
    print(
        f"{data} {session}: {len(images)} frames; training on {sel.size} of the {tr.size} outside the held-out "
        f"block (frames {va[0]}..{va[-1]}, gap {tc.val_gap}), recipe {recipe}: model input {mc.width}x{mc.height}, "
        f"space-to-depth {mc.space_to_depth}, flip average {mc.flip_average}, dilation {mc.dilation}, "
        f"channels {mc.channels}, detail channels {mc.detail_channels}, local contrast {mc.local_contrast}, "
        f"Lovasz {tc.lovasz:g}, "
        f"jitter fraction {tc.jitter_fraction:g}, loss sample {tc.loss_sample:g}, "
        f"{tc.epochs} epochs, seed {seed}"
    )
    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        t, c = time.perf_counter(), time.process_time()
        model, _ = train_segnet(
            images[sel], labels[sel], mc, dataclasses.replace(tc, val_fraction=0.0), seed=seed, progress=False
        )
        train_s, train_cpu = time.perf_counter() - t, time.process_time() - c
        model = model.fused()  # the inference net that load_segnet gives s3g segment apply and eval
        # Held-out frames scored at the label resolution, as ``s3g segment eval`` scores them.
        full = SegmenterConfig(width=_FRAME_HW[1], height=_FRAME_HW[0])
        hi, hl = (
            (images, labels)
            if (mc.height, mc.width) == _FRAME_HW
            else load_training_frames(data, session, full, progress=False)
        )
        held = iou_scores(sum(confusion(predict_train_ids(model, hi[i], hl[i].shape), hl[i]) for i in va))
        plain = _without_flip(model)
        held_plain = (
            held
            if plain is model
            else iou_scores(sum(confusion(predict_train_ids(plain, hi[i], hl[i].shape), hl[i]) for i in va))
        )
        others = {}
        for s in SESSIONS:
            if s != session and (data / "images" / s).is_dir():
                others[s] = iou_scores(evaluate_session(model, data, s, progress=False))
    finally:
        torch.set_num_threads(before)
    print(f"training: {train_s:.1f} s wall, {train_cpu:.1f} s CPU on {threads} threads")
    print(
        f"held-out {session} ({va.size} frames): mIoU 7 categories {held['category_miou']:.3f}, "
        f"19 trainIds {held['miou']:.3f}, pixel accuracy {held['pixel_acc']:.3f}"
    )
    if held_plain is not held:
        print(f"  without the flip average: mIoU 7 categories {held_plain['category_miou']:.3f}")
    print(f"  per category: {_fmt(held['per_category'])}")
    print(f"  per class: {_fmt({k: v for k, v in held['per_class'].items() if v is not None})}")
    for s, sc in others.items():
        print(
            f"{s} (all frames): mIoU 7 categories {sc['category_miou']:.3f}, 19 trainIds {sc['miou']:.3f}; "
            f"{_fmt(sc['per_category'])}"
        )
    return {
        "model": model,
        "held": held,
        "held_plain": held_plain,
        "others": others,
        "train_s": train_s,
        "train_cpu_s": train_cpu,
    }


def _without_flip(model: SegNet) -> SegNet:
    """``model`` when it has no flip average, else a shallow copy (the same weights) that predicts without it."""
    if not model.config.flip_average:
        return model
    plain = copy.copy(model)
    plain.config = dataclasses.replace(model.config, flip_average=False)
    return plain


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="inference thread counts")
    ap.add_argument("--data", type=Path, default=None, help="a campus-small render (default: render one)")
    ap.add_argument("--session", default="EX", help="training session")
    ap.add_argument("--step", type=float, default=4.0, help="frame spacing of the render made without --data, m")
    ap.add_argument("--speed-only", action="store_true", help="inference frames/s of an untrained net only")
    ap.add_argument(
        "--malloc",
        choices=("kept", "glibc"),
        default="kept",
        help="freed heap memory kept mapped, as the s3g CLI runs (common.malloc), or glibc's own trimming",
    )
    ap.add_argument(
        "--lovasz-speed", action="store_true", help="only the Lovasz term's ms per batch against the float-sort form"
    )
    ap.add_argument("--recipe", choices=("demo", "best"), default="demo", help="segmenter settings (see above)")
    ap.add_argument("--full-size", action="store_true", help="demo recipe: model input at the label size, not half")
    ap.add_argument("--epochs", type=int, default=None, help="training epochs (default: the demo's)")
    ap.add_argument("--jitter", type=float, default=None, help="colour-jitter strength (default: the demo's)")
    ap.add_argument("--seed", type=int, default=0, help="training seed (the held-out score moves by about 0.02)")
    ap.add_argument("--frames", type=int, default=None, help="training frames, 0: all (default: the demo's)")
    ap.add_argument("--patch", type=float, default=None, help="training patch, a fraction of each side (recipe's)")
    ap.add_argument("--batch-size", type=int, default=None, help="training batch (default: the recipe's)")
    ap.add_argument("--lovasz", type=float, default=None, help="Lovasz term's weight (default: the recipe's)")
    ap.add_argument("--lovasz-stride", type=int, default=None, help="Lovasz pixel stride (default: the recipe's)")
    ap.add_argument("--lr", type=float, default=None, help="peak learning rate (default: the recipe's)")
    ap.add_argument(
        "--class-uniform", type=float, default=None, help="share of class-centred patches (default: the recipe's)"
    )
    ap.add_argument(
        "--train-threads", type=int, default=SEGMENTER_THREADS, help="training threads (default: the demo's)"
    )
    ap.add_argument(
        "--dilation",
        type=lambda t: tuple(int(v) for v in t.split(",")),
        default=None,
        help="decoder dilation D16,D8,D4,D2 (default: the config's segment_dilation; 1,1,1,1: none)",
    )
    ap.add_argument(
        "--channels",
        type=lambda t: tuple(int(v) for v in t.split(",")),
        default=None,
        help="channels of the stem and the encoder stages at 1/2, 1/4, 1/8, 1/16 (default: SegmenterConfig's)",
    )
    ap.add_argument(
        "--detail-channels", type=int, default=None, help="channels of the full-resolution branch (SegmenterConfig's)"
    )
    ap.add_argument(
        "--local-contrast",
        action="store_true",
        help="three more input channels, the 3x3 local standard deviation of each RGB channel (SegmenterConfig)",
    )
    ap.add_argument(
        "--jitter-fraction", type=float, default=None, help="share of colour-jittered patches (default: the recipe's)"
    )
    ap.add_argument(
        "--loss-sample",
        type=float,
        default=None,
        help="share of the output positions the losses read, every label edge among them (1: every pixel; "
        "default: the recipe's)",
    )
    args = ap.parse_args()
    tuned = args.malloc == "kept" and keep_freed_memory()  # as the s3g CLI does, before the first large allocation
    result: dict[str, float] = {}
    if args.lovasz_speed:
        ours, ref = bench_lovasz(SEGMENTER_THREADS)
        print(
            f"Lovasz term, forward + backward, 8 x 202x154 logits, stride 2, {SEGMENTER_THREADS} threads: "
            f"{ours:.1f} ms (radix sort of the bits, gradient without the sort) vs {ref:.1f} ms (float sort, "
            f"autograd through it): {ref / ours:.2f} times"
        )
        print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
        print(f"RESULT lovasz_ms={ours:.2f} lovasz_float_sort_ms={ref:.2f} lovasz_speedup={ref / ours:.3f}")
        return
    if args.speed_only:
        with torch.random.fork_rng():
            torch.manual_seed(0)
            mc = _model_config(
                ExperimentConfig(),
                args.full_size,
                args.recipe,
                args.dilation,
                args.local_contrast,
                args.channels,
                args.detail_channels,
            )[0]
            model = SegNet(mc).fused()
    else:
        with tempfile.TemporaryDirectory(prefix="bench-segment-") as tmp:
            data = args.data
            if data is None:
                t = time.perf_counter()
                data = render_dataset(Path(tmp), (_FRAME_HW[1], _FRAME_HW[0]), args.step)
                print(
                    f"rendered campus-small (seed 0, step {args.step:g} m) into {data} in "
                    f"{time.perf_counter() - t:.0f} s"
                )
            acc = bench_accuracy(
                data,
                args.session,
                args.train_threads,
                args.full_size,
                args.recipe,
                args.seed,
                args.frames,
                args.dilation,
                args.local_contrast,
                args.channels,
                args.detail_channels,
                epochs=args.epochs,
                jitter=args.jitter,
                patch=args.patch,
                batch_size=args.batch_size,
                lovasz=args.lovasz,
                lovasz_stride=args.lovasz_stride,
                lr=args.lr,
                class_uniform=args.class_uniform,
                jitter_fraction=args.jitter_fraction,
                loss_sample=args.loss_sample,
            )
        model = acc["model"]
        result["heldout_ex_miou7"] = acc["held"]["category_miou"]
        result["heldout_ex_miou19"] = acc["held"]["miou"]
        if acc["held_plain"] is not acc["held"]:
            result["heldout_ex_miou7_noflip"] = acc["held_plain"]["category_miou"]
        result["train_s"], result["train_cpu_s"] = acc["train_s"], acc["train_cpu_s"]
        for cat in ("pole", "traffic sign"):
            result[f"heldout_ex_{cat.replace(' ', '_')}"] = acc["held"]["per_category"][cat] or 0.0
        for s, sc in acc["others"].items():
            result[f"{s.lower()}_miou7"] = sc["category_miou"]
    plain = _without_flip(model)
    nets = [(model, "")] + ([] if plain is model else [(plain, "_noflip")])
    heap = "freed memory kept mapped, as the s3g CLI runs" if tuned else "malloc as the environment leaves it"
    for net, tag in nets:
        mc = net.config
        for th in args.threads:
            fps, faults = bench_inference(net, th, (1, 2, 4, 8))
            result[f"infer_fps_{th}threads{tag}"] = fps[1]
            result[f"infer_faults_per_frame_{th}threads{tag}"] = faults[1]
            for b in (2, 4, 8):
                result[f"infer_fps_{th}threads_batch{b}{tag}"] = fps[b]
            print(
                f"inference 308x404 frames, model input {mc.width}x{mc.height} (space-to-depth "
                f"{mc.space_to_depth}, flip average {mc.flip_average}, dilation {mc.dilation}, "
                f"channels {mc.channels}, detail channels {mc.detail_channels}, local contrast {mc.local_contrast}), "
                f"{th} thread(s), "
                f"{heap}: {fps[1]:6.1f} frames/s one at a time; in batches of 2, 4, 8: "
                + ", ".join(f"{fps[b]:.1f} ({fps[b] / fps[1]:.2f} times)" for b in (2, 4, 8))
                + "; page faults per frame "
                + ", ".join(f"{faults[b]:.0f}" for b in (1, 2, 4, 8))
            )
        print(
            f"  apply, eval and the demo run {frames_per_pass(net)} frame(s) "
            f"per forward pass (PREDICT_BATCH {PREDICT_BATCH} images, mirror images included)"
        )
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("RESULT " + " ".join(f"{k}={v:.4f}" for k, v in result.items()))


if __name__ == "__main__":
    main()
