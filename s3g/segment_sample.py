"""Edge-sampled losses: the segmenter's head and losses at a share of its output positions, every label edge among them.

Training reads the losses at every pixel by default. With :attr:`s3g.segment_train.SegTrainConfig.loss_sample`
``r`` < 1 they read a share ``r`` of the net's output positions (a fold-``s`` net's position holds
``s x s`` pixels): every position on a label edge (:func:`edge_positions`: about 7 % of a demo frame's
positions at fold 2), the rest drawn uniformly from the others. The 1x1 head runs on the drawn positions
only, so the head, the softmax and the losses cost about ``r`` of theirs, and the gradient reaches the
features at those positions alone.

Why the edges: away from a boundary the net is right within a few epochs, and its pixels add loss
and cost but little gradient; the errors left are at boundaries and on the thin classes (a pole or
sign is nearly all edge). On the demo's render, 62 epochs of ``s3g segment train``'s net on 1 thread:
drawing a quarter of the positions uniformly lost held-out mIoU (0.749 against 0.762-0.775 at every
pixel); a quarter with every edge in it gained (0.798, pole 0.46 and traffic sign 0.39 against
0.33 and 0.34, and every other season's score no lower) in 174 s of CPU against 221; at 240 frames for
100 epochs, 0.887 against 0.870-0.879 (``benchmarks/bench_segment.py --recipe best [--loss-sample 1]``).
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from s3g.segment_loss import fold_labels

__all__ = ["edge_positions", "sampled_rows"]


def edge_positions(y: torch.Tensor, fold: int, size: tuple[int, int]) -> torch.Tensor:
    """``(B h w,)`` bool: the folded positions that hold a pixel with a 4-neighbour of another label.

    ``y``: ``(B, H, W)`` labels (void is a label like any other: the edge of a void region is an edge);
    ``size``: the folded ``(h, w)``, ``fold h >= H`` (the padding holds no edge). Positions come in
    :func:`~s3g.segment_loss.fold_labels`' ``(B, y, x)`` order.

    Example:
        >>> y = torch.tensor([[[0, 0, 0, 0], [0, 0, 0, 1]]])
        >>> edge_positions(y, 1, (2, 4)).reshape(2, 4).int().tolist()
        [[0, 0, 0, 1], [0, 0, 1, 1]]
        >>> edge_positions(y, 2, (1, 2)).tolist()
        [False, True]
    """
    b, hh, ww = y.shape
    h, w = size
    edge = torch.zeros((b, fold * h, fold * w), dtype=torch.bool)
    down, right = y[:, 1:] != y[:, :-1], y[:, :, 1:] != y[:, :, :-1]
    edge[:, 1:hh, :ww] |= down
    edge[:, : hh - 1, :ww] |= down
    edge[:, :hh, 1:ww] |= right
    edge[:, :hh, : ww - 1] |= right
    return edge.reshape(b, h, fold, w, fold).any(4).any(2).reshape(-1)


def sampled_rows(
    features: torch.Tensor, head: nn.Conv2d, y: torch.Tensor, fold: int, share: float, rng: np.random.Generator
) -> tuple[torch.Tensor, torch.Tensor]:
    """The head's ``(P, 19)`` logit rows and ``(P,)`` labels at a share ``share`` of the positions, edges first.

    ``features``: :meth:`~s3g.segmenter.SegNet.features` ``(B, C, h, w)``; ``head``: the net's 1x1
    head (``fold * fold * 19`` outputs); ``y``: ``(B, H, W)`` int64 trainIds at the input's resolution.
    The positions are every :func:`edge_positions` one and, when those are fewer than
    ``round(share * B h w)``, that many in all, the rest drawn uniformly without replacement from the others
    by ``rng`` (nothing is drawn when the edges fill the share). Rows are in
    :func:`~s3g.segment_loss.pixel_rows`' order restricted to the positions, so ``share`` 1 gives its rows.
    """
    b, c, h, w = features.shape
    edge = edge_positions(y, fold, (h, w)).numpy()
    want = int(round(share * edge.size))
    on, off = np.flatnonzero(edge), np.flatnonzero(~edge)
    more = min(max(want - on.size, 0), off.size)
    extra = rng.choice(off, more, replace=False) if more else off[:0]
    idx = torch.from_numpy(np.sort(np.concatenate([on, extra])))
    rows = F.linear(features.permute(0, 2, 3, 1).reshape(-1, c)[idx], head.weight.flatten(1), head.bias)
    return rows.reshape(-1, head.out_channels // (fold * fold)), fold_labels(y, fold, (h, w))[idx].reshape(-1)
