"""``s3g classify``: run a trained model over a session; top-1/top-5 and a predictions CSV.

Example::

    s3g classify --model models/ex-brs --data DATA --session WI --out wi.csv
"""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

import numpy as np
import torch

from common.files import atomic_write_text
from s3g.classifier import true_class_rank
from s3g.graph_dataset import build_graph_dataset
from s3g.training import load_model

__all__ = ["add_parser", "run", "CSV_COLUMNS"]

CSV_COLUMNS = ("utime", "x", "y", "true_class", "pred_class", "true_rank", "p_true", "p_pred")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("classify", help="classify a session's frames with a trained model")
    p.add_argument("--model", required=True, help="model folder written by `s3g train`")
    p.add_argument("--data", required=True, help="dataset root (NCLT layout)")
    p.add_argument("--session", required=True, action="append", help="session to classify (repeat for several)")
    p.add_argument("--out", default=None, help="predictions CSV (one session) or folder (several)")
    p.add_argument("--labels-root", default=None, help="label folder mirroring images/ (default: DATA/labels)")
    p.add_argument("--cache-dir", default=None, help="graph cache folder (default: DATA/cache/graphs)")
    p.add_argument("--batch-size", type=int, default=1024, help="graphs per inference batch")
    p.add_argument("--threads", type=int, default=0, help="torch CPU threads (default: torch's choice)")
    p.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    p.set_defaults(func=run)


def _write_csv(path: Path, rows: list[tuple]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue(), encoding="ascii")


def run(args: argparse.Namespace) -> int:
    if args.batch_size < 1:
        raise ValueError(f"--batch-size must be >= 1, got {args.batch_size}")
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    clf, grid, cfg = load_model(args.model)
    merge = cfg.get("merge", True)
    for session in args.session:
        ds = build_graph_dataset(
            args.data,
            session,
            merge=merge,
            labels_root=args.labels_root,
            cache_dir=args.cache_dir,
            progress=args.progress,
        )
        labels = ds.labels(grid)
        items = list(ds.items)
        scores = np.concatenate(
            [clf.predict_scores(items[a : a + args.batch_size]) for a in range(0, len(items), args.batch_size)]
            + [np.zeros((0, clf.num_classes), np.float32)]
        )
        ranks = true_class_rank(scores, labels) if len(items) else np.zeros(0, np.int64)
        top1 = float(np.mean(ranks <= 1)) if len(items) else 0.0
        top5 = float(np.mean(ranks <= 5)) if len(items) else 0.0
        print(f"{session}: {len(items)} frames, top-1 {top1:.3f}, top-5 {top5:.3f} ({cfg['method']})")
        if args.out is not None:
            out = Path(args.out)
            if len(args.session) > 1:
                out = out / f"predictions_{session}.csv"
            pred = scores.argmax(axis=1) if len(items) else np.zeros(0, np.int64)
            poses = ds.poses
            rows = [
                (
                    int(ds.items[i].utime),
                    f"{poses[i, 0]:.3f}",
                    f"{poses[i, 1]:.3f}",
                    int(labels[i]),
                    int(pred[i]),
                    int(ranks[i]),
                    f"{scores[i, labels[i]]:.6g}",
                    f"{scores[i, pred[i]]:.6g}",
                )
                for i in range(len(items))
            ]
            _write_csv(out, rows)
            print(f"predictions -> {out}")
    return 0
