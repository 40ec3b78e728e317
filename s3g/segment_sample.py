"""Edge-sampled losses: the segmenter's head and losses at a share of its output positions, every label edge among them.

Training reads the losses at every pixel by default. With :attr:`s3g.segment_train.SegTrainConfig.loss_sample`
``r`` < 1 they read a share ``r`` of the net's output positions (a fold-``s`` net's position holds
``s x s`` pixels): every position on a label edge (:func:`edge_positions`: about 7 % of a demo frame's
positions at fold 2), the rest drawn uniformly from the others. The net's per-position tail (the layers after
its last spatial convolution: BatchNorm, ReLU, a 1x1 convolution, BatchNorm, ReLU) and its 1x1 head run on the
drawn positions' rows only (:meth:`~s3g.segmenter.SegNet.tail_rows`), so they, the softmax and the losses cost about
``r`` of theirs, the tail's BatchNorm statistics are the drawn rows', and the gradient reaches the trunk at those
positions alone. (Running the tail on every position and the head on the drawn ones, the first form, made a
training step 1.17 times slower on 2 threads for no better held-out score: 0.823 and 0.823 at seeds 0 and 1
against 0.833 and 0.825, 100 epochs on 1 thread.)

Why the edges: away from a boundary the net is right within a few epochs, and its pixels add loss
and cost but little gradient; the errors left are at boundaries and on the thin classes (a pole or
sign is nearly all edge). On the demo's render, 62 epochs of ``s3g segment train``'s net on 1 thread:
drawing a quarter of the positions uniformly lost held-out mIoU (0.749 against 0.762-0.775 at every
pixel); a quarter with every edge in it gained (0.798, pole 0.46 and traffic sign 0.39 against
0.33 and 0.34, and every other season's score no lower) in 174 s of CPU against 221; at 240 frames for
100 epochs, 0.887 against 0.870-0.879 (``benchmarks/bench_segment.py --recipe best [--loss-sample 1]``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from s3g.segment_loss import fold_labels

if TYPE_CHECKING:
    from s3g.segmenter import SegNet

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
    model: SegNet, x: torch.Tensor, y: torch.Tensor, share: float, rng: np.random.Generator
) -> tuple[torch.Tensor, torch.Tensor]:
    """The net's ``(P, 19)`` logit rows and ``(P,)`` labels at a share ``share`` of its positions, edges first.

    ``x``: the ``(B, 3, H, W)`` input batch; ``y``: its ``(B, H, W)`` int64 trainIds. The positions are every
    :func:`edge_positions` one and, when those are fewer than ``round(share * B h w)``, that many in all, the rest
    drawn uniformly without replacement from the others by ``rng`` (nothing is drawn when the edges fill the share).
    The net's :meth:`~s3g.segmenter.SegNet.trunk` runs on the whole batch, its per-position tail and head on the
    drawn positions' rows only (:meth:`~s3g.segmenter.SegNet.tail_rows`: in training mode the tail's BatchNorm
    statistics are the rows'). Rows are in :func:`~s3g.segment_loss.pixel_rows`' order restricted to the positions,
    so ``share`` 1 gives its rows of the folded logits.
    """
    fold = model.config.space_to_depth
    t = model.trunk(x)
    b, c, h, w = t.shape
    edge = edge_positions(y, fold, (h, w)).numpy()
    want = int(round(share * edge.size))
    on, off = np.flatnonzero(edge), np.flatnonzero(~edge)
    more = min(max(want - on.size, 0), off.size)
    extra = rng.choice(off, more, replace=False) if more else off[:0]
    idx = torch.from_numpy(np.sort(np.concatenate([on, extra])))
    rows = model.tail_rows(t.permute(0, 2, 3, 1).reshape(-1, c)[idx])
    return rows.reshape(-1, rows.shape[1] // (fold * fold)), fold_labels(y, fold, (h, w))[idx].reshape(-1)
