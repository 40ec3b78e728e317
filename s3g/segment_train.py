"""Training the :class:`~s3g.segmenter.SegNet` on a session's RGB frames and ground-truth trainIds.

Frames and labels are resized once to the model's input size (RGB with area
averaging, labels by an area-weighted vote, :func:`resize_labels`). Validation: the
middle ``val_fraction`` of the session's frames, in time order, one contiguous block
(neighbouring frames see nearly the same scene, so an interleaved split would leak
near-duplicates), with ``val_gap`` frames on each side used for neither part.

Augmentation, drawn from a numpy Generator keyed ``("segment", "augment")`` under the
seed: a random patch (``patch`` times each side of the frame, showing a window of a share
``crop_min``..1 of the patch's sides resized to it: a zoom; patches make an epoch cheaper
while the logits stay at full resolution; with probability ``class_uniform`` the window is
centred on a pixel of a class drawn uniformly among the frame's classes, so that poles and
signs are seen as often as sky: class-uniform sampling), a horizontal flip, and, on a share
``jitter_fraction`` of the patches, colour jitter (brightness, contrast, saturation, and
per-channel gains that shift hue and white balance; the other patches keep the rendered
colours, from which the thin classes are learned faster). Weights are initialised from
the torch RNG seeded with the seed inside a forked RNG state, so the caller's RNG is
untouched; batches are shuffled by the same numpy Generator. On CPU with deterministic algorithms the same
seed and thread count give identical weights.

Loss: cross-entropy over the 19 trainIds, void (255) ignored, class-weighted by default
(``class_weights``, see :func:`s3g.segment_loss.class_weights`: ``"inverse-sqrt-freq"`` gives class
``c`` of pixel share ``f_c`` among the training frames' non-void pixels the weight
``f_c ** -0.5 / sum_k sqrt(f_k)``, clipped to ``weight_clip``, so the pixel-weighted
mean weight is 1 before clipping; absent classes weigh 1); with ``hard_fraction`` < 1,
plus the same loss averaged over the hardest ``hard_fraction`` of the pixels (hard-pixel
mining: thin classes and boundaries, which the easy sky and road pixels would otherwise
drown); with ``lovasz`` > 0, plus that weight times the Lovasz-softmax loss over the 7
S2G categories (:func:`s3g.segment_loss.lovasz_categories`, on one pixel of each ``lovasz_stride`` square: a
surrogate of one minus the batch's 7-category IoU, the metric the segmenter is scored on; it
lifts the thin classes, which the per-pixel loss trades for the large ones). Adam, one-cycle learning-rate
schedule; the weights of the last epoch are kept (the record holds every epoch's loss
and held-out mIoU).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import cv2
import numpy as np
import torch
import torch.utils.deterministic

from common.progress import progress_bar
from common.seeds import factor_rng
from s3g.datasets import load_session
from s3g.errors import DatasetError
from s3g.label_io import read_label_png
from s3g.labels import VOID
from s3g.segment_eval import confusion, iou_scores, read_rgb
from s3g.segment_loss import CLASS_WEIGHTS, class_weights, lovasz_categories, lovasz_rows, row_loss
from s3g.segment_loss import pixel_loss as _loss
from s3g.segment_sample import sampled_rows
from s3g.segmenter import SegmenterConfig, SegNet, predict_train_ids

__all__ = [
    "CLASS_WEIGHTS",
    "SegTrainConfig",
    "class_weights",
    "load_training_frames",
    "resize_labels",
    "augment",
    "class_row_counts",
    "split_frames",
    "evenly_spaced",
    "train_segnet",
    "lovasz_categories",
]


@dataclass(frozen=True)
class SegTrainConfig:
    """Optimizer, schedule, validation split and augmentation strength.

    ``val_every``: the held-out block is scored every ``val_every`` epochs and after the last
    (scoring does not touch the weights or the random streams, so the trained net is the same for
    any value; scoring every epoch took as long as the training steps of the folded net).
    ``loss_sample`` < 1: the net's per-position tail, its head and both losses read that share of its output
    positions, every label edge among them (:mod:`s3g.segment_sample`; the positions are drawn by the augmentation
    Generator), the Lovasz term one row in ``lovasz_stride ** 2`` of them (at fold 2 and stride 2, each position's
    first pixel); 1: every pixel, as before the field.
    """

    epochs: int = 30
    batch_size: int = 8
    lr: float = 1e-2
    weight_decay: float = 1e-4
    val_fraction: float = 0.15
    val_gap: int = 2
    crop_min: float = 1.0
    patch: float = 0.5
    jitter: float = 0.3
    jitter_fraction: float = 0.5
    class_weights: str = "inverse-sqrt-freq"
    weight_clip: float = 30.0
    hard_fraction: float = 1.0
    class_uniform: float = 0.8
    lovasz: float = 0.0
    lovasz_stride: int = 1
    val_every: int = 10
    loss_sample: float = 1.0

    def __post_init__(self) -> None:
        for name, top in (("lovasz_stride", 8), ("val_every", 1000)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= top:
                raise ValueError(f"SegTrainConfig.{name}: expected an integer in 1..{top}, got {v!r}")
        if int(self.epochs) < 1 or int(self.batch_size) < 1 or self.val_gap < 0:
            raise ValueError(f"SegTrainConfig: need epochs >= 1, batch_size >= 1, val_gap >= 0; got {self}")
        if not (self.lr > 0 and self.weight_decay >= 0 and 0 <= self.val_fraction < 1):
            raise ValueError(f"SegTrainConfig: need lr > 0, weight_decay >= 0, 0 <= val_fraction < 1; got {self}")
        if not (
            0 < self.crop_min <= 1 and 0 < self.patch <= 1 and 0 <= self.jitter < 1 and 0 < self.hard_fraction <= 1
        ):
            raise ValueError(
                f"SegTrainConfig: need 0 < crop_min, patch, hard_fraction <= 1 and 0 <= jitter < 1; got {self}"
            )
        if not (0 <= self.class_uniform <= 1 and 0 <= self.jitter_fraction <= 1 and self.lovasz >= 0):
            raise ValueError(f"SegTrainConfig: need 0 <= class_uniform, jitter_fraction <= 1, lovasz >= 0; got {self}")
        if isinstance(self.loss_sample, bool) or not 0 < self.loss_sample <= 1:
            raise ValueError(f"SegTrainConfig.loss_sample: expected a share in (0, 1], got {self.loss_sample!r}")
        if self.class_weights not in CLASS_WEIGHTS or not self.weight_clip >= 1:
            raise ValueError(
                f"SegTrainConfig: class_weights must be one of {CLASS_WEIGHTS} and weight_clip >= 1; got {self}"
            )


def load_training_frames(
    root, session: str, config: SegmenterConfig, *, labels_root=None, frames: int = 0, progress: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """A session's frames at the model's input size: ``(N, h, w, 3)`` uint8 RGB and ``(N, h, w)`` uint8 trainIds.

    ``frames`` > 0 reads only the :func:`evenly_spaced` ``frames`` of the session's frames (the arrays that
    loading every frame and indexing with ``evenly_spaced(N, frames)`` gives); 0 reads them all.

    Raises:
        DatasetError: the session is missing, or a labelled frame has no RGB image.
        ValueError: ``frames`` < 0.
    """
    _check_count("load_training_frames: frames", frames)
    data = load_session(root, session, labels_root=labels_root, require_images=True)
    chosen = [data.frames[int(i)] for i in evenly_spaced(len(data), frames)]
    size = (config.width, config.height)
    images = np.empty((len(chosen), config.height, config.width, 3), dtype=np.uint8)
    labels = np.empty((len(chosen), config.height, config.width), dtype=np.uint8)
    bar = progress_bar(chosen, desc=f"load {session}", unit="frame", disable=not progress, leave=False)
    for i, f in enumerate(bar):
        images[i] = cv2.resize(read_rgb(f.image_path), size, interpolation=cv2.INTER_AREA)
        labels[i] = resize_labels(read_label_png(f.label_path), size)
    return images, labels


def resize_labels(train_ids: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(H, W) uint8 labels -> ``size`` (width, height): each output pixel takes the label covering most of its area.

    The area-weighted vote keeps the labels on the grid of the RGB's area-averaged resize
    (output pixel ``j`` centred on input ``(j + 0.5) * H / h - 0.5``); nearest-neighbour
    sampling would pick input ``floor(j * H / h)``, half an input pixel off at scale 1/2.
    Ties go to the lower label (void, 255, is one of the labels).

    Example:
        >>> resize_labels(np.array([[1, 1, 2, 2], [1, 3, 2, 2]], np.uint8), (2, 1)).tolist()
        [[1, 2]]
    """
    w, h = size
    if train_ids.shape == (h, w):
        return train_ids.copy()
    values = np.unique(train_ids)
    votes = np.stack(
        [cv2.resize((train_ids == v).astype(np.float32), size, interpolation=cv2.INTER_AREA) for v in values], -1
    )
    return values[votes.reshape(h, w, -1).argmax(-1)].astype(np.uint8)


def augment(
    rgb: np.ndarray,
    train_ids: np.ndarray,
    rng: np.random.Generator,
    config: SegTrainConfig = SegTrainConfig(),
    row_counts: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """One random crop, flip and colour jitter of a frame; the labels follow the geometry exactly.

    The output is a patch of ``patch`` times each side of the frame; it shows a random
    window of ``s`` times the patch's sides, ``s`` uniform in ``crop_min``..1, resized
    to the patch (a zoom of 1 to ``1 / crop_min``).

    Args:
        rgb: (H, W, 3) uint8.
        train_ids: (H, W) uint8.
        rng: the augmentation Generator.
        config: ``crop_min``, ``patch``, ``class_uniform``, ``jitter`` and ``jitter_fraction``.
        row_counts: :func:`class_row_counts` of ``train_ids``, when the caller keeps them: the class-centred window
            is then found from them and one row, not a scan of the frame (the same window).

    Returns:
        ``(rgb, train_ids)``: (h, w, 3) and (h, w) uint8 (new arrays), ``h, w`` the patch size
        (``H, W`` for ``patch`` 1).
    """
    fh, fw = train_ids.shape
    h, w = max(2, int(round(fh * config.patch))), max(2, int(round(fw * config.patch)))
    s = rng.uniform(config.crop_min, 1.0)
    ch, cw = max(2, int(round(h * s))), max(2, int(round(w * s)))
    y0, x0 = int(rng.integers(0, fh - ch + 1)), int(rng.integers(0, fw - cw + 1))
    if config.class_uniform > 0 and rng.random() < config.class_uniform:
        counts = class_row_counts(train_ids) if row_counts is None else row_counts
        present = np.flatnonzero(counts.sum(0))
        if present.size:  # a class drawn uniformly among the frame's, the window centred on one of its pixels
            c = present[int(rng.integers(present.size))]
            k = int(rng.integers(counts[:, c].sum()))  # its k-th pixel in row-major order
            upto = counts[:, c].cumsum()
            y = int(np.searchsorted(upto, k, side="right"))
            x = int(np.flatnonzero(train_ids[y] == c)[k - (upto[y - 1] if y else 0)])
            y0 = int(np.clip(y - ch // 2, 0, fh - ch))
            x0 = int(np.clip(x - cw // 2, 0, fw - cw))
    img = cv2.resize(rgb[y0 : y0 + ch, x0 : x0 + cw], (w, h), interpolation=cv2.INTER_LINEAR)
    # NEAREST_EXACT samples at pixel centres, as the bilinear RGB resize does (INTER_NEAREST is up to half a pixel off)
    lab = cv2.resize(train_ids[y0 : y0 + ch, x0 : x0 + cw], (w, h), interpolation=cv2.INTER_NEAREST_EXACT)
    if rng.random() < 0.5:
        img, lab = img[:, ::-1], lab[:, ::-1]
    if rng.random() >= config.jitter_fraction:  # this patch keeps the rendered colours
        return np.ascontiguousarray(img), np.ascontiguousarray(lab)
    j = config.jitter
    x = img.astype(np.float32)
    x *= rng.uniform(1 - j, 1 + j)  # brightness
    mean = x.mean()
    x = (x - mean) * rng.uniform(1 - j, 1 + j) + mean  # contrast
    grey = x.mean(axis=2, keepdims=True)
    x = (x - grey) * rng.uniform(1 - j, 1 + j) + grey  # saturation
    x *= rng.uniform(1 - j / 3, 1 + j / 3, size=3).astype(np.float32)  # per-channel gains: hue, white balance
    return np.clip(x + 0.5, 0, 255).astype(np.uint8), np.ascontiguousarray(lab)


def class_row_counts(train_ids: np.ndarray) -> np.ndarray:
    """``(H, 19)`` int32: the pixels of each trainId in each row of an ``(H, W)`` uint8 label image (void not counted).

    Example:
        >>> class_row_counts(np.array([[1, 1, 255], [0, 1, 18]], np.uint8))[:, [0, 1, 18]].tolist()
        [[0, 2, 0], [1, 1, 1]]
    """
    h = train_ids.shape[0]
    bins = np.arange(h)[:, None] * 20 + np.minimum(train_ids, 19)  # 19: void (and no other value is a trainId)
    return np.bincount(bins.ravel(), minlength=20 * h).reshape(h, 20)[:, :19].astype(np.int32)


def split_frames(n: int, fraction: float, gap: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices ``(train, val)`` of ``n`` time-ordered frames: the middle block held out, ``gap`` unused each side.

    Example:
        >>> [a.tolist() for a in split_frames(10, 0.2, 1)]
        [[0, 1, 2, 7, 8, 9], [4, 5]]
    """
    m = int(round(fraction * n))
    if m < 1 or n - m - 2 * gap < 1:
        return np.arange(n), np.arange(0)
    a = (n - m) // 2
    idx = np.arange(n)
    keep = (idx < a - gap) | (idx >= a + m + gap)
    return idx[keep], idx[a : a + m]


def _check_count(what: str, value) -> None:
    """Raise a one-line ValueError unless ``value`` is a non-negative int (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"{what} must be a non-negative integer, got {value!r}")


def evenly_spaced(n: int, k: int) -> np.ndarray:
    """Indices of ``k`` of ``n`` time-ordered frames, evenly spaced (all of them for ``k`` 0 or >= ``n``).

    Example:
        >>> evenly_spaced(10, 4).tolist(), evenly_spaced(3, 0).tolist()
        ([0, 3, 6, 9], [0, 1, 2])
    """
    if k <= 0 or k >= n:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, k)).astype(np.int64))


@contextlib.contextmanager
def _deterministic():
    """Deterministic algorithms without their NaN fill of new tensors (the same weights; a step 1.04 times faster)."""
    before, fill = torch.are_deterministic_algorithms_enabled(), torch.utils.deterministic.fill_uninitialized_memory
    torch.use_deterministic_algorithms(True, warn_only=True)
    torch.utils.deterministic.fill_uninitialized_memory = False
    try:
        yield
    finally:
        torch.use_deterministic_algorithms(before)
        torch.utils.deterministic.fill_uninitialized_memory = fill


def _val_scores(model: SegNet, images: np.ndarray, labels: np.ndarray) -> dict:
    model = model.fused()  # the net that load_segnet gives s3g segment eval and apply
    conf = np.zeros((19, 19), dtype=np.int64)
    for img, lab in zip(images, labels, strict=True):
        conf += confusion(predict_train_ids(model, img, lab.shape), lab)
    s = iou_scores(conf)
    return {"val_miou": s["miou"], "val_category_miou": s["category_miou"], "val_pixel_acc": s["pixel_acc"]}


def train_segnet(
    images: np.ndarray,
    labels: np.ndarray,
    model_config: SegmenterConfig,
    train_config: SegTrainConfig = SegTrainConfig(),
    *,
    seed: int,
    train_frames: int = 0,
    progress: bool = True,
) -> tuple[SegNet, list[dict]]:
    """Train a segmenter; returns ``(model in eval mode, per-epoch records)``.

    Args:
        images: (N, h, w, 3) uint8 RGB at the model's input size, in time order.
        labels: (N, h, w) uint8 trainIds (255 void).
        model_config: architecture and input size.
        train_config: optimizer, schedule, split and augmentation.
        seed: seeds weights, shuffling and augmentation.
        train_frames: train on that many frames of the training split, evenly spaced in time (0, or more
            than the split holds: all of them); the held-out block stays the same. At a fixed budget of
            ``epochs * train_frames`` patches, more frames scored better on held-out EX
            (``benchmarks/bench_segment.py --frames``).
        progress: a bar over epochs with loss, the latest held-out mIoU, rate and ETA.

    Raises:
        ValueError: shapes that do not match each other or the model's input size.
    """
    tc = train_config
    want = (model_config.height, model_config.width)
    if images.ndim != 4 or images.shape[1:] != (*want, 3) or labels.shape != images.shape[:3]:
        raise ValueError(f"train_segnet: images {images.shape} and labels {labels.shape} do not fit input size {want}")
    if len(images) == 0:
        raise DatasetError("train_segnet: no training frames")
    tr, va = split_frames(len(images), tc.val_fraction, tc.val_gap)
    _check_count("train_segnet: train_frames", train_frames)
    tr = tr[evenly_spaced(tr.size, train_frames)]
    rng = factor_rng(int(seed), "segment", "augment")
    with torch.random.fork_rng():
        torch.manual_seed(int(seed))
        model = SegNet(model_config)
    cw = class_weights(labels[tr], tc.class_weights, tc.weight_clip)
    weight = None if cw is None else torch.from_numpy(cw)
    opt = torch.optim.Adam(model.parameters(), lr=tc.lr, weight_decay=tc.weight_decay, fused=True)
    steps = tc.epochs * -(-tr.size // tc.batch_size)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=tc.lr, total_steps=steps, pct_start=0.15)
    history: list[dict] = []
    fold = model_config.space_to_depth
    counts = [class_row_counts(v) if tc.class_uniform > 0 else None for v in labels]  # for the class-centred windows
    bar = progress_bar(range(1, tc.epochs + 1), desc="segment train", unit="ep", disable=not progress)
    with _deterministic():
        for epoch in bar:
            model.train()
            order = tr[rng.permutation(tr.size)]
            tot, n = 0.0, 0
            for a in range(0, order.size, tc.batch_size):
                pairs = [augment(images[i], labels[i], rng, tc, counts[i]) for i in order[a : a + tc.batch_size]]
                x = torch.from_numpy(np.stack([p[0] for p in pairs]).transpose(0, 3, 1, 2).copy()).float() / 255.0
                y = torch.from_numpy(np.stack([p[1] for p in pairs]).astype(np.int64))
                if bool((y == VOID).all()):
                    continue
                if tc.loss_sample < 1:  # the net's tail, head and losses at the label edges and a draw of the rest
                    rows, lab = sampled_rows(model, x, y, tc.loss_sample, rng)
                    loss = row_loss(rows, lab, weight, tc.hard_fraction)
                    if tc.lovasz > 0:  # one row in lovasz_stride ** 2: a fold-2 position's first pixel at stride 2
                        k = tc.lovasz_stride**2
                        loss = loss + tc.lovasz * lovasz_rows(rows[::k], lab[::k])
                else:  # fold 1: model(x); else the losses read the folded logits' rows
                    logits = model.folded_logits(x)
                    loss = _loss(logits, y, weight, tc.hard_fraction, fold)
                    if tc.lovasz > 0:
                        loss = loss + tc.lovasz * lovasz_categories(logits, y, tc.lovasz_stride, fold)
                opt.zero_grad()
                loss.backward()
                opt.step()
                sched.step()
                tot, n = tot + loss.item() * len(pairs), n + len(pairs)
            model.eval()
            rec = {"epoch": epoch, "train_loss": tot / max(n, 1)}
            if va.size and (epoch % tc.val_every == 0 or epoch == tc.epochs):
                rec.update(_val_scores(model, images[va], labels[va]))
            history.append(rec)
            val = next((h["val_miou"] for h in reversed(history) if "val_miou" in h), float("nan"))
            bar.set_postfix(loss=f"{rec['train_loss']:.3f}", val_miou=f"{val:.3f}")
    return model.eval(), history
