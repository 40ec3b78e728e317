"""The segmenter's losses: class weights, the weighted per-pixel cross-entropy, and the Lovasz-softmax term.

:func:`pixel_loss` and :func:`lovasz_categories` take the net's ``(B, 19, H, W)`` logits and ``(B, H, W)``
int64 trainIds (255 void), :func:`row_loss` and :func:`lovasz_rows` the same losses of logit rows (the pixels that
:mod:`s3g.segment_sample` draws); :mod:`s3g.segment_train` adds them as its config says.
"""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional as F

from s3g.labels import NUM_CATEGORIES, TRAIN_ID_TO_CATEGORY, VOID, to_categories

__all__ = [
    "CLASS_WEIGHTS",
    "LOVASZ_EPS",
    "class_weights",
    "fold_labels",
    "lovasz_categories",
    "lovasz_rows",
    "lovasz_float_sort",
    "pixel_loss",
    "pixel_rows",
    "row_loss",
]

CLASS_WEIGHTS = ("none", "inverse-sqrt-freq")


def class_weights(labels: np.ndarray, mode: str = "inverse-sqrt-freq", clip: float = 30.0) -> np.ndarray | None:
    """Per-trainId loss weights ``(19,)`` float32 from the labels' pixel frequencies; ``None`` for ``"none"``.

    ``"inverse-sqrt-freq"``: with ``f_c`` the share of class ``c`` among non-void pixels,
    ``w_c = f_c ** -0.5 / sum_k sqrt(f_k)`` (so ``sum_c f_c w_c = 1``), then clipped to
    ``[0, clip]``; classes with no pixels get 1.

    Example:
        >>> [round(float(v), 4) for v in class_weights(np.array([0] * 9 + [1] + [255] * 5, dtype=np.uint8))[:3]]
        [0.8333, 2.5, 1.0]

    Raises:
        ValueError: an unknown mode, or labels with no non-void pixel.
    """
    if mode not in CLASS_WEIGHTS:
        raise ValueError(f"class_weights: mode must be one of {CLASS_WEIGHTS}, got {mode!r}")
    if mode == "none":
        return None
    counts = np.bincount(np.asarray(labels, dtype=np.uint8).ravel(), minlength=256)[:19].astype(np.float64)
    if counts.sum() == 0:
        raise ValueError("class_weights: labels have no non-void pixel")
    f = counts / counts.sum()
    w = np.ones(19)
    seen = f > 0
    w[seen] = f[seen] ** -0.5 / np.sqrt(f[seen]).sum()
    return np.clip(w, 0.0, clip).astype(np.float32)


def pixel_rows(
    logits: torch.Tensor, y: torch.Tensor, fold: int = 1, stride: int = 1
) -> tuple[torch.Tensor, torch.Tensor]:
    """``(P, 19)`` logit rows and ``(P,)`` labels of the same pixels: every pixel, or one of each ``stride`` square.

    ``fold`` 1: ``logits`` are ``(B, 19, H, W)`` and the rows are in ``(B, y, x)`` order. ``fold`` ``s`` > 1:
    ``logits`` are a fold-``s`` net's :meth:`~s3g.segmenter.SegNet.folded_logits` ``(B, s s 19, h, w)`` and ``y``
    is at the input's resolution ``(B, H, W)``, ``H <= s h``; the rows come in ``(B, y, x, i, j)`` order, pixel
    ``(s y + i, s x + j)``: channels-last logits give them as a view, with no unfold copy (the unfold, the crop
    and their gradients took a fifth of a training step of ``s3g segment train``'s net), and the labels are folded
    instead (the padding void). Both losses sum over the pixels, so the order changes only float rounding.
    """
    # (B, C, H, W) logits as (B H W, C) rows: a view of the channels-last logits (no copy), and the losses'
    # softmax over contiguous rows. The 4-d loss made three NCHW copies of the logits a step (a step of the
    # earlier, narrower net 51 -> 42 ms on 1 thread; on 2 threads the gain was within the machine's noise).
    if fold == 1:
        if stride > 1:
            logits, y = logits[..., ::stride, ::stride], y[..., ::stride, ::stride]
        return logits.permute(0, 2, 3, 1).reshape(-1, logits.shape[1]), y.reshape(-1)
    b, c, h, w = logits.shape
    rows = logits.permute(0, 2, 3, 1).reshape(-1, c // (fold * fold))
    labels = fold_labels(y, fold, (h, w)).reshape(-1)
    if stride > 1:
        ys, xs = torch.arange(fold * h) % stride == 0, torch.arange(fold * w) % stride == 0
        keep = (ys[:, None] & xs[None, :]).reshape(h, fold, w, fold).permute(0, 2, 1, 3).reshape(-1)
        idx = (torch.arange(b)[:, None] * keep.numel() + torch.nonzero(keep).flatten()).flatten()
        rows, labels = rows[idx], labels[idx]
    return rows, labels


def fold_labels(y: torch.Tensor, fold: int, size: tuple[int, int]) -> torch.Tensor:
    """``(B, H, W)`` labels as ``(B h w, fold fold)``: row ``(b, y, x)`` holds pixels ``(fold y + i, fold x + j)``.

    ``size`` is the folded ``(h, w)``, ``fold h >= H``; the padding is void.

    Example:
        >>> fold_labels(torch.arange(6).reshape(1, 2, 3), 2, (1, 2)).tolist()
        [[0, 1, 3, 4], [2, 255, 5, 255]]
    """
    (b, hh, ww), (h, w) = y.shape, size
    y = F.pad(y, (0, fold * w - ww, 0, fold * h - hh), value=VOID)
    return y.reshape(b, h, fold, w, fold).permute(0, 1, 3, 2, 4).reshape(b * h * w, fold * fold)


def pixel_loss(
    logits: torch.Tensor, y: torch.Tensor, weight: torch.Tensor | None, hard_fraction: float, fold: int = 1
) -> torch.Tensor:
    """Class-weighted cross-entropy, void ignored, plus (``hard_fraction`` < 1) its mean over the hardest pixels.

    The hardest pixels are the ``hard_fraction`` of the scored pixels with the largest weighted
    loss; both means are weighted as ``F.cross_entropy``'s (divided by the sum of the pixels'
    class weights). The plain mean over every pixel keeps the class prior in place, so that
    the hard term (thin classes, boundaries) cannot buy recall with false positives. ``fold``: ``logits`` are
    a fold-``fold`` net's folded logits (:func:`pixel_rows`).
    """
    return row_loss(*pixel_rows(logits, y, fold), weight, hard_fraction)


def row_loss(logits: torch.Tensor, y: torch.Tensor, weight: torch.Tensor | None, hard_fraction: float) -> torch.Tensor:
    """:func:`pixel_loss` of ``(P, 19)`` logit rows and their ``(P,)`` labels (:func:`pixel_rows`)."""
    full = F.cross_entropy(logits, y, weight=weight, ignore_index=VOID)
    if hard_fraction >= 1.0:
        return full
    per = F.cross_entropy(logits, y, weight=weight, ignore_index=VOID, reduction="none")
    keep = y != VOID
    per, cls = per[keep], y[keep]
    k = max(1, int(round(hard_fraction * per.numel())))
    values, idx = torch.topk(per, k, sorted=False)
    return full + values.sum() / (k if weight is None else weight[cls[idx]].sum())


#: Pixels whose category error is at most this are left out of the Lovasz sort (the loss changes by less).
LOVASZ_EPS = 1e-3
#: (19, 7) 0/1 matrix: trainId -> S2G category, for the category probabilities of the Lovasz term.
_TO_CATEGORY = torch.zeros(19, NUM_CATEGORIES)
for _t, _c in TRAIN_ID_TO_CATEGORY.items():
    _TO_CATEGORY[_t, _c] = 1.0
_INT32_MAX = torch.iinfo(torch.int32).max
#: (256,) int64: :func:`~s3g.labels.to_categories` as a table, for torch labels (void for values that are no trainId).
_CATEGORY_OF = torch.from_numpy(to_categories(np.arange(256, dtype=np.uint8)[None], check=False)[0].astype(np.int64))


def lovasz_categories(logits: torch.Tensor, y: torch.Tensor, stride: int = 1, fold: int = 1) -> torch.Tensor:
    """The Lovasz-softmax loss (Berman et al., 2018) over the 7 S2G categories, void ignored.

    The softmax over the 19 trainIds is summed into category probabilities ``p_c``; for each
    category present in the batch the pixels' errors ``|[y = c] - p_c|`` are sorted in decreasing
    order and dotted with the discrete gradient of the Jaccard loss along that order (the
    Lovasz extension of ``1 - IoU``), and the mean is over the categories present. It is a
    convex surrogate of one minus the batch's 7-category mIoU, the metric the segmenter is scored on.

    The order is piecewise constant in the errors, so the loss is ``sum(err * g)`` with ``g`` the
    Jaccard increments put back at the pixels' places, computed without gradient: the same value
    and (sub)gradient as sorting the errors with autograd, and the backward pass is elementwise. The
    sort is of the errors' float32 bit patterns as int32 keys (for non-negative floats the integer
    order is the float order), which torch sorts by radix, ten times faster than a float sort; only
    the prefix of errors over :data:`LOVASZ_EPS` is used. ``stride`` > 1: one pixel of each ``stride`` x ``stride``
    block, ``1 / stride^2`` of the pixels to sort; ``fold``: ``logits`` are folded logits (:func:`pixel_rows`).
    """
    return lovasz_rows(*pixel_rows(logits, y, fold, stride))


def lovasz_rows(rows: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
    """:func:`lovasz_categories` of ``(P, 19)`` logit rows and their ``(P,)`` labels (:func:`pixel_rows`).

    The errors are laid out one category to a contiguous row, ``(categories, P)``: the sort keys, the gathers
    along each order and the scatter of the Jaccard increments read contiguous memory (a term of a training
    batch's rows 1.2 times faster than column-wise).
    """
    cat = _CATEGORY_OF[y]
    prob = _TO_CATEGORY.t() @ rows.softmax(-1).t()  # (7, P)
    scored = cat != VOID
    counts = torch.bincount(cat[scored], minlength=NUM_CATEGORIES)
    present = torch.nonzero(counts).flatten()
    if present.numel() == 0:
        return rows.sum() * 0.0
    fg = cat[None, :] == present[:, None]  # (present categories, P)
    err = torch.where(scored[None, :], (fg.float() - prob[present]).abs(), 0.0)  # void pixels: no error, never sorted
    g = torch.zeros_like(err)
    with torch.no_grad():
        keys = _INT32_MAX - err.view(torch.int32)
        for j, k in enumerate((err > LOVASZ_EPS).sum(1).tolist()):
            # Ascending keys INT32_MAX - bits: decreasing error. Pixels at or under LOVASZ_EPS come last in the
            # full order, so the prefix counts of the first k are the full sort's, and what the rest would add is
            # under LOVASZ_EPS (their errors times Jaccard increments that sum to at most 1).
            order = torch.sort(keys[j]).indices[:k]
            f = fg[j][order].float()
            total = float(counts[present[j]])
            jac = 1.0 - (total - f.cumsum(0)) / (total + (1.0 - f).cumsum(0))
            g[j][order] = torch.cat([jac[:1], jac[1:] - jac[:-1]])
    return (err * g).sum(1).mean()


def lovasz_float_sort(logits: torch.Tensor, y: torch.Tensor, stride: int) -> torch.Tensor:
    """:func:`lovasz_categories` in its textbook form: every pixel's error sorted as floats, autograd through the sort.

    The reference that the tests check :func:`lovasz_categories` against (the same value and gradient with
    ``LOVASZ_EPS`` below 0) and that ``bench_segment.py --lovasz-speed`` times it against.
    """
    logits, y = logits[..., ::stride, ::stride], y[..., ::stride, ::stride]
    prob = logits.permute(0, 2, 3, 1).reshape(-1, logits.shape[1]).softmax(-1) @ _TO_CATEGORY
    cat = torch.from_numpy(to_categories(y.reshape(-1).numpy().astype(np.uint8), check=False).astype(np.int64))
    scored = cat != VOID
    losses = []
    for c in torch.unique(cat[scored]).tolist():
        fg = (cat[scored] == c).float()
        err, order = torch.sort((fg - prob[scored, c]).abs(), descending=True)
        fg = fg[order]
        jac = 1.0 - (fg.sum() - fg.cumsum(0)) / (fg.sum() + (1.0 - fg).cumsum(0))
        losses.append(err @ torch.cat([jac[:1], jac[1:] - jac[:-1]]))
    return torch.stack(losses).mean()
