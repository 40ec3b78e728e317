"""``s3g train``: train the GCN place classifier (or fit a kNN / NBNN map) on one session.

Example::

    s3g train --data DATA --session EX --out models/ex-brs --features brs --edges
    s3g train --data DATA --session EX --out models/ex-knn --method knn --k 5
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import asdict

import torch

from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.gcn import FEATURE_MODES, MAX_HIDDEN_CHANNELS, MAX_LAYERS, GCNConfig
from s3g.graph_dataset import build_graph_dataset
from s3g.places import MAX_GRID_CELLS, PlaceGrid
from s3g.training import TrainConfig, save_model, train_gcn

__all__ = ["add_parser", "run"]

_TC = TrainConfig()
#: Upper limit of --epochs, --batch-size, --patience and --k.
MAX_EPOCHS = 1_000_000


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("train", help="train the GCN place classifier on one session")
    p.add_argument("--data", required=True, help="dataset root (NCLT layout)")
    p.add_argument("--session", required=True, help="training session name")
    p.add_argument("--out", required=True, help="model folder to write (model.pt + config.json)")
    p.add_argument(
        "--method",
        choices=("gcn", "knn", "nbnn"),
        default="gcn",
        help="gcn (default), or a baseline: knn over code histograms, nbnn over node features",
    )
    p.add_argument("--k", type=int, default=5, help="kNN: neighbours that vote (default 5)")
    p.add_argument("--features", choices=FEATURE_MODES, default="brs", help="node features (default brs)")
    p.add_argument(
        "--edges",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="edge-aware GCN conditioned on the 3-bit edge codes (default: nodes only)",
    )
    p.add_argument("--no-merge", dest="merge", action="store_false", help="build graphs without region merging")
    p.add_argument("--labels-root", default=None, help="label folder mirroring images/ (real NCLT)")
    p.add_argument("--cache-dir", default=None, help="graph cache folder (default DATA/cache/graphs)")
    p.add_argument(
        "--grid",
        type=int,
        nargs=2,
        default=(10, 10),
        metavar=("NX", "NY"),
        help="place grid cells along x (north) and y (east) (default: 10 10)",
    )
    p.add_argument("--seed", type=int, default=0, help="root seed of torch and the data split")
    p.add_argument("--epochs", type=int, default=_TC.epochs, help="maximum epochs (early stopping may end sooner)")
    p.add_argument("--layers", type=int, default=2, help="GCN layers")
    p.add_argument("--hidden", type=int, default=64, help="GCN hidden channels")
    p.add_argument("--bases", type=int, default=None, help="basis count for edge weights (default: full)")
    p.add_argument("--batch-size", type=int, default=_TC.batch_size, help="graphs per training batch")
    p.add_argument("--lr", type=float, default=_TC.lr, help="Adam learning rate")
    p.add_argument("--patience", type=int, default=_TC.patience, help="epochs without held-out gain before stopping")
    p.add_argument("--threads", type=int, default=0, help="torch CPU threads (default: torch's choice)")
    p.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    tops = {"layers": MAX_LAYERS, "hidden": MAX_HIDDEN_CHANNELS, "epochs": MAX_EPOCHS, "batch_size": MAX_EPOCHS}
    for name in ("epochs", "layers", "hidden", "batch_size", "patience", "k"):
        if not 1 <= getattr(args, name) <= tops.get(name, MAX_EPOCHS):
            raise ValueError(
                f"--{name.replace('_', '-')} must be in 1..{tops.get(name, MAX_EPOCHS)}, got {getattr(args, name)}"
            )
    if min(args.grid) < 1 or args.grid[0] * args.grid[1] > MAX_GRID_CELLS:
        raise ValueError(
            f"--grid: expected NX NY >= 1 with NX * NY <= {MAX_GRID_CELLS}, got {args.grid[0]} {args.grid[1]}"
        )
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)  # the one global seed; train_gcn also uses its own generator
    ds = build_graph_dataset(
        args.data,
        args.session,
        merge=args.merge,
        labels_root=args.labels_root,
        cache_dir=args.cache_dir,
        progress=args.progress,
    )
    grid = PlaceGrid.from_poses(ds.poses[:, :2], nx=args.grid[0], ny=args.grid[1])
    labels = ds.labels(grid)
    visited = int(len(set(labels.tolist())))
    base = {
        "merge": args.merge,
        "seed": args.seed,
        "train": {"data": str(args.data), "session": args.session, "frames": len(ds), "visited_classes": visited},
    }
    if args.method != "gcn":
        if args.method == "knn":
            clf = KNNClassifier.fit(ds.items, labels, grid.num_classes, k=args.k)
        else:
            clf = NBNNClassifier.fit(ds.items, labels, grid.num_classes, features=args.features)
        out = save_model(args.out, clf, grid, base)
        print(
            f"fitted {args.method} map on {args.session}: {len(ds)} frames, {visited}/{grid.num_classes} "
            f"classes visited -> {out}"
        )
        return 0
    mc = GCNConfig(
        features=args.features,
        edges=args.edges,
        num_classes=grid.num_classes,
        num_layers=args.layers,
        hidden_channels=args.hidden,
        num_bases=args.bases,
    )
    tc = TrainConfig(epochs=args.epochs, batch_size=args.batch_size, lr=args.lr, patience=args.patience)
    res = train_gcn(ds.items, labels, mc, tc, seed=args.seed, progress=args.progress)
    last = res.history[res.best_epoch - 1]
    extra = {
        **base,
        "hyperparameters": asdict(tc),
        "result": {"best_epoch": res.best_epoch, "epochs_run": len(res.history), **last},
    }
    out = save_model(args.out, res.classifier, grid, extra)
    print(
        f"trained {args.features}{'+edges' if args.edges else ''} on {args.session}: {len(ds)} frames, "
        f"{visited}/{grid.num_classes} classes visited; best epoch {res.best_epoch}/"
        f"{len(res.history)}, train acc {last['train_acc']:.3f}, val acc {last['val_acc']:.3f} -> {out}",
        file=sys.stdout,
    )
    return 0
