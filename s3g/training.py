"""Training, saving and loading the GCN place classifier.

Validation split (:func:`split_holdout`): consecutive frames see nearly the
same scene, so a random or every-k-th split would leak near-duplicates into the
held-out set. A few long contiguous blocks would instead remove whole places
from training (a short synthetic route spends only a handful of frames per
grid cell). So, per class, the frames of that class (in time order) give up one
contiguous run from their middle, ``fraction`` of them; ``gap`` frames next to
a held-out frame in time are used for neither part. Classes with fewer than
``min_frames`` frames stay wholly in training, so every visited class is
trained on.

Training: Adam, cross-entropy over non-empty graphs, mini-batches shuffled by a
``torch.Generator`` seeded from ``seed`` (which also initializes the weights);
after each epoch the held-out top-1 accuracy (ties: lower loss) picks the best
weights, and training stops after ``patience`` epochs without improvement.

A model folder holds ``model.pt`` (``torch.save`` of the state dict, loaded
with ``weights_only=True``; for the kNN/NBNN baselines ``map.npz``, loaded
without pickle) and ``config.json`` (features, edges, merge,
classes, grid, hyperparameters, seed, versions, training stats and the
SHA-256 of ``model.pt``). Both are written atomically.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from common.files import atomic_write_bytes, atomic_write_json
from common.progress import progress_bar as tqdm  # the one bar helper: sparse off a terminal, --quiet
from s3g.baselines import KNNClassifier, NBNNClassifier
from s3g.classifier import as_observations
from s3g.errors import ModelError
from s3g.file_checks import loads_finite, reject_non_finite, reject_unknown
from s3g.gcn import GCN, GCNClassifier, GCNConfig, collate
from s3g.places import PlaceGrid

__all__ = ["TrainConfig", "TrainResult", "split_holdout", "train_gcn", "save_model", "load_model", "MODEL_FORMAT"]

MODEL_FORMAT = 1
WEIGHTS_NAME, MAP_NAME, CONFIG_NAME = "model.pt", "map.npz", "config.json"
_BASELINES = {"knn": KNNClassifier, "nbnn": NBNNClassifier}
#: Top-level keys of ``config.json``: those :func:`save_model` writes, then the ``extra`` keys it accepts.
_CONFIG_KEYS = frozenset({"format", "method", "model", "grid", "weights_file", "weights_sha256", "versions"})
EXTRA_KEYS = frozenset({"merge", "seed", "train", "hyperparameters", "result", "best_epoch", "history", "default_env"})
_CORRUPT = "; the model is corrupt, train it again"
_PARAM_KEYS = {
    "gcn": set(GCNConfig.__dataclass_fields__),
    "knn": {"num_classes", "k"},
    "nbnn": {"features", "num_classes", "temperature"},
}


@dataclass(frozen=True)
class TrainConfig:
    """Optimizer and schedule. ``epochs`` is the maximum; early stopping may end sooner.

    Defaults were picked by a small lr/patience sweep on a synthetic EX session,
    scored cross-season on WI and SP (``s3g train --lr --patience``, then
    ``s3g classify``): a lower lr with shorter patience stopped before the model fit
    its training session; these defaults fit it and scored best cross-season.
    """

    epochs: int = 200
    batch_size: int = 64
    lr: float = 5e-3
    weight_decay: float = 0.0
    patience: int = 20
    val_fraction: float = 0.2
    val_gap: int = 2
    val_min_frames: int = 5

    def __post_init__(self) -> None:
        for name in ("epochs", "batch_size", "patience", "val_min_frames"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"TrainConfig.{name}: must be >= 1, got {getattr(self, name)}")
        if self.lr <= 0 or self.weight_decay < 0 or self.val_gap < 0 or not 0 <= self.val_fraction < 1:
            raise ValueError(
                f"TrainConfig: need lr > 0, weight_decay >= 0, val_gap >= 0, 0 <= val_fraction < 1; got {self}"
            )


@dataclass(frozen=True)
class TrainResult:
    """A trained model and its history.

    Attributes:
        classifier: the best model (by held-out accuracy), in eval mode.
        best_epoch: 1-based epoch of the kept weights.
        history: per epoch dicts with train_loss, train_acc, val_loss, val_acc.
    """

    classifier: GCNClassifier
    best_epoch: int
    history: tuple[dict, ...]


def split_holdout(
    labels: np.ndarray, fraction: float = 0.2, gap: int = 2, min_frames: int = 5
) -> tuple[np.ndarray, np.ndarray]:
    """Indices ``(train, val)`` of time-ordered frames with these labels.

    Args:
        labels: (N,) int classes of the frames, in time order.
        fraction: share of each class's frames held out, as one contiguous run
            (in the class's own time order) centred in the middle.
        gap: frames within ``gap`` (in time) of a held-out frame join neither part.
        min_frames: classes with fewer frames are not held out at all.
    """
    labels = np.asarray(labels, dtype=np.int64)
    n = labels.size
    val = np.zeros(n, dtype=bool)
    for c in np.unique(labels):  # one pass per class, not per frame
        idx = np.flatnonzero(labels == c)
        m = int(round(fraction * idx.size))
        if idx.size < min_frames or m < 1:
            continue
        a = (idx.size - m) // 2
        val[idx[a : a + m]] = True
    near = np.zeros(n, dtype=bool)
    for s in range(1, gap + 1):
        near[:-s] |= val[s:]
        near[s:] |= val[:-s]
    return np.flatnonzero(~val & ~near), np.flatnonzero(val)


def _evaluate(model: GCN, gb, y: torch.Tensor) -> tuple[float, float]:
    with torch.inference_mode():
        logits = model(gb)
    keep = gb.num_nodes > 0
    if not bool(keep.any()):
        return float("nan"), 0.0
    loss = torch.nn.functional.cross_entropy(logits[keep], y[keep]).item()
    return loss, float((logits.argmax(1) == y).float().mean())


def train_gcn(
    items: Sequence,
    labels: np.ndarray,
    model_config: GCNConfig,
    train_config: TrainConfig = TrainConfig(),
    *,
    seed: int,
    val_items: Sequence | None = None,
    val_labels: np.ndarray | None = None,
    progress: bool = True,
) -> TrainResult:
    """Train a GCN on observations with place labels.

    Args:
        items: N observations (see :mod:`s3g.classifier`), in time order.
        labels: (N,) int64 classes in ``0..model_config.num_classes-1``.
        model_config: architecture.
        train_config: optimizer, schedule and validation split.
        seed: seeds weight init and shuffling (a private ``torch.Generator``;
            the global torch RNG is untouched).
        val_items, val_labels: an explicit held-out set; default: :func:`split_holdout`.
        progress: tqdm bar over epochs with loss and accuracy.
    """
    labels = np.asarray(labels, dtype=np.int64)
    if labels.shape != (len(items),):
        raise ValueError(f"train_gcn: {len(items)} items but labels of shape {labels.shape}")
    if len(items) == 0:
        raise ValueError("train_gcn: no training items")
    if labels.min() < 0 or labels.max() >= model_config.num_classes:
        raise ValueError(f"train_gcn: labels outside 0..{model_config.num_classes - 1}")
    tc = train_config
    if val_items is None:
        tr, va = split_holdout(labels, tc.val_fraction, tc.val_gap, tc.val_min_frames)
        val_items, val_labels = [items[i] for i in va], labels[va]
        items, labels = [items[i] for i in tr], labels[tr]
    gen = torch.Generator().manual_seed(int(seed))
    model = GCN(model_config, generator=gen)
    model.set_prior(labels)
    feats = model_config.features
    items = as_observations(items)
    sizes = np.array([3 if feats == "grid" else o.graph.num_nodes for o in items], dtype=np.int64)
    nonempty = np.flatnonzero(sizes > 0)
    if nonempty.size == 0:
        raise ValueError("train_gcn: every training graph is empty")
    y_all = torch.from_numpy(labels)
    val_gb = collate(val_items, feats, model_config.edges) if len(val_items) else None
    val_y = torch.from_numpy(np.asarray([] if val_labels is None else val_labels, dtype=np.int64))
    if val_y.shape[0] != len(val_items):
        raise ValueError(f"train_gcn: {len(val_items)} validation items but {val_y.shape[0]} labels")
    opt = torch.optim.Adam(model.parameters(), lr=tc.lr, weight_decay=tc.weight_decay)
    best_key = None
    best_state, best_epoch, history, stale = None, 0, [], 0
    bar = tqdm(range(1, tc.epochs + 1), desc="train", unit="ep", disable=not progress, leave=False)
    for epoch in bar:
        model.train()
        order = nonempty[torch.randperm(nonempty.size, generator=gen).numpy()]
        tot_loss, tot_ok = 0.0, 0
        for a in range(0, order.size, tc.batch_size):
            sel = order[a : a + tc.batch_size]
            gb = collate([items[i] for i in sel], feats, model_config.edges)
            y = y_all[sel]
            logits = model(gb)
            loss = torch.nn.functional.cross_entropy(logits, y)
            opt.zero_grad()
            loss.backward()
            opt.step()
            tot_loss += loss.item() * sel.size
            tot_ok += int((logits.argmax(1) == y).sum())
        model.eval()
        rec = {"epoch": epoch, "train_loss": tot_loss / order.size, "train_acc": tot_ok / order.size}
        if val_gb is not None:
            rec["val_loss"], rec["val_acc"] = _evaluate(model, val_gb, val_y)
            key = (rec["val_acc"], -rec["val_loss"] if np.isfinite(rec["val_loss"]) else 0.0)
        else:  # no held-out data: keep the last epoch
            rec["val_loss"], rec["val_acc"] = float("nan"), float("nan")
            key = (float(epoch), 0.0)
        history.append(rec)
        if best_key is None or key > best_key:
            best_key = key
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
            best_epoch, stale = epoch, 0
        else:
            stale += 1
        bar.set_postfix(loss=f"{rec['train_loss']:.3f}", acc=f"{rec['train_acc']:.3f}", val=f"{rec['val_acc']:.3f}")
        if stale >= tc.patience:
            break
    model.load_state_dict(best_state)
    return TrainResult(GCNClassifier(model), best_epoch, tuple(history))


def _package_version() -> str | None:
    try:
        return importlib.metadata.version("s3g-testbed")
    except importlib.metadata.PackageNotFoundError:
        return None


def _json_safe(v):
    """NaN/inf -> None (strict JSON), numpy scalars -> Python, recursively."""
    if isinstance(v, dict):
        return {str(k): _json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_safe(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return float(v) if np.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def save_model(out_dir: str | Path, classifier, grid: PlaceGrid, extra: dict | None = None) -> Path:
    """Write a model folder into ``out_dir`` (created), atomically.

    A GCN writes ``model.pt`` (state dict); a kNN or NBNN baseline writes
    ``map.npz`` (its map arrays). Both write ``config.json``.

    Args:
        out_dir: model folder.
        classifier: a :class:`~s3g.gcn.GCNClassifier`, :class:`~s3g.baselines.KNNClassifier`
            or :class:`~s3g.baselines.NBNNClassifier`.
        grid: the place grid that defines its classes.
        extra: more JSON-ready config (merge, hyperparameters, seed, stats...).
    """
    unknown = sorted(set(extra or {}) - EXTRA_KEYS)
    if unknown:
        raise ValueError(f"save_model: extra: {unknown[0]}: unknown key (expected one of {sorted(EXTRA_KEYS)})")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    if isinstance(classifier, GCNClassifier):
        torch.save(classifier.model.state_dict(), buf)
        method, name, params = "gcn", WEIGHTS_NAME, classifier.model.config.to_dict()
    elif getattr(classifier, "method", None) in _BASELINES:
        np.savez(buf, **classifier.state_arrays())
        method, name, params = classifier.method, MAP_NAME, classifier.params()
    else:
        raise TypeError(f"save_model: cannot save a {type(classifier).__name__}")
    data = buf.getvalue()
    cfg = {
        "format": MODEL_FORMAT,
        "method": method,
        "model": params,
        "grid": grid.to_dict(),
        "weights_file": name,
        "weights_sha256": hashlib.sha256(data).hexdigest(),
        "versions": {"torch": torch.__version__, "numpy": np.__version__, "s3g": _package_version()},
        **(extra or {}),
    }
    atomic_write_bytes(out / name, data)
    atomic_write_json(out / CONFIG_NAME, _json_safe(cfg))
    return out


def load_model(model_dir: str | Path) -> tuple[GCNClassifier | KNNClassifier | NBNNClassifier, PlaceGrid, dict]:
    """Load a folder written by :func:`save_model`: ``(classifier, grid, config)``.

    Raises:
        ModelError: missing files, unreadable JSON or weights, a format or
            checksum mismatch, or weights that do not fit the config.
    """
    d = Path(model_dir)
    cfg_path = d / CONFIG_NAME
    if not cfg_path.is_file():
        raise ModelError(f"{cfg_path}: model file not found")
    try:
        cfg = loads_finite(cfg_path.read_text())
        method, params = cfg["method"], cfg["model"]
        if not isinstance(params, dict) or not isinstance(cfg.get("grid", {}), dict):
            raise TypeError("model and grid must be objects")
    except (json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError, ValueError) as exc:
        raise ModelError(f"{cfg_path}: invalid model config ({type(exc).__name__}: {exc})") from None
    reject_unknown(cfg, _CONFIG_KEYS | EXTRA_KEYS, cfg_path)
    reject_unknown(params, _PARAM_KEYS.get(method, params), cfg_path, "model.")
    reject_unknown(cfg.get("grid", {}), PlaceGrid.__dataclass_fields__, cfg_path, "grid.")
    try:
        mc = GCNConfig(**params) if method == "gcn" else None
    except (TypeError, ValueError) as exc:
        raise ModelError(f"{cfg_path}: invalid model config ({type(exc).__name__}: {exc})") from None
    if cfg.get("format") != MODEL_FORMAT or method not in ("gcn", *_BASELINES):
        raise ModelError(
            f"{cfg_path}: format {cfg.get('format')!r} method {method!r}; expected {MODEL_FORMAT}, gcn|knn|nbnn"
        )
    grid = PlaceGrid.from_dict(cfg.get("grid", {}))
    w_path = d / (WEIGHTS_NAME if method == "gcn" else MAP_NAME)
    if not w_path.is_file():
        raise ModelError(f"{w_path}: model file not found")
    data = w_path.read_bytes()
    if "weights_sha256" in cfg and hashlib.sha256(data).hexdigest() != cfg["weights_sha256"]:
        raise ModelError(f"{w_path}: checksum does not match {cfg_path} (corrupt or from another model)")
    if method != "gcn":
        try:
            with np.load(io.BytesIO(data), allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
            reject_non_finite(arrays, w_path, what=_CORRUPT)
            clf = _BASELINES[method].from_state(params, arrays)
        except ModelError:
            raise
        except (OSError, KeyError, TypeError, ValueError) as exc:
            raise ModelError(f"{w_path}: map does not load or fit {cfg_path} ({type(exc).__name__}: {exc})") from None
    else:
        try:
            state = torch.load(io.BytesIO(data), weights_only=True)
        except Exception as exc:  # torch raises many types for corrupt pickles/zips
            raise ModelError(f"{w_path}: unreadable weights ({type(exc).__name__}: {str(exc)[:120]})") from None
        reject_non_finite(state if isinstance(state, dict) else {}, w_path, what=_CORRUPT)
        model = GCN(mc, generator=torch.Generator())  # init is overwritten; keep the global RNG untouched
        try:
            model.load_state_dict(state, strict=True)
        except (RuntimeError, TypeError, AttributeError) as exc:
            msg = str(exc).replace("\n", " ")[:200]
            raise ModelError(f"{w_path}: weights do not match config {cfg_path} ({msg})") from None
        clf = GCNClassifier(model)
    if grid.num_classes != clf.num_classes:
        raise ModelError(f"{cfg_path}: grid has {grid.num_classes} cells but the model has {clf.num_classes} classes")
    return clf, grid, cfg
