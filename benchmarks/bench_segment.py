"""Speed of the learned segmenter on CPU: inference frames/s and training time.

Run: ``.venv/bin/python benchmarks/bench_segment.py [--threads 1 2] [--data DATA --session EX]``

Inference is the whole per-frame path of ``s3g segment apply``: a 308x404 (WxH) RGB
frame resized to the model's input size, the forward pass, logits resized to
308x404, argmax. It is timed for the default input size (154x202) and for full
resolution. Training is timed on a session of a render when ``--data`` is given
(e.g. ``s3g render --world W --sessions EX --out DATA --size 154x202 --step 4``),
otherwise on random frames of the same shape; the figures do not depend on content.
Prints figures, asserts nothing.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from s3g.segment_train import SegTrainConfig, load_training_frames, train_segnet
from s3g.segmenter import SegmenterConfig, SegNet, predict_train_ids


def bench_inference(size: tuple[int, int], threads: int, frames: int = 40) -> float:
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    model = SegNet(SegmenterConfig(width=size[0], height=size[1])).eval()
    rgb = np.random.default_rng(0).integers(0, 256, (404, 308, 3), dtype=np.uint8)
    for _ in range(3):
        predict_train_ids(model, rgb)
    t = time.perf_counter()
    for _ in range(frames):
        predict_train_ids(model, rgb)
    return frames / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--data", default=None, help="a rendered dataset root to train on")
    ap.add_argument("--session", default="EX")
    ap.add_argument("--frames", type=int, default=120, help="random training frames when --data is not given")
    ap.add_argument("--epochs", type=int, default=2)
    args = ap.parse_args()
    for size in ((154, 202), (308, 404)):
        for th in args.threads:
            fps = bench_inference(size, th)
            print(f"inference 308x404 frames, model input {size[0]}x{size[1]}, {th} thread(s): {fps:6.1f} frames/s")
    mc = SegmenterConfig()
    if args.data:
        images, labels = load_training_frames(args.data, args.session, mc, progress=False)
        what = f"{args.data} {args.session}"
    else:
        rng = np.random.default_rng(0)
        images = rng.integers(0, 256, (args.frames, mc.height, mc.width, 3), dtype=np.uint8)
        labels = rng.integers(0, 19, (args.frames, mc.height, mc.width), dtype=np.uint8)
        what = "random frames"
    for th in args.threads:
        torch.set_num_threads(th)
        t = time.perf_counter()
        train_segnet(images, labels, mc, SegTrainConfig(epochs=args.epochs), seed=0, progress=False)
        dt = (time.perf_counter() - t) / args.epochs
        print(
            f"training on {len(images)} {what} at {mc.width}x{mc.height}, {th} thread(s): {dt:5.1f} s/epoch "
            f"({dt * SegTrainConfig().epochs / 60:.1f} min for the default {SegTrainConfig().epochs} epochs)"
        )


if __name__ == "__main__":
    main()
